"""Issue 25: the replan's latency through HTTP. 200 calls of one client to the real server,
from seeded mid-lap states of the 8-shape's own track in winds drawn around the planned one;
the client's round trips and the server's own time, against the issue's goals; every answer
judged by the one evaluator from the state onward."""

import collections

from .. import svgplot, verdicts
from ..config import REPLAN_CALLS, REPLAN_SEED, REPLAN_WIND_STD_MPS
from ..files import write_csv
from ..replan_measure import measure_replans
from ..scenarios import example
from ..stats import percentile
from ..text import fnum, kj, md_table
from .base import Section

SCENARIO = "cyclical_6G_wind10_M15_eight"
PERCENTILES = (50, 95, 99)
HISTOGRAM_BIN_WIDTHS_MS = (0.5, 1, 2, 5, 10, 20, 50, 100)
HISTOGRAM_MAX_BINS = 40


def latency_figures(rows):
    """The client's round-trip percentiles and maximum, the server's own p50 / p95 (ms)."""
    client = [r["latency_ms"] for r in rows]
    server = [r["server_elapsed_ms"] for r in rows]
    figures = {"p%d_ms" % p: percentile(client, p) for p in PERCENTILES}
    figures["max_ms"] = max(client) if client else None
    figures.update(server_p50_ms=percentile(server, 50), server_p95_ms=percentile(server, 95))
    return figures


def histogram(xs, widths=HISTOGRAM_BIN_WIDTHS_MS, max_bins=HISTOGRAM_MAX_BINS):
    """Counts in bins [i w, (i + 1) w) from 0, w the narrowest of WIDTHS that covers the
    largest value in at most MAX_BINS bins: [(low, high, count)]."""
    if not xs:
        return []
    width = next((w for w in widths if max(xs) < w * max_bins), widths[-1])
    counts = collections.Counter(int(x // width) for x in xs)
    return [(i * width, (i + 1) * width, counts.get(i, 0)) for i in range(max(counts) + 1)]


class ReplanLatency(Section):
    title = "12. Issue 25: re-planned in flight, within 100 ms"

    def add_jobs(self):
        pass  # the server solves the job: the section measures through HTTP alone

    def _measure(self, runner):
        return measure_replans(runner.exe, example(SCENARIO), REPLAN_CALLS, REPLAN_SEED,
                               REPLAN_WIND_STD_MPS)

    def report(self):
        m = self.bench.results.measured("replan", self._measure)
        out = self.heading()
        if not m:
            return "\n".join(out + ["**Not measured** (no plans/replan.json).\n"])
        if m.get("error"):
            return "\n".join(out + ["**Not measured**: %s (%s).\n" % (m["error"],
                                                                       m.get("job_status"))])
        rows = m["rows"]
        figures = latency_figures(rows)
        write_csv(self.data_path("replan.csv"), rows)
        self._figure(rows, figures)
        out.append(self._intro(m))
        out.append(self._latency_table(figures))
        out.append(self._answers_text(rows))
        out.append(self._verdict_table(figures, rows))
        out.append("![replan latency](%s)\n" % self.link("fig_replan_latency.svg"))
        return "\n".join(out)

    def _intro(self, m):
        job = m["job"]
        return (
            "`buoyplan serve` (%s) flew a job of `examples/%s.json` (%s, %s kJ, %d laps of %d "
            "slots); then one client (Python's http.client, one keep-alive connection) sent it "
            "%d `POST /v1/jobs/{id}/replan` calls, each after the one before, timed on the "
            "client around the whole request (`time.perf_counter`). Each call's state is a "
            "point of the plan's own track (seed %d: a lap uniformly in 2 … %d, a slot's "
            "first point uniformly): its position, its ground velocity (the planned airspeed + "
            "the planned wind), its time and what it had collected by then (the entry's, the "
            "laps' before it and the lap's slots before the point, by solver/model.h's rate); "
            "the measured wind the planned (%s, %s) m/s + N(0, %s m/s) per axis; `deadline_ms` "
            "the default (100). Afterwards every answer went to `POST /v1/evaluate` with the "
            "scenario of the rest rebuilt from its echo (buoys with what they owe, the wind, "
            "the mission with its start at the aircraft, the parameters). Load average (1 / 5 "
            "/ 15 min) at the first call %s, after the last %s. Percentiles: nearest rank. "
            "Data: [replan.csv](%s).\n"
            % (" ".join(m["server_args"]), SCENARIO, job["status"], kj(job["energy_J"]),
               m["laps"], job["slots_per_lap"], m["calls"], m["seed"], m["laps"] - 1,
               _wind_component(m["planned_wind"][0]), _wind_component(m["planned_wind"][1]),
               fnum(m["wind_std_mps"]), " / ".join(m["loadavg_start"]),
               " / ".join(m["loadavg_end"]), self.link("replan.csv")))

    @staticmethod
    def _latency_table(figures):
        return md_table(["latency (ms)", "p50", "p95", "p99", "max"], [
            ["client round trip"] + [fnum(figures[k], 3)
                                     for k in ("p50_ms", "p95_ms", "p99_ms", "max_ms")],
            ["server's `elapsed_ms`", fnum(figures["server_p50_ms"], 3),
             fnum(figures["server_p95_ms"], 3), "", ""]])

    @staticmethod
    def _answers_text(rows):
        statuses = collections.Counter(str(r["status"]) for r in rows)
        http = collections.Counter(r["http_status"] for r in rows)
        text = ["Answers: %s (HTTP %s); `deadline_reached` in %d." % (
            ", ".join("%s %d" % kv for kv in sorted(statuses.items())),
            ", ".join("%s: %d" % kv for kv in sorted(http.items())),
            sum(1 for r in rows if r["deadline_reached"]))]
        return " ".join(text) + "\n"

    @staticmethod
    def _verdict_table(figures, rows):
        passed = sum(1 for r in rows if r["passed"])
        failed = [r for r in rows if not r["passed"]]
        why = ", ".join(sorted({_failure(r) for r in failed}))
        table = [
            ["p95 ≤ %s ms" % fnum(verdicts.REPLAN_P95_GOAL_MS), fnum(figures["p95_ms"], 3),
             verdicts.goal_verdict(verdicts.latency_within(figures["p95_ms"],
                                                           verdicts.REPLAN_P95_GOAL_MS)), ""],
            ["p99 ≤ %s ms" % fnum(verdicts.REPLAN_P99_GOAL_MS), fnum(figures["p99_ms"], 3),
             verdicts.goal_verdict(verdicts.latency_within(figures["p99_ms"],
                                                           verdicts.REPLAN_P99_GOAL_MS)), ""],
            ["every answer passes the one evaluator (energy to %s, feasibility, the data in "
             "to %s)" % (fnum(verdicts.REPLAN_ENERGY_REL_TOL), fnum(verdicts.REPLAN_DATA_REL_TOL)),
             "%d of %d" % (passed, len(rows)),
             verdicts.goal_verdict(verdicts.all_passed(passed, len(rows))), why]]
        return ("The issue's goals (latency: the client's round trips):\n\n"
                + md_table(["goal", "measured", "verdict", "why, from the numbers"], table))

    def _figure(self, rows, figures):
        bins = histogram([r["latency_ms"] for r in rows])
        xs, ys = [bins[0][0]] if bins else [], [0] if bins else []
        for low, high, count in bins:
            xs += [low, high]
            ys += [count, count]
        chart = svgplot.Chart("replan round trips through HTTP (%d calls, one client)"
                              % len(rows), "latency (ms)", "calls", ylim=(0, None))
        chart.series("calls per %s ms" % fnum(bins[0][1] - bins[0][0]), xs, ys, marker="")
        chart.vline(figures["p95_ms"], "p95")
        chart.vline(verdicts.REPLAN_P95_GOAL_MS, "p95 goal")
        svgplot.write_svg(self.data_path("fig_replan_latency.svg"), [chart])


def _wind_component(x):
    """A planned wind component as the page prints it: -1.2e-15 (a cosine's rounding) is 0."""
    return fnum(round(x, 9) + 0.0)


def _failure(row):
    """Why an answer did not pass, in a word or two."""
    if row["http_status"] != 200:
        return "replan HTTP %s" % row["http_status"]
    if row.get("evaluate_status") != 200:
        return "evaluate HTTP %s" % row.get("evaluate_status")
    if not row["energy_agrees"]:
        return "energy differs"
    if not row["feasibility_agrees"]:
        return "feasibility differs"
    return "data short"
