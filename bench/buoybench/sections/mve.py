"""Fig. MVE: total energy of 6 Gbit collected in M laps, circle and 8-shape, calm and wind."""

from .. import svgplot, verdicts
from ..config import MVE_M, MVE_Q_BITS, MVE_SCA_M, MVE_WINDS, PAPER
from ..files import write_csv
from ..scenarios import cyclical, cyclical_estimate_s
from ..text import kj, md_table
from .base import Section

PATTERNS = ("circle", "eight")


def _kilo(values):
    return [x / 1e3 if x else None for x in values]


def _pattern_name(pattern):
    return "8-shape" if pattern == "eight" else pattern


class EnergyVersusLaps(Section):
    title = "3. Fig. MVE: total energy versus laps M, one buoy, Q = 6 Gbit"

    def add_jobs(self):
        self.jobs = {}  # (wind, pattern, M, method) -> Job
        for wind, velocity in MVE_WINDS.items():
            for pattern in PATTERNS:
                for laps in self.bench.sample(MVE_M):
                    self.jobs[wind, pattern, laps, "nlp"] = self.add_job(
                        "mve_%s_%s_M%d_nlp" % (wind, pattern, laps),
                        cyclical(MVE_Q_BITS, velocity, laps, pattern),
                        cyclical_estimate_s(laps, velocity))
                for laps in self.bench.sample(MVE_SCA_M):
                    self.jobs[wind, pattern, laps, "sca"] = self.add_job(
                        "mve_%s_%s_M%d_sca" % (wind, pattern, laps),
                        cyclical(MVE_Q_BITS, velocity, laps, pattern, "sca", {"time_limit_s": 60}),
                        cyclical_estimate_s(laps, velocity, "sca"))

    def report(self):
        self.rows = self._rows()
        write_csv(self.data_path("mve.csv"), self.rows)
        self._write_figure()
        return "\n".join(self._text())

    # ---- data ------------------------------------------------------------------------------

    def _rows(self):
        rows = []
        for (wind, pattern, laps, method), job in sorted(
                self.jobs.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][3], kv[0][2])):
            s = job.summary
            if s.get("feasible"):
                self.show_on_page(job)
            rows.append(dict(wind=wind, pattern=pattern, M=laps, method=method,
                             status=s.get("status"), initial_total_J=s.get("initial_total_J"),
                             energy_J=s.get("energy_J"), lap_period_s=s.get("lap_period_s"),
                             initial_period_s=s.get("initial_period_s"),
                             initial_radius_m=s.get("initial_radius_m"), loops=s.get("loops"),
                             orientation_deg=s.get("orientation_deg"),
                             bits_per_J=(MVE_Q_BITS / s["energy_J"]) if s.get("passed") else None,
                             gap_to_lower_bound=s.get("gap"), worst_scaled=s.get("worst_scaled"),
                             passed=s.get("passed"), wall_s=s.get("wall_s"),
                             message=s.get("message")))
        return rows

    def laps_values(self):
        return self.bench.sample(MVE_M)

    def value(self, wind, pattern, laps, method, field):
        return next((r[field] for r in self.rows
                     if (r["wind"], r["pattern"], r["M"], r["method"])
                     == (wind, pattern, laps, method)), None)

    def passed(self, wind, pattern, laps, method="nlp"):
        return self.value(wind, pattern, laps, method, "passed")

    def energy_J(self, wind, pattern, laps, method="nlp"):
        return self.value(wind, pattern, laps, method, "energy_J")

    def refined_J(self, wind, pattern, method="nlp"):
        """The refined plans' energies over M, None where a plan did not pass."""
        return [self.energy_J(wind, pattern, m, method) if self.passed(wind, pattern, m, method)
                else None for m in self.laps_values()]

    def initial_J(self, wind, pattern):
        return [self.value(wind, pattern, m, "nlp", "initial_total_J")
                if self.passed(wind, pattern, m) else None for m in self.laps_values()]

    def passed_J(self, wind, pattern):
        """{M: energy} of the nlp plans that passed."""
        return {m: self.energy_J(wind, pattern, m) for m in self.laps_values()
                if self.passed(wind, pattern, m)}

    def best(self, wind):
        """(energy, pattern, M) of the cheapest nlp plan in this wind, or None."""
        candidates = [(self.energy_J(wind, p, m), p, m) for p in PATTERNS
                      for m in self.laps_values() if self.passed(wind, p, m)]
        return min(candidates) if candidates else None

    # ---- figure ----------------------------------------------------------------------------

    def _write_figure(self):
        charts = [self._refined_chart()]
        for wind, title in (("calm", "calm air"), ("wind10", "10 m/s wind from the south")):
            charts.append(self._initial_vs_refined_chart(wind, title))
        svgplot.write_svg(self.data_path("fig_mve.svg"), charts, cols=2,
                          title="Fig. MVE: 6 Gbit from one buoy in M laps (nlp refinement; "
                                "hollow marks: sca)")

    def _refined_chart(self):
        laps = self.laps_values()
        chart = svgplot.Chart("refined laps (Algorithm 1, nlp)", "laps M", "total energy (kJ)",
                              width=560, height=400)
        chart.series("circle, calm", laps, _kilo(self.refined_J("calm", "circle")), color=0,
                     marker="o")
        chart.series("8-shape, calm", laps, _kilo(self.refined_J("calm", "eight")), color=0,
                     marker="^", dash=True)
        chart.series("circle, 10 m/s", laps, _kilo(self.refined_J("wind10", "circle")), color=1,
                     marker="o")
        chart.series("8-shape, 10 m/s", laps, _kilo(self.refined_J("wind10", "eight")), color=1,
                     marker="^", dash=True)
        sca_laps = self.bench.sample(MVE_SCA_M)
        for wind, color in (("calm", 0), ("wind10", 1)):
            for pattern, marker in (("circle", "s"), ("eight", "d")):
                energies = [self.energy_J(wind, pattern, m, "sca")
                            if self.passed(wind, pattern, m, "sca") else None for m in sca_laps]
                chart.series("sca, %s, %s" % (_pattern_name(pattern),
                                              "calm" if wind == "calm" else "10 m/s"),
                             sca_laps, _kilo(energies), color=color, marker=marker, hollow=True,
                             line=False)
        return chart

    def _initial_vs_refined_chart(self, wind, title):
        laps = self.laps_values()
        chart = svgplot.Chart("%s: initial pattern vs refined" % title, "laps M",
                              "total energy (kJ)", ylog=True, width=560, height=400)
        chart.series("circle, initial", laps, _kilo(self.initial_J(wind, "circle")), color=2,
                     marker="o", hollow=True, dash=True)
        chart.series("circle, refined", laps, _kilo(self.refined_J(wind, "circle")), color=2,
                     marker="o")
        chart.series("8-shape, initial", laps, _kilo(self.initial_J(wind, "eight")), color=3,
                     marker="^", hollow=True, dash=True)
        chart.series("8-shape, refined", laps, _kilo(self.refined_J(wind, "eight")), color=3,
                     marker="^")
        reference_kJ = MVE_Q_BITS / (PAPER["best_circle_kbit_per_J"] * 1e3) / 1e3
        chart.series("Q / 68.5 kbit/J (docs/model.md)", [laps[0], laps[-1]],
                     [reference_kJ, reference_kJ], color="#777777", dash=True, marker=None,
                     width=1.2)
        return chart

    # ---- text ------------------------------------------------------------------------------

    def _text(self):
        out = self.heading()
        out.append("Scenario: `examples/cyclical_6G_calm_M20_circle.json` with `laps` = M and "
                   "`pattern` fixed per run; wind `{\"speed\": 10, \"from_deg\": 180}` (blowing "
                   "towards the north). Initial = the pattern lap of Algorithm 2 (LPs only) × M; "
                   "refined = Algorithm 1 by `nlp` (and `sca`, time limit 60 s, at M = %s).\n"
                   % ", ".join(map(str, self.bench.sample(MVE_SCA_M))))
        out.append("![Fig. MVE](%s)\n" % self.link("fig_mve.svg"))
        out.append("Total energy of all M laps, kJ:\n")
        out.append(self._energy_table())
        out.append(self._optimum_text())
        slack = self._slack_laps()
        if slack:
            out.append("Laps that collect more than their share (the data constraint is slack: "
                       "the lap is the cheapest closed lap that refinement found from that "
                       "start, so more laps only add energy): " + ", ".join(slack) + ".\n")
        infeasible = [(w, p, m) for w in MVE_WINDS for p in PATTERNS for m in self.laps_values()
                      if self.value(w, p, m, "nlp", "status") and not self.passed(w, p, m)]
        if infeasible:
            out.append("No feasible plan: " + ", ".join(
                "%s %s M = %d (%s)" % (w, p, m, self.value(w, p, m, "nlp", "message"))
                for w, p, m in infeasible) + ".\n")
        out.append(self._claims_text())
        out.append(self._initial_pattern_text())
        return out

    def _energy_table(self):
        header = ["M", "Q0 (Mbit)"]
        for wind in MVE_WINDS:
            for pattern in PATTERNS:
                header.append("%s %s: initial → nlp (sca)"
                              % ("calm" if wind == "calm" else "wind", pattern))
        rows = []
        for laps in self.laps_values():
            row = [laps, "%.0f" % (MVE_Q_BITS / laps / 1e6)]
            for wind in MVE_WINDS:
                for pattern in PATTERNS:
                    row.append(self._energy_cell(wind, pattern, laps))
            rows.append(row)
        return md_table(header, rows)

    def _energy_cell(self, wind, pattern, laps):
        status = self.value(wind, pattern, laps, "nlp", "status")
        if not status:
            return "–"
        if not self.passed(wind, pattern, laps):
            return status or "no plan"
        cell = "%s → **%s**" % (kj(self.value(wind, pattern, laps, "nlp", "initial_total_J"), 1),
                                kj(self.energy_J(wind, pattern, laps), 1))
        if self.passed(wind, pattern, laps, "sca"):
            cell += " (%s)" % kj(self.energy_J(wind, pattern, laps, "sca"), 1)
        return cell

    def _circle_better_laps(self):
        circle, eight = self.passed_J("calm", "circle"), self.passed_J("calm", "eight")
        return [m for m in self.laps_values() if m in circle and m in eight
                and circle[m] < eight[m]]

    def _optimum_text(self):
        calm, wind = self.best("calm"), self.best("wind10")
        beats_calm = [(m, p) for p in PATTERNS for m in self.laps_values()
                      if self.passed("wind10", p, m) and calm
                      and self.energy_J("wind10", p, m) < calm[0]]
        return ("Calm air: the best refined plan is the %s at M = %d, %s kJ (paper: circle, "
                "M = 20). The circle beats the 8-shape at M = %s (paper: M ≥ 15). 10 m/s wind: "
                "the best is the %s at M = %d, %s kJ, %.1f %% below the calm-air best; %d of the "
                "wind plans beat the calm-air optimum.\n"
                % (calm[1], calm[2], kj(calm[0], 1),
                   ", ".join(map(str, self._circle_better_laps())) or "none",
                   _pattern_name(wind[1]), wind[2], kj(wind[0], 1),
                   100 * verdicts.saving(calm[0], wind[0]), len(beats_calm)))

    def _slack_laps(self):
        slack = []
        for (wind, pattern, laps, method), job in sorted(self.jobs.items()):
            s = job.summary
            if method == "nlp" and s.get("passed") and s.get("collected_bits"):
                extra = s["collected_bits"][0] / (MVE_Q_BITS / laps) - 1
                if extra > 1e-3:
                    slack.append("%s %s M = %d (+%.1f %%, period %.1f s)"
                                 % (wind, pattern, laps, 100 * extra, s["lap_period_s"]))
        return slack

    def _claims_text(self):
        calm, wind = self.best("calm"), self.best("wind10")
        claims = [
            ("the calm-air optimum is a circle near M = 20 (Q0 = 300 Mbit)",
             verdicts.calm_optimum_agrees(calm[1], calm[2])),
            ("in calm air the circle beats the 8-shape from M = 15 on, the 8-shape wins at "
             "large Q0",
             verdicts.circle_beats_eight_from(self.laps_values(), self.passed_J("calm", "circle"),
                                              self.passed_J("calm", "eight"))),
            ("refined laps in 10 m/s wind beat calm air",
             verdicts.wind_beats_calm(wind[0], calm[0])),
            ("in wind the 8-shape is best, near Q0 = 400 Mbit (M = 15)",
             verdicts.wind_optimum_agrees(wind[1], MVE_Q_BITS / wind[2] / 1e6)),
        ]
        return "Against the paper's claims: " + "; ".join(
            "%s — **%s**" % (claim, "agrees" if agrees else "differs")
            for claim, agrees in claims) + ". "

    def _initial_pattern_text(self):
        ratios = [(self.value("wind10", p, m, "nlp", "initial_total_J") or 0)
                  / self.energy_J("wind10", p, m)
                  for p in PATTERNS for m in self.laps_values() if self.passed("wind10", p, m)]
        return ("Beyond the paper: in wind the initial constant-ground-speed patterns cost up to "
                "%.1f× the refined lap, so it is the refinement, not the pattern, that exploits "
                "the wind (docs/model.md, \"Reference figures\": constant-speed patterns in "
                "10 m/s wind cost 40–100 %% more "
                "than calm air).\n" % max(ratios or [0]))
