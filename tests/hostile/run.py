"""The hostile-input suite: every case of cases.py sent, one request per case, to the real
`buoyplan serve` on 127.0.0.1 (no Prism: most of these requests are not in the spec). After
each case it asserts the status, the problem+json document (its code, the JSON pointers or
parameter it names, and a request_id of the request's own), that the server still runs, and
that the server's peak RSS during the case (VmHWM of /proc/PID/status, reset before each
case) stays under 100 MB.

Cases named in awaiting_fix.txt are strict expected failures: the answer they assert is the
one issue 12 requires, and a listed case that passes fails the run ("remove it from
awaiting_fix").

Usage: run.py [--auth] [--only WORD]. --auth runs the authentication cases against a server
started with --api-keys; the others run without it.
Environment: BUOYPLAN (the binary), SOURCE_DIR (the source tree).
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "integration"))

import harness  # noqa: E402
import cases  # noqa: E402

RSS_LIMIT_KB = 100 * 1024
# The blocker's solver child is stopped: no case solves anything. Its time limit outlasts
# the suite; shutdown kills it.
SERVER_ARGS = ["--workers", "1", "--max-buoys", "100", "--max-slots", "5000", "--max-laps", "20",
               "--job-time-limit", "1800", "--max-job-bytes", "8192", "--max-waiters", "4",
               "--max-sse-streams", "4", "--kill-grace", "1", "--keep-alive", "10"]


def read_awaiting():
    names = []
    with open(os.path.join(HERE, "awaiting_fix.txt")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                names.append(line)
    return names


class Suite:
    def __init__(self, auth):
        self.auth = auth
        self.server = None
        self.context = None
        self.start_error = None
        self.peaks_kb = {}  # case name -> the server's peak RSS during it

    def start(self):
        """A server and its blocker job; on failure every case fails with the reason."""
        args = list(SERVER_ARGS)
        keys_file = None
        if self.auth:
            keys_file = cases.write_api_keys()
            args += ["--api-keys", keys_file]
        try:
            self.server = harness.Server(*args)
            self.context = cases.Context(self.server, auth=self.auth)
            self.context.start_blocker()
            if self.auth:
                self.context.prepare_auth()
            self.start_error = None
        except (RuntimeError, OSError, ValueError, KeyError) as e:
            self.start_error = "the server could not be set up: %s" % str(e)[:2000]
            self.stop()

    def stop(self):
        if self.server:
            if self.context:
                self.context.release_blocker()
            self.server.stop()
        self.server = None

    def run_case(self, case):
        """(passed, what went wrong)."""
        if self.start_error:
            return False, self.start_error
        pid = self.server.pid
        self.context.rss_before_kb = harness.memory_kb(pid, "VmRSS")
        harness.reset_peak(pid)
        try:
            answer = case.send(self.context)
            problems = case.expect.problems(answer, self.context)
        except (OSError, ValueError, KeyError, harness.http.client.HTTPException) as e:
            answer, problems = None, ["the case raised %s: %s" % (type(e).__name__, e)]
        if self.server.proc.poll() is not None:
            problems.append("the server died (exit %s)" % self.server.proc.returncode)
            log = self.server.log_text()[-2000:]
            self.stop()
            self.start()  # the next cases get a server of their own
            return False, "; ".join(problems) + "\n" + log
        peak = harness.memory_kb(pid, "VmHWM")
        self.peaks_kb[case.name] = peak
        if peak >= RSS_LIMIT_KB:
            problems.append("server RSS peaked at %.1f MB (limit 100 MB)" % (peak / 1024))
        self.context.clean_up()
        detail = "; ".join(problems)
        if answer is not None and problems:
            detail += "\n     got " + repr(answer)[:700]
        return not problems, detail


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--auth", action="store_true")
    parser.add_argument("--only", default="")
    options = parser.parse_args()

    checks = harness.Checks("hostile" + ("_auth" if options.auth else ""))
    table = cases.all_cases()
    names = [c.name for c in table]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    checks.check(not duplicates, "every case has a name of its own", duplicates)
    awaiting = read_awaiting()
    unknown = [n for n in awaiting if n not in names]
    checks.check(not unknown, "awaiting_fix.txt names only cases of cases.py", unknown)

    selected = [c for c in table if (c.cls == "auth") == options.auth and options.only in c.name]
    suite = Suite(options.auth)
    suite.start()
    classes = {}
    try:
        for case in selected:
            passed, detail = suite.run_case(case)
            classes[case.cls] = classes.get(case.cls, 0) + 1
            if case.name in awaiting:
                checks.check(not passed, "%s (awaiting fix) still fails" % case.name,
                             "it passes now: remove it from awaiting_fix.txt")
                if not passed:
                    print("     xfail: " + detail.splitlines()[0][:300], flush=True)
            else:
                checks.check(passed, "%s [%s]" % (case.name, case.cls), detail)
    finally:
        suite.stop()
    fixed = [kb for name, kb in suite.peaks_kb.items() if name not in awaiting]
    print("hostile: %d cases in %d classes (%s); %d awaiting fix; largest server RSS %.1f MB"
          " (%.1f MB outside awaiting_fix)"
          % (len(selected), len(classes),
             ", ".join("%s %d" % kv for kv in sorted(classes.items())),
             len([c for c in selected if c.name in awaiting]),
             max(suite.peaks_kb.values(), default=0) / 1024, max(fixed, default=0) / 1024),
          flush=True)
    top = sorted(suite.peaks_kb.items(), key=lambda kv: -kv[1])[:5]
    print("hostile: largest peaks: " + ", ".join("%s %.1f MB" % (n, kb / 1024) for n, kb in top))
    if not options.only:
        floor = 10 if options.auth else 80
        checks.check(len(selected) >= floor, "at least %d cases (%d)" % (floor, len(selected)))
    checks.exit()


if __name__ == "__main__":
    main()
