"""Every phase of a solve reports progress at least every 2 s and honours SIGTERM within
1 s (issue 12, item 1), measured on the solver child exactly as the service runs it
(`buoyplan solve - --progress`, scenario on stdin; a cancel is SIGTERM):

- a long transit (about 16 000 slots) stopped in its first phase, before Ipopt's first
  iteration (benchmark, initial path, schedule LP, Ipopt's first factorization), and a
  6300-slot one stopped later;
- a transit whose initial path is a loiter (a stated duration the straight line cannot fly);
- a long tour, and a long transit with method sca.

Each run: the gaps between progress lines (from the start) are at most 2 s, the process
exits within 1 s of SIGTERM, with exit code 3 and a plan whose status is cancelled. The
gaps and stop times are printed.
"""

import json
import signal
import subprocess
import threading
import time

from harness import BUOYPLAN, Checks, example

PROGRESS_GAP_S = 2.0
STOP_S = 1.0


def long_transit(slot_s=0.05):
    s = example("chain_calm_2200M")
    s.setdefault("params", {})["slot_s"] = slot_s
    s["solver"] = {"method": "nlp", "time_limit_s": 600}
    return s


def loiter_transit():
    s = long_transit(0.1)
    s["mission"]["duration_s"] = 600  # the straight line is flown in far less: a loiter
    return s


def long_tour():
    s = example("tour_far_apart")
    s.setdefault("params", {})["slot_s"] = 0.1
    s["solver"] = {"time_limit_s": 600}
    return s


def long_sca():
    s = long_transit(0.1)
    s["solver"] = {"method": "sca", "time_limit_s": 600}
    return s


def run(scenario, stop_after):
    """Solves until stop_after(phases of the lines so far, seconds) says to stop, then
    SIGTERM: (progress line times, phases, seconds from SIGTERM to exit, exit code, plan)."""
    proc = subprocess.Popen([BUOYPLAN, "solve", "-", "--progress"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    start = time.time()
    times, phases, output = [], [], []
    reader = threading.Thread(target=lambda: output.append(proc.stdout.read()))
    reader.start()
    proc.stdin.write(json.dumps(scenario).encode())
    proc.stdin.close()
    stopped_at = None
    for line in proc.stderr:
        try:
            phases.append(json.loads(line).get("phase"))
        except ValueError:
            continue
        times.append(time.time() - start)
        if stopped_at is None and stop_after(phases, times[-1]):
            stopped_at = time.time()
            proc.send_signal(signal.SIGTERM)
    code = proc.wait()
    took = time.time() - stopped_at if stopped_at else None
    reader.join()
    try:
        plan = json.loads(output[0])
    except ValueError:
        plan = {}
    return times, phases, took, code, plan


def check_run(checks, name, scenario, stop_after):
    times, phases, took, code, plan = run(scenario, stop_after)
    gaps = [b - a for a, b in zip([0.0] + times, times)]
    worst = max(gaps) if gaps else None
    print("%s: %d progress lines (%s), largest gap %s s, stopped %s s after SIGTERM"
          % (name, len(times), ", ".join(sorted(set(phases))),
             "%.2f" % worst if worst is not None else "-",
             "%.2f" % took if took is not None else "-"), flush=True)
    checks.check(took is not None, "%s: SIGTERM sent while it solved" % name, (code, phases))
    if name.endswith("first phase"):
        checks.check(phases[:2] == ["benchmark", "benchmark"],
                     "%s: stopped before Ipopt's first iteration" % name, phases[:5])
    checks.check(worst is not None and worst <= PROGRESS_GAP_S,
                 "%s: progress at least every %g s" % (name, PROGRESS_GAP_S), gaps)
    checks.check(took is not None and took <= STOP_S,
                 "%s: SIGTERM honoured within %g s" % (name, STOP_S), took)
    checks.check(code == 3 and plan.get("status") == "cancelled",
                 "%s: exit 3 with a cancelled plan" % name, (code, plan.get("status")))


def main():
    checks = Checks("solve_deadlines")
    # The second line: a heartbeat of the first phase, before Ipopt's first iteration.
    # 0.02 s slots: the first phase lasts 1.7 s here; at 0.05 s (6300 slots) it took 0.6 s
    # once the loiter start was the only one, too short for a heartbeat.
    check_run(checks, "transit, first phase", long_transit(0.02), lambda p, t: len(p) >= 2)
    check_run(checks, "transit, nlp", long_transit(), lambda p, t: "nlp" in p and t >= 8)
    check_run(checks, "transit from a loiter", loiter_transit(), lambda p, t: t >= 6)
    check_run(checks, "tour", long_tour(), lambda p, t: t >= 8)
    check_run(checks, "sca", long_sca(), lambda p, t: t >= 6)
    checks.exit()


if __name__ == "__main__":
    main()
