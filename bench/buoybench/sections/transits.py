"""Issue 21, item 2: fixed-duration transits from 100 to 1600 s, their solve time against N
(a power-law fit), the longest Ipopt iteration of each, and the free 6 Gbit flight beside."""

from .. import verdicts
from ..config import (ISSUE21_RECORDED, ISSUE21_RECORDED_COMMIT, LONG_TRANSIT_BITS_PER_S,
                      LONG_TRANSIT_T_S, TIMING_REPEATS)
from ..files import dump_json, write_csv
from ..scenarios import chain
from ..stats import loglog_fit
from ..text import fnum, kj, md_table, secs
from .base import Section

CALM = [0.0, 0.0]
SLOT_S = 0.5  # the default slot, which these scenarios keep: N = T / SLOT_S
# The free 6 Gbit flight at the recorded commit: Ipopt iterations and CPU seconds (one run).
RECORDED_6G = (31, 3.0)


def _bits(duration_s):
    return LONG_TRANSIT_BITS_PER_S * duration_s


class LongTransits(Section):
    title = "10. Issue 21: long fixed-duration transits"

    def add_jobs(self):
        self.jobs = {}
        for duration in self.bench.smallest(LONG_TRANSIT_T_S):
            est = 0.003 * duration
            self.jobs[duration] = self.add_job(
                "transit_T%d_nlp" % duration,
                chain(_bits(duration), CALM, "nlp", duration_s=float(duration)), est,
                repeats=TIMING_REPEATS, timeout_s=400)
        self.one_flight = self.reuse(self.section("scaling").one_flight)

    def report(self):
        self.show_on_page(*[j for j in self.jobs.values() if j.summary.get("passed")])
        rows = self._rows()
        write_csv(self.data_path("transits.csv"), rows)
        done = [r for r in rows if r["passed"]]
        cpu, _ = loglog_fit([r["N"] for r in done], [r["cpu_s"] for r in done])
        wall, _ = loglog_fit([r["N"] for r in done], [r["wall_s"] for r in done])
        dump_json(self.data_path("transits_fit.json"),
                  dict(cpu_exponent=cpu, wall_exponent=wall, points=len(done),
                       N_range=[min((r["N"] for r in done), default=None),
                                max((r["N"] for r in done), default=None)]))
        out = self.heading()
        out.append(self._intro())
        out.append(self._runs_table(rows))
        out.append("Least squares of log t on log N over the runs whose plan passed: CPU time "
                   "∝ N^%s, the solver's wall time ∝ N^%s.\n" % (fnum(cpu, 3), fnum(wall, 3)))
        out.append(self._goals_table(rows, cpu))
        return "\n".join(out)

    def _rows(self):
        rows = []
        for duration, job in sorted(self.jobs.items()):
            s = job.summary
            collected = (s.get("collected_bits") or [None])[0]
            rows.append(dict(T_s=duration, N=s.get("N"), data_bits=_bits(duration),
                             status=s.get("status"), passed=bool(s.get("passed")),
                             energy_J=s.get("energy_J"), cpu_s=s.get("cpu_s"),
                             wall_s=s.get("wall_s"), repeats=s.get("repeats"),
                             iterations=s.get("iterations"), ipopt_solves=s.get("ipopt_solves"),
                             longest_iteration_s=s.get("longest_iteration_s"),
                             collected_ratio=collected / _bits(duration) if collected else None))
        return rows

    def _intro(self):
        return ("One buoy at the origin, (−600, 0) → (600, 0), calm, `nlp`, slot %s s, the "
                "duration fixed at T = %s s (N = T / slot), Q = %.0f Mbit/s · T (the issue's "
                "4.5 Gbit in 1500 s and 2.4 Gbit in 800 s). Beyond T = 400 s no straight line "
                "flies slowly enough, so those loiter and collect more than Q (the column "
                "\"collected / Q\"); where no data row binds, the TDMA times used to be "
                "undetermined, which stalled MUMPS inside one Ipopt iteration (docs/model.md, "
                "the transit paragraph). Times: CPU seconds of the solve process and the "
                "solver's wall time, medians of %d runs; the longest iteration is the wall time "
                "between two progress records of one Ipopt run (repeat 0).\n"
                % (fnum(SLOT_S), ", ".join(map(str, sorted(self.jobs))),
                   LONG_TRANSIT_BITS_PER_S / 1e6, TIMING_REPEATS))

    @staticmethod
    def _runs_table(rows):
        table = []
        for r in rows:
            before = ISSUE21_RECORDED.get(r["T_s"])
            table.append([r["T_s"], r["N"], "%.1f" % (r["data_bits"] / 1e9),
                          "%s, %s kJ" % (r["status"], kj(r["energy_J"])) if r["passed"]
                          else r["status"], secs(r["cpu_s"]), secs(r["wall_s"]),
                          r["iterations"], r["ipopt_solves"], secs(r["longest_iteration_s"]),
                          fnum(r["collected_ratio"], 3),
                          "%s, %s s CPU, %d it., longest %s s" % (
                              before[0], secs(before[1]), before[3], secs(before[4]))
                          if before else "–"])
        return md_table(["T (s)", "N", "Q (Gbit)", "plan", "CPU (s)", "wall (s)",
                         "Ipopt iterations", "Ipopt solves", "longest iteration (s)",
                         "collected / Q", "before (%s)" % ISSUE21_RECORDED_COMMIT], table)

    def _goals_table(self, rows, exponent):
        one = self.one_flight.summary or {}
        before_exponent, _ = loglog_fit(
            [t / SLOT_S for t, b in ISSUE21_RECORDED.items() if b[0] == "optimal"],
            [b[1] for b in ISSUE21_RECORDED.values() if b[0] == "optimal"])
        goals = [
            ("every run ends `optimal`",
             ", ".join("%d s: %s" % (t, b[0]) for t, b in sorted(ISSUE21_RECORDED.items())),
             ", ".join("%d s: %s" % (r["T_s"], r["status"]) for r in rows),
             verdicts.all_optimal([r["status"] for r in rows])),
            ("no Ipopt iteration over %s s" % fnum(verdicts.LONG_TRANSIT_ITERATION_GOAL_S),
             "longest %s s" % secs(max(b[4] for b in ISSUE21_RECORDED.values())),
             "longest %s s" % secs(max((r["longest_iteration_s"] or 0) for r in rows)),
             verdicts.iterations_short([r["longest_iteration_s"] for r in rows])),
            ("CPU time ∝ N^b, b ≤ %s" % fnum(verdicts.LONG_TRANSIT_EXPONENT_GOAL),
             "b = %s over T ≤ 400 s; 800 and 1600 s never finished" % fnum(before_exponent, 3),
             "b = %s" % fnum(exponent, 3), verdicts.exponent_within(exponent)),
            ("the free 6 Gbit flight (`%s`) stays optimal, no more Ipopt iterations"
             % self.one_flight.key,
             "optimal, %d iterations, %s s CPU" % RECORDED_6G,
             "%s, %s iterations, %s s CPU" % (one.get("status"), one.get("iterations"),
                                              secs(one.get("cpu_s"))),
             verdicts.still_optimal_not_slower(one.get("status"), one.get("iterations"),
                                               RECORDED_6G[0]))]
        return md_table(["goal", "before (%s)" % ISSUE21_RECORDED_COMMIT, "after (this run)",
                         "verdict"],
                        [[g, b, a, verdicts.goal_verdict(m)] for g, b, a, m in goals])
