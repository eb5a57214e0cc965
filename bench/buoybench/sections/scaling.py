"""Computational cost versus slots N (three families of runs, power-law fits), and the time of
a cyclical plan against the one flight collecting the same 6 Gbit."""

import math

from .. import svgplot, verdicts
from ..config import (NLP_FLIGHT_EST_S, PAPER, REPEAT_IF_FASTER_THAN_S, SCALING_DATA_N,
                      SCALING_DATA_SCA_N, SCALING_FLIGHT_N, SCALING_FLIGHT_SCA_N,
                      SCALING_LAP_Q0_MBIT, SCALING_LAP_SCA_Q0_MBIT, SCALING_SCA_TIME_LIMIT_S,
                      TIMING_REPEATS)
from ..files import dump_json, write_csv
from ..scenarios import chain, cyclical, example
from ..stats import loglog_fit
from ..text import fnum, kj, md_table, secs
from .base import Section

FAMILIES = {"flight": "one flight, 600 Mbit, T = 80 s, slot = T/N",
            "data": "one flight, slot 0.5 s, T = N/2, Q = 6 Mbit/s·T",
            "lap": "one lap (laps = 1, circle), slot ≈ 0.5 s, N from Q0"}
FAMILY_COLORS = {"flight": 0, "data": 1, "lap": 2}
CAPPED = "time_limit"  # a run stopped by its time limit: its wall time is a cap, not a cost


def family_rows(rows, family, method):
    """The rows of one family and method that passed and have a slot count."""
    return [r for r in rows if r["family"] == family and r["method"] == method and r["N"]
            and r["passed"]]


def fit(rows):
    """Power laws in N of one family's runs: whole solve and iterations over the finished
    runs, time per Ipopt solve over all of them."""
    done = [r for r in rows if r["termination"] != CAPPED]
    total, total_coef = loglog_fit([r["N"] for r in done], [r["wall_s"] for r in done])
    per, per_coef = loglog_fit([r["N"] for r in rows], [r["per_subproblem_s"] for r in rows])
    iterations, _ = loglog_fit([r["N"] for r in done], [r["iterations"] for r in done])
    return dict(total_exponent=total, total_coef=total_coef, per_subproblem_exponent=per,
                per_subproblem_coef=per_coef, iterations_exponent=iterations,
                points=len(rows), finished=len(done),
                N_range=[min((r["N"] for r in rows), default=None),
                         max((r["N"] for r in rows), default=None)])


def fit_without_largest(rows):
    """(label, fit) of the finished nlp flights without the largest N, or None if too few."""
    done = [r for r in rows if r["termination"] != CAPPED]
    if len(done) <= 3:
        return None
    top = max(r["N"] for r in done)
    sub = [r for r in done if r["N"] < top]
    total, total_coef = loglog_fit([r["N"] for r in sub], [r["wall_s"] for r in sub])
    iterations, _ = loglog_fit([r["N"] for r in sub], [r["iterations"] for r in sub])
    return "flight, N < %d" % top, dict(
        total_exponent=total, total_coef=total_coef, per_subproblem_exponent=total,
        per_subproblem_coef=total_coef, iterations_exponent=iterations, points=len(sub),
        finished=len(sub), N_range=[min(r["N"] for r in sub), max(r["N"] for r in sub)])


def jump_note(rows):
    """States how the last step of the flight family compares with the trend before it."""
    rows = sorted((r for r in rows if r["wall_s"]), key=lambda r: r["N"])
    if len(rows) < 4:
        return ""
    a, b = rows[-2], rows[-1]
    slope, _ = loglog_fit([r["N"] for r in rows[:-1]], [r["wall_s"] for r in rows[:-1]])
    got = b["wall_s"] / a["wall_s"]
    trend = (b["N"] / a["N"]) ** slope
    if got < 2 * trend:
        return ""
    return ("The last step, N = %d → %d, took %.1f× the time where the trend predicts %.1f× "
            "(one run each, on a shared machine)." % (a["N"], b["N"], got, trend))


def _outcome(summary):
    """A run's status, with its energy if its plan passed, else its exit code and message."""
    if summary.get("passed"):
        return "%s, %s kJ" % (summary.get("status"), kj(summary.get("energy_J")))
    return "%s, exit %s, \"%s\"" % (summary.get("status"), summary.get("rc"),
                                   summary.get("message"))


class Scaling(Section):
    title = "7. Computational cost versus slots N"

    def add_jobs(self):
        self.jobs = {}  # (family, method, N or Q0 in Mbit) -> Job
        self._add_flight_jobs()
        self._add_data_jobs()
        self._add_lap_jobs()
        # The cyclical-versus-one-flight ratio at 6 Gbit.
        self.one_flight = self.add_job("ratio_one_flight_6G_nlp",
                                       chain(6e9, [0, 0], "nlp", {"time_limit_s": 300}),
                                       45.0, repeats=TIMING_REPEATS, timeout_s=700)
        self.cyclical_auto = self.add_job("ratio_cyclical_6G_auto_nlp",
                                          example("cyclical_6G_calm_auto"), 6.0,
                                          repeats=TIMING_REPEATS)
        self.cyclical_m20 = self.add_job("ratio_cyclical_6G_M20_circle_nlp",
                                         example("cyclical_6G_calm_M20_circle"), 0.5,
                                         repeats=TIMING_REPEATS)

    def _add_flight_jobs(self):
        """One flight, the same physical problem at finer slots: 600 Mbit, calm, T = 80 s."""
        for n in self.bench.smallest(SCALING_FLIGHT_N):
            sc = chain(6e8, [0, 0], "nlp", {"time_limit_s": 400}, duration_s=80.0)
            sc["params"] = {"slot_s": 80.0 / n}
            est = NLP_FLIGHT_EST_S.get(n, 0.002 * n ** 1.2)
            self.jobs["flight", "nlp", n] = self.add_job("scal_flight_N%d_nlp" % n, sc, est,
                                                         repeats=self.repeats(est), timeout_s=900)
        for n in self.bench.smallest(SCALING_FLIGHT_SCA_N):
            sc = chain(6e8, [0, 0], "sca", {"time_limit_s": SCALING_SCA_TIME_LIMIT_S},
                       duration_s=80.0)
            sc["params"] = {"slot_s": 80.0 / n}
            self.jobs["flight", "sca", n] = self.add_job("scal_flight_N%d_sca" % n, sc,
                                                         min(92, 0.1 * n), timeout_s=300)

    def _add_data_jobs(self):
        """One flight in the paper's sense: slot 0.5 s, T = N/2, data in proportion."""
        for n in self.bench.smallest(SCALING_DATA_N):
            duration = n * 0.5
            for method in ("nlp", "sca"):
                if method == "sca" and n not in self.bench.smallest(SCALING_DATA_SCA_N):
                    continue
                sc = chain(6e6 * duration, [0, 0], method, self._limit(method),
                           duration_s=duration)
                est = 0.02 * n if method == "nlp" else min(92, 0.12 * n)
                self.jobs["data", method, n] = self.add_job(
                    "scal_data_N%d_%s" % (n, method), sc, est,
                    repeats=self.repeats(est) if method == "nlp" else 1, timeout_s=400)
        # Beyond T = 400 s no straight line from (-600,0) to (600,0) flies slowly enough: once
        # refused, this flight now loiters (issue 15, item 1; its row in sections/goals.py).
        self.refused = self.add_job("scal_data_T1000_refused",
                                    chain(6e9, [0, 0], "nlp", duration_s=1000.0), 12.0)

    def _add_lap_jobs(self):
        """One lap: laps = 1, circle, calm; N grows with the data per lap."""
        for q0 in self.bench.smallest(SCALING_LAP_Q0_MBIT):
            for method in ("nlp", "sca"):
                if method == "sca" and q0 not in self.bench.smallest(SCALING_LAP_SCA_Q0_MBIT):
                    continue
                sc = cyclical(q0 * 1e6, None, 1, "circle", method, self._limit(method))
                est = 0.3 + q0 / 150.0 if method == "nlp" else min(92, 2 + q0 / 10.0)
                self.jobs["lap", method, q0] = self.add_job(
                    "scal_lap_Q0_%dM_%s" % (q0, method), sc, est,
                    repeats=self.repeats(est) if method == "nlp" else 1, timeout_s=400)

    @staticmethod
    def _limit(method):
        return {"time_limit_s": 200 if method == "nlp" else SCALING_SCA_TIME_LIMIT_S}

    @staticmethod
    def repeats(est_s):
        return TIMING_REPEATS if est_s < REPEAT_IF_FASTER_THAN_S else 1

    # ---- report ----------------------------------------------------------------------------

    def report(self):
        self.rows = self._rows()
        write_csv(self.data_path("scaling.csv"), self.rows)
        self.fits = self._fits()
        dump_json(self.data_path("scaling_fit.json"),
                  {"%s/%s" % k: v for k, v in self.fits.items()})
        self._write_figure()
        out = self.heading()
        out.extend(self._families_text())
        out.append("![scaling](%s)\n" % self.link("fig_scaling.svg"))
        out.append(self._runs_table())
        out.append("Least-squares fits of log t on log N (time-limited runs left out of the "
                   "total-time fit):\n")
        out.append(self._fits_table())
        out.append(self._complexity_text())
        out.extend(self._ratio_text())
        return "\n".join(out)

    def _rows(self):
        rows = []
        for (family, method, param), job in sorted(self.jobs.items()):
            s = job.summary
            if s.get("passed"):
                self.show_on_page(job)
            per = ((s["wall_s"] / s["ipopt_solves"]) if s.get("wall_s") and s.get("ipopt_solves")
                   else None)
            rows.append(dict(family=family, method=method, param=param, N=s.get("N"),
                             status=s.get("status"), termination=s.get("termination"),
                             passed=s.get("passed"), energy_J=s.get("energy_J"),
                             wall_s=s.get("wall_s"),
                             wall_runs_s=" ".join("%.3f" % w for w in s.get("wall_runs_s", [])),
                             repeats=s.get("repeats"), iterations=s.get("iterations"),
                             inner_iterations=s.get("inner_iterations"),
                             ipopt_solves=s.get("ipopt_solves"), per_subproblem_s=per,
                             gap=s.get("gap")))
        return rows

    def _fits(self):
        fits = {}
        for family in FAMILIES:
            for method in ("nlp", "sca"):
                fits[family, method] = fit(family_rows(self.rows, family, method))
        without_largest = fit_without_largest(family_rows(self.rows, "flight", "nlp"))
        if without_largest:
            label, values = without_largest
            fits[label, "nlp"] = values
        return fits

    def _write_figure(self):
        wall = svgplot.Chart("wall time of one solve", "slots N", "solve wall time (s)",
                             xlog=True, ylog=True, width=600, height=460, legend="br")
        per_solve = svgplot.Chart("time per Ipopt solve (sca: per convex subproblem)", "slots N",
                                  "seconds per solve", xlog=True, ylog=True, width=600,
                                  height=460, legend="tl")
        iterations = svgplot.Chart("iterations", "slots N",
                                   "iterations (nlp: Ipopt; sca: SCA steps)", xlog=True,
                                   ylog=True, width=600, height=460, legend="br")
        for family in FAMILIES:
            for method, marker, dash in (("nlp", "o", False), ("sca", "^", True)):
                rows = family_rows(self.rows, family, method)
                if not rows:
                    continue
                label = "%s, %s" % (method, family)
                ns = [r["N"] for r in rows]
                style = dict(color=FAMILY_COLORS[family], marker=marker, dash=dash)
                wall.series(label, ns, [r["wall_s"] for r in rows], **style)
                per_solve.series(label, ns, [r["per_subproblem_s"] for r in rows], **style)
                iterations.series(label, ns, [r["iterations"] for r in rows], **style)
        self._reference_slopes(per_solve)
        for family in FAMILIES:
            f = self.fits[family, "nlp"]
            if f["total_exponent"]:
                wall.note("nlp, %s: t ∝ N^%.2f" % (family, f["total_exponent"]))
            f = self.fits[family, "sca"]
            if f["per_subproblem_exponent"]:
                per_solve.note("sca, %s: t/subproblem ∝ N^%.2f"
                               % (family, f["per_subproblem_exponent"]))
        per_solve.note("paper: O(N^3.5) per SCA subproblem")
        svgplot.write_svg(self.data_path("fig_scaling.svg"), [wall, per_solve, iterations],
                          cols=2, title="Computational cost versus slots N (medians of %d runs "
                                        "where marked)" % TIMING_REPEATS)

    def _reference_slopes(self, chart):
        """N^3.5 and N through the smallest sca flight, for the eye."""
        ref = sorted(family_rows(self.rows, "flight", "sca"), key=lambda r: r["N"])
        if not (ref and ref[0]["per_subproblem_s"]):
            return
        n0, t0 = ref[0]["N"], ref[0]["per_subproblem_s"]
        ns = [n0 * 2 ** (k / 2) for k in range(0, 7)]
        chart.series("∝ N^3.5 (paper's bound)", ns, [t0 * (n / n0) ** 3.5 for n in ns],
                     color="#999999", dash=True, marker=None, width=1.2)
        chart.series("∝ N", [n0, 8000], [t0, t0 * 8000 / n0], color="#bbbbbb", dash=True,
                     marker=None, width=1.2)

    def _families_text(self):
        refused = self.refused.summary
        return [
            "Three families, each solve its own process, %s:\n" % self.bench.timing_note,
            "- **flight**: %s — the same physical problem, only the grid changes (N = %s).\n"
            "- **data**: %s (the paper's sense: more data, more slots). The brief's family stops "
            "at N = 800: past T = 400 s no straight line from (−600, 0) to (600, 0) flies slowly "
            "enough (V* = 3 m/s), so the flight must loiter (`%s`, 6 Gbit in T = 1000 s: %s).\n"
            "- **lap**: %s (`laps` = 1, `pattern` circle, Q0 = %s Mbit).\n"
            % (FAMILIES["flight"], ", ".join(map(str, self.bench.smallest(SCALING_FLIGHT_N))),
               FAMILIES["data"], self.refused.key, _outcome(refused),
               FAMILIES["lap"], ", ".join(map(str, self.bench.smallest(SCALING_LAP_Q0_MBIT)))),
            "`sca` runs only up to N = %d (flight), %d (data), Q0 = %d Mbit (lap), with "
            "`time_limit_s` = %.0f: each SCA step solves convex subproblems by Ipopt, and a run "
            "takes 50–250 of them. Timed once each; its per-subproblem time is the mean over all "
            "its subproblems.\n"
            % (max(self.bench.smallest(SCALING_FLIGHT_SCA_N)),
               max(self.bench.smallest(SCALING_DATA_SCA_N)),
               max(self.bench.smallest(SCALING_LAP_SCA_Q0_MBIT)), SCALING_SCA_TIME_LIMIT_S)]

    def _runs_table(self):
        rows = [[r["family"], r["method"], r["N"],
                 kj(r["energy_J"]) if r["passed"] else r["status"], secs(r["wall_s"]),
                 r["repeats"], r["iterations"], r["ipopt_solves"],
                 fnum(r["per_subproblem_s"], 3), r["termination"]]
                for r in sorted(self.rows, key=lambda r: (r["family"], r["method"], r["N"] or 0))]
        return md_table(["family", "method", "N", "energy (kJ)", "solve (s, median)", "runs",
                         "iterations", "Ipopt solves", "s per Ipopt solve", "termination"], rows)

    def _fits_table(self):
        rows = [[family, method, "%s–%s" % tuple(f["N_range"]), fnum(f["total_exponent"], 3),
                 fnum(f["per_subproblem_exponent"], 3), fnum(f["iterations_exponent"], 3),
                 "%d of %d" % (f["finished"], f["points"])]
                for (family, method), f in sorted(self.fits.items()) if f["points"]]
        return md_table(["family", "method", "N", "exponent: whole solve",
                         "exponent: per Ipopt solve", "exponent: iterations", "finished runs"],
                        rows)

    def _complexity_text(self):
        nlp = self.fits["flight", "nlp"]
        sca = [self.fits[f, "sca"]["per_subproblem_exponent"] for f in FAMILIES
               if self.fits[f, "sca"]["per_subproblem_exponent"]]
        without_largest = [v for k, v in self.fits.items() if k[0].startswith("flight, N <")]
        verdict = verdicts.complexity_verdict(sca, PAPER["complexity_exponent"])
        nan = float("nan")
        return ("**%s** The paper bounds one SCA subproblem by O(N^3.5) (a generic "
                "interior-point bound). Measured, one subproblem grows as N^%s, and a whole "
                "`nlp` solve of the exact problem as N^%.2f over N = %d…%d (N^%.2f without the "
                "largest N), with an iteration count that hardly grows (N^%.2f): Ipopt "
                "factorises sparse, banded KKT systems. %s\n"
                % (verdict, "–".join("%.2f" % x for x in (min(sca), max(sca))) if sca else "?",
                   nlp["total_exponent"] or nan, nlp["N_range"][0] or 0, nlp["N_range"][1] or 0,
                   without_largest[0]["total_exponent"] if without_largest else nan,
                   nlp["iterations_exponent"] or nan,
                   jump_note(family_rows(self.rows, "flight", "nlp"))))

    def refined_count(self):
        """How many candidate laps the calm M and pattern search refined."""
        plan = self.plan(self.cyclical_auto, kept_as="ratio_cyclical_6G_auto_nlp")
        return sum(1 for r in ((plan or {}).get("sweep") or []) if r.get("energy_J") is not None)

    def _ratio_text(self):
        one, auto, m20 = (self.one_flight.summary, self.cyclical_auto.summary,
                          self.cyclical_m20.summary)
        if not (one.get("passed") and auto.get("passed") and m20.get("passed")):
            return []
        ratio = ratio_record(one, auto, m20)
        dump_json(self.data_path("ratio.json"), ratio)
        table = md_table(
            ["plan", "slots N", "energy (kJ)", "solve (s, median of %d)" % TIMING_REPEATS,
             "time ratio to one flight"],
            [["one flight (−600,0) → (600,0), nlp, free T", one["N"], kj(one["energy_J"]),
              secs(one["wall_s"]), "1"],
             ["cyclical, M = 20 circle given (`cyclical_6G_calm_M20_circle`)",
              "%d per lap" % m20["N"], kj(m20["energy_J"]), secs(m20["wall_s"]),
              "1/%.0f" % (one["wall_s"] / m20["wall_s"])],
             ["cyclical, M and pattern searched (`cyclical_6G_calm_auto`: M = %d %s)"
              % (auto["laps"], auto["pattern"]), "%d per lap" % auto["N"],
              kj(auto["energy_J"]), secs(auto["wall_s"]),
              "1/%.0f" % (one["wall_s"] / auto["wall_s"])]])
        verdict = verdicts.speedup_verdict(ratio["implied_exponent_M20"],
                                           PAPER["complexity_exponent"])
        text = ("**%s** The paper expects about 1/M^3.5 = 1/%.0f at M = 20; measured 1/%.0f "
                "(≈ 1/M^%.2f) for one refinement at fixed M, and 1/%.0f for the whole search "
                "over M and patterns, which refines %d candidate lap%s. The gain is smaller "
                "because one solve grows only about as N^%.2f here, not N^3.5. The cyclical plan "
                "is also %.2f %% cheaper in energy (the one flight also flies the 1.2 km leg from "
                "start to end; the cyclical scenario has no start). `sca` is not run on the one "
                "6 Gbit flight (N = %d): the QVE and scaling sections compare the two methods.\n"
                % (verdict, 1 / ratio["paper_claim_M20"], 1 / ratio["ratio_M20"],
                   ratio["implied_exponent_M20"], 1 / ratio["ratio_auto"], self.refined_count(),
                   "" if self.refined_count() == 1 else "s",
                   self.fits["flight", "nlp"]["total_exponent"] or float("nan"),
                   100 * verdicts.saving(one["energy_J"], auto["energy_J"]), one["N"]))
        return ["### Cyclical versus one flight only, 6 Gbit, calm\n", table, text]


def ratio_record(one, auto, m20):
    """ratio.json: solve times of the 6 Gbit one flight and the two cyclical plans, their
    ratios, and the ratio the paper's 1/M^3.5 predicts."""
    laps = m20["laps"]
    return dict(one_flight_wall_s=one["wall_s"], one_flight_runs_s=one["wall_runs_s"],
                one_flight_N=one["N"], one_flight_energy_J=one["energy_J"],
                one_flight_gap=one["gap"],
                cyclical_auto_wall_s=auto["wall_s"], cyclical_auto_runs_s=auto["wall_runs_s"],
                cyclical_auto_energy_J=auto["energy_J"], cyclical_auto_laps=auto["laps"],
                cyclical_auto_pattern=auto["pattern"], cyclical_auto_N=auto["N"],
                cyclical_M20_wall_s=m20["wall_s"], cyclical_M20_runs_s=m20["wall_runs_s"],
                cyclical_M20_energy_J=m20["energy_J"], cyclical_M20_N=m20["N"], M=laps,
                ratio_M20=m20["wall_s"] / one["wall_s"],
                ratio_auto=auto["wall_s"] / one["wall_s"],
                paper_claim_M20=1.0 / laps ** PAPER["complexity_exponent"],
                implied_exponent_M20=math.log(one["wall_s"] / m20["wall_s"]) / math.log(laps))
