"""Fig. QVE: energy versus data volume on the chain-like flight, against the benchmark line."""

from .. import svgplot, verdicts
from ..config import QVE_Q_MBIT, QVE_SCA_Q_MBIT, SCA_TIME_LIMIT_S, WINDS
from ..files import write_csv
from ..scenarios import chain, chain_estimate_s, sca_opts
from ..text import kj, md_table
from .base import Section

WIND_COLORS = {"calm": 0, "tailwind": 1, "headwind": 2}


def _kilo(values):
    return [x / 1e3 if x else None for x in values]


class EnergyVersusData(Section):
    title = "1. Fig. QVE: energy versus data volume, chain-like flight"

    def add_jobs(self):
        self.jobs = {}  # (wind, Q in Mbit, method) -> Job
        for wind, velocity in WINDS.items():
            for q in self.bench.sample(QVE_Q_MBIT):
                self.jobs[wind, q, "nlp"] = self.add_job(
                    "qve_%s_%dM_nlp" % (wind, q), chain(q * 1e6, velocity),
                    chain_estimate_s(q, "nlp"))
            for q in self.bench.sample(QVE_SCA_Q_MBIT[wind]):
                self.jobs[wind, q, "sca"] = self.add_job(
                    "qve_%s_%dM_sca" % (wind, q), chain(q * 1e6, velocity, "sca", sca_opts()),
                    chain_estimate_s(q, "sca"))

    def report(self):
        self.rows = self._rows()
        write_csv(self.data_path("qve.csv"), self.rows)
        # Benchmark capacity per wind (the slowest allowed line), from any nlp run.
        first_q = self.q_values()[0]
        self.capacity = {w: self.value(w, first_q, "nlp", "benchmark_capacity_bits")
                         for w in WINDS}
        self._write_figure()
        return "\n".join(self._text())

    # ---- data ------------------------------------------------------------------------------

    def _rows(self):
        rows = []
        order = list(WINDS)
        for (wind, q, method), job in sorted(self.jobs.items(),
                                             key=lambda kv: (order.index(kv[0][0]), kv[0][1],
                                                             kv[0][2])):
            s = job.summary
            self.show_on_page(job)
            rows.append(dict(wind=wind, Q_Mbit=q, method=method, status=s.get("status"),
                             energy_J=s.get("energy_J"), duration_s=s.get("duration_s"),
                             N=s.get("N"), gap_to_lower_bound=s.get("gap"),
                             worst_scaled=s.get("worst_scaled"), passed=s.get("passed"),
                             termination=s.get("termination"), iterations=s.get("iterations"),
                             wall_s=s.get("wall_s"), benchmark_feasible=s.get("bench_feasible"),
                             benchmark_energy_J=s.get("bench_energy_J"),
                             benchmark_capacity_bits=s.get("bench_capacity_bits"),
                             benchmark_airspeed=s.get("bench_airspeed")))
        return rows

    def q_values(self):
        return self.bench.sample(QVE_Q_MBIT)

    def sca_q_values(self, wind):
        return self.bench.sample(QVE_SCA_Q_MBIT[wind])

    def value(self, wind, q, method, field):
        return next((r[field] for r in self.rows
                     if r["wind"] == wind and r["Q_Mbit"] == q and r["method"] == method), None)

    def benchmark_J(self, wind, q):
        """The benchmark line's energy, or None where the line cannot collect the data."""
        if not self.value(wind, q, "nlp", "benchmark_feasible"):
            return None
        return self.value(wind, q, "nlp", "benchmark_energy_J")

    def optimised_J(self, wind, q, method):
        """The plan's energy, or None unless it passed the evaluator."""
        if not self.value(wind, q, method, "passed"):
            return None
        return self.value(wind, q, method, "energy_J")

    def sca_capped(self, wind, q):
        return self.value(wind, q, "sca", "termination") == "time_limit"

    # ---- figure ----------------------------------------------------------------------------

    def _write_figure(self):
        charts = [self._wind_chart(w) for w in WINDS]
        charts.append(self._all_winds_chart())
        svgplot.write_svg(self.data_path("fig_qve.svg"), charts, cols=2,
                          title="Fig. QVE: energy versus data volume, (-600,0) -> (600,0), "
                                "one buoy at the origin")

    def _wind_chart(self, wind):
        chart = svgplot.Chart("calm air" if wind == "calm" else wind + " 5 m/s",
                              "data volume Q (Mbit)", "energy (kJ)", width=560, height=400,
                              legend="tl")
        qs = self.q_values()
        color = WIND_COLORS[wind]
        chart.series("benchmark line", qs, _kilo([self.benchmark_J(wind, q) for q in qs]),
                     color=6, dash=True, marker="s", hollow=True)
        chart.series("optimised, nlp", qs, _kilo([self.optimised_J(wind, q, "nlp") for q in qs]),
                     color=color, marker="o")
        sca_qs = list(self.sca_q_values(wind))
        sca_J = [self.optimised_J(wind, q, "sca") for q in sca_qs]
        capped = [self.sca_capped(wind, q) for q in sca_qs]
        chart.series("optimised, sca", sca_qs, _kilo(sca_J), color=color, marker="^", dash=True,
                     width=1.4)
        if any(capped):
            chart.series("sca stopped at %.0f s" % SCA_TIME_LIMIT_S,
                         [q for q, k in zip(sca_qs, capped) if k],
                         [x / 1e3 for x, k in zip(sca_J, capped) if k and x], color="#000000",
                         marker="x", line=False)
        cap = self.capacity[wind]
        if cap and cap / 1e6 < max(qs):
            chart.vline(cap / 1e6, "benchmark infeasible above %.0f Mbit" % (cap / 1e6), color=6)
        return chart

    def _all_winds_chart(self):
        chart = svgplot.Chart("all winds: benchmark (dashed) and nlp", "data volume Q (Mbit)",
                              "energy (kJ)", width=560, height=400, legend="tl")
        for wind in WINDS:
            qs = self.q_values()
            color = WIND_COLORS[wind]
            chart.series("benchmark, " + wind, qs,
                         _kilo([self.benchmark_J(wind, q) for q in qs]), color=color, dash=True,
                         marker="s", hollow=True)
            chart.series("nlp, " + wind, qs,
                         _kilo([self.optimised_J(wind, q, "nlp") for q in qs]), color=color,
                         marker="o")
        return chart

    # ---- text ------------------------------------------------------------------------------

    def _text(self):
        out = self.heading()
        out.append("Scenario: `examples/chain_calm_600M.json` with `data_bits` = Q and wind "
                   "`velocity` (5, 0) (tailwind) or (−5, 0) (headwind); free flight time. "
                   "`nlp` at every Q; `sca` with `time_limit_s` = %.0f on the Q listed (a run "
                   "stopped by the limit returns its best feasible plan, status `time_limit`, "
                   "marked × in the figure).\n" % SCA_TIME_LIMIT_S)
        out.append("![Fig. QVE](%s)\n" % self.link("fig_qve.svg"))
        out.append("Energy in kJ (× = sca stopped by its time limit; – = not run):\n")
        out.append(self._energy_table())
        out.append("Benchmark capacity (the slowest allowed straight line collects at most): " +
                   ", ".join("%s %.0f Mbit" % (w, self.capacity[w] / 1e6)
                             for w in WINDS if self.capacity[w]) + ".\n")
        out.append(self._benchmark_verdict() + self._savings_text())
        sca_text = self._sca_text()
        if sca_text:
            out.append(sca_text)
        return out

    def _energy_table(self):
        header = ["Q (Mbit)"]
        for wind in WINDS:
            header += ["%s benchmark" % wind, "%s nlp" % wind, "%s sca" % wind]
        rows = []
        for q in self.q_values():
            row = [q]
            for wind in WINDS:
                feasible = self.value(wind, q, "nlp", "benchmark_feasible")
                row.append(kj(self.value(wind, q, "nlp", "benchmark_energy_J"))
                           if feasible else "infeasible")
                nlp = self.optimised_J(wind, q, "nlp")
                row.append(kj(nlp) if nlp is not None else "–")
                sca = self.optimised_J(wind, q, "sca")
                row.append(("%s%s" % (kj(sca), " ×" if self.sca_capped(wind, q) else ""))
                           if sca else "–")
            rows.append(row)
        return md_table(header, rows)

    def _benchmark_verdict(self):
        small_q, large_q = verdicts.QVE_SMALL_Q_MBIT, verdicts.QVE_LARGE_Q_MBIT
        small = {w: self.benchmark_J(w, small_q) for w in WINDS}
        large = {w: self.benchmark_J(w, large_q) for w in WINDS}
        cap = self.capacity
        claims = []
        if all(small.values()):
            cheapest, dearest = verdicts.cheapest_and_dearest(small)
            claims.append("at %d Mbit the benchmark is cheapest in the %s and dearest in the %s"
                          % (small_q, cheapest, dearest))
        if all(large.values()):
            cheapest, dearest = verdicts.cheapest_and_dearest(large)
            claims.append("at %d Mbit cheapest in the %s and dearest in the %s"
                          % (large_q, cheapest, dearest))
        if cap["tailwind"]:
            claims.append("the tailwind line cannot collect more than %.0f Mbit (calm: %.0f, "
                          "headwind: %.0f)" % (cap["tailwind"] / 1e6, cap["calm"] / 1e6,
                                               cap["headwind"] / 1e6))
        agrees = verdicts.benchmark_wind_order_agrees(small, large, cap)
        return (("**Agrees.**" if agrees else "**Differs.**") + " Benchmark: " +
                "; ".join(claims) + " (paper: tailwind best for small Q, worst from about "
                "400 Mbit, and infeasible past about 1 Gbit). ")

    def savings(self):
        """(saving against the benchmark line, wind, Q) of every nlp plan that passed."""
        found = []
        for wind in WINDS:
            for q in self.q_values():
                line, plan = self.benchmark_J(wind, q), self.value(wind, q, "nlp", "energy_J")
                if line and plan and self.value(wind, q, "nlp", "passed"):
                    found.append((verdicts.saving(line, plan), wind, q))
        return found

    def _savings_text(self):
        found = self.savings()
        best = max(found)
        same = [(w, q) for s, w, q in found if verdicts.same_as_benchmark(s)]
        return ("Optimised plans save up to %.0f %% against the benchmark (%s, %d Mbit) and "
                "are the same as the benchmark where the data are easy (%s); their energy "
                "grows almost linearly in Q and depends little on the wind. "
                % (100 * best[0], best[1], best[2],
                   ", ".join("%s %d Mbit" % (w, q) for w, q in same) or "none"))

    def _sca_text(self):
        differences = []  # (sca / nlp - 1, wind, Q)
        for (wind, q, method), job in self.jobs.items():
            nlp = self.jobs.get((wind, q, "nlp"))
            if method == "sca" and job.summary.get("passed") and nlp and nlp.summary.get("passed"):
                differences.append((job.summary["energy_J"] / nlp.summary["energy_J"] - 1,
                                    wind, q))
        if not differences:
            return ""
        gaps = [r["gap_to_lower_bound"] for r in self.rows
                if r["passed"] and r["gap_to_lower_bound"] is not None]
        worst, best = max(differences), min(differences)
        return ("`sca` ends %+.1f %% … %+.1f %% from `nlp` (positive: sca costs more; largest: "
                "%s %d Mbit), partly because it searches the flight time with 4 evaluations and "
                "a time limit; both methods are checked by the same evaluator. Gap to the lower "
                "bound P_min·T: %.0f–%.0f %% over all optimised points.\n"
                % (100 * best[0], 100 * worst[0], worst[1], worst[2],
                   100 * min(gaps), 100 * max(gaps)))
