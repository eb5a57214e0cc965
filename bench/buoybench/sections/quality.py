"""Solution quality: the gap to the lower bound over the page, bits per joule against
the best circle of docs/model.md, and multi-start (other initial patterns, the M search)."""

from .. import verdicts
from ..config import (MULTISTART_M, MVE_M, MVE_Q_BITS, MVE_SCA_M, MVE_WINDS, PAPER,
                      TIMING_REPEATS)
from ..files import write_csv
from ..scenarios import cyclical, cyclical_estimate_s, example
from ..stats import median
from ..text import kj, md_table, pattern_label, pct, secs
from .base import Section

GROUP_NAMES = {"qve": "chain-like flight (Fig. QVE)", "mve": "cyclical 6 Gbit (Fig. MVE)",
               "multi": "three buoys (Fig. Multi)", "mb": "five buoys (Fig. MB)",
               "scal": "scaling runs", "ms": "multi-start runs", "ratio": "6 Gbit ratio runs"}
STARTS = ("circle", "eight", "loops", "auto")


class Quality(Section):
    title = "8. Solution quality"

    def add_jobs(self):
        self.jobs = {}  # (wind, start pattern, method) -> Job, at M = MULTISTART_M
        laps = MULTISTART_M
        for wind, velocity in MVE_WINDS.items():
            for start in ("loops", "auto"):
                self.jobs[wind, start, "nlp"] = self.add_job(
                    "ms_%s_%s_M%d_nlp" % (wind, start, laps),
                    cyclical(MVE_Q_BITS, velocity, laps, start),
                    cyclical_estimate_s(laps, velocity) * (3 if start == "auto" else 1))
            for start in STARTS:
                if start in ("circle", "eight") and laps in self.bench.sample(MVE_SCA_M):
                    continue  # MVE ran it
                self.jobs[wind, start, "sca"] = self.add_job(
                    "ms_%s_%s_M%d_sca" % (wind, start, laps),
                    cyclical(MVE_Q_BITS, velocity, laps, start, "sca", {"time_limit_s": 90}),
                    cyclical_estimate_s(laps, velocity, "sca") * (3 if start == "auto" else 1))
        self.wind_search = self.add_job("ms_wind10_autoM_nlp", example("cyclical_6G_wind10_auto"),
                                        12.0, repeats=TIMING_REPEATS)

    def report(self):
        out = self.heading()
        out.extend(self._gap_text())
        out.extend(self._bits_per_joule_text())
        out.extend(self._multistart_text())
        out.extend(self._laps_search_text())
        return "\n".join(out)

    # ---- gap to the lower bound ------------------------------------------------------------

    def _gap_text(self):
        out = ["### Gap to the lower bound\n",
               "Every plan reports `gap_to_lower_bound` = E / (P_min·T + ΔK) − 1 "
               "(docs/model.md, \"Energy\"; P_min = 100 W in calm air). The tables above give "
               "it per result; over the page:\n"]
        shown = [s for s in self.bench.on_page if s.get("passed") and s.get("gap") is not None]
        groups = {}  # the key's first word -> gaps
        for s in shown:
            groups.setdefault(s["key"].split("_")[0], []).append(s["gap"])
        out.append(md_table(["plans", "count", "smallest gap", "median gap", "largest gap"],
                            [[GROUP_NAMES.get(g, g), len(v), pct(min(v)), pct(median(v)),
                              pct(max(v))] for g, v in groups.items()]))
        if shown:
            largest = max(shown, key=lambda s: s["gap"])
            smallest = min(shown, key=lambda s: s["gap"])
            out.append("The bound ignores turning and data, so a gap measures the price of "
                       "collecting the data rather than a distance to the optimum. Smallest: %s "
                       "(`%s`); largest: %s (`%s`).\n"
                       % (pct(smallest["gap"]), smallest["key"], pct(largest["gap"]),
                          largest["key"]))
        return out

    # ---- bits per joule --------------------------------------------------------------------

    def _bits_per_joule_text(self):
        out = ["### Bits per joule, calm-air cyclical plans\n"]
        mve = self.section("mve")
        rows, found = [], []  # found: (kbit/J, pattern, M)
        for laps in self.bench.sample(MVE_M):
            row = [laps]
            for pattern in ("circle", "eight"):
                job = mve.jobs.get(("calm", pattern, laps, "nlp"))
                if job and job.summary.get("passed"):
                    kbit_per_J = MVE_Q_BITS / job.summary["energy_J"] / 1e3
                    found.append((kbit_per_J, pattern, laps))
                    row.append("%.1f" % kbit_per_J)
                else:
                    row.append("–")
            rows.append(row)
        out.append(md_table(["M", "circle (kbit/J)", "8-shape (kbit/J)"], rows))
        if found:
            best, pattern, laps = max(found)
            reference = PAPER["best_circle_kbit_per_J"]
            rel = best / reference - 1
            out.append("**%s** Best: %.1f kbit/J (%s, M = %d) against the best circle of "
                       "docs/model.md, "
                       "%.1f kbit/J (%+.1f %%)%s; no plan comes near the 99.7 kbit/J ceiling "
                       "(max rate over min power).\n"
                       % (verdicts.bits_per_joule_verdict(best, reference), best, pattern, laps,
                          reference, 100 * rel,
                          "" if rel < 0.01
                          else ": above it, which docs/model.md says would mean a bug"))
        return out

    # ---- multi-start -----------------------------------------------------------------------

    def _multistart_text(self):
        out = ["### Multi-start: other initial patterns, M = %d (Q0 = %.0f Mbit)\n"
               % (MULTISTART_M, MVE_Q_BITS / MULTISTART_M / 1e6)]
        rows, data = [], []
        mve = self.section("mve")
        for wind in MVE_WINDS:
            for method in ("nlp", "sca"):
                for start in STARTS:
                    job = (self.jobs.get((wind, start, method))
                           or mve.jobs.get((wind, start, MULTISTART_M, method)))
                    if not job:
                        continue
                    s = job.summary
                    if s.get("passed"):
                        self.show_on_page(job)
                    got = pattern_label(s.get("pattern"), s.get("loops"))
                    rows.append([wind, method, start, got, kj(s.get("initial_total_J"), 1),
                                 kj(s.get("energy_J"), 1) if s.get("passed") else s.get("status"),
                                 pct(s.get("gap")), secs(s.get("wall_s")), s.get("termination")])
                    data.append(dict(wind=wind, method=method, start=start, result_pattern=got,
                                     loops=s.get("loops"),
                                     initial_total_J=s.get("initial_total_J"),
                                     energy_J=s.get("energy_J"), passed=s.get("passed"),
                                     gap=s.get("gap"), wall_s=s.get("wall_s"),
                                     termination=s.get("termination")))
        write_csv(self.data_path("multistart.csv"), data)
        out.append(md_table(["wind", "method", "pattern asked", "refined from", "initial (kJ)",
                             "refined (kJ)", "gap", "solve (s)", "termination"], rows))
        out.append(self._multistart_verdict(data))
        return out

    @staticmethod
    def _multistart_verdict(data):
        summaries, spreads, matched = [], [], []
        for wind in MVE_WINDS:
            for method in ("nlp", "sca"):
                passed = [d for d in data if d["wind"] == wind and d["method"] == method
                          and d["passed"]]
                starts = [(d["energy_J"], d["start"]) for d in passed if d["start"] != "auto"]
                auto = [d["energy_J"] for d in passed if d["start"] == "auto"]
                if len(starts) > 1:
                    best, worst = min(starts), max(starts)
                    spread = verdicts.relative_spread([e for e, _ in starts])
                    spreads.append(spread)
                    summaries.append("%s/%s: best from %s, worst from %s, %.0f %% apart"
                                     % (wind, method, best[1], worst[1], 100 * spread))
                if starts and auto:
                    matched.append(verdicts.auto_matches_best(auto[0], min(starts)[0]))
        if verdicts.start_matters(spreads):
            verdict = ("**Yes: the start matters.** Different initial patterns reach different "
                       "local optima: ")
        else:
            verdict = ("**No: the start hardly matters.** The initial patterns reach optima "
                       "within %.0f %% of each other: " % (100 * verdicts.START_MATTERS_SPREAD))
        return (verdict + "; ".join(summaries) + ". `auto` (refine the best two initial laps of "
                "each pattern, keep the best) matched the best single start in %d of %d cases. "
                "The period is not a user input: M sets it (Fig. MVE), so the M sweep below is "
                "the period multi-start.\n" % (sum(matched), len(matched)))

    # ---- the M search ----------------------------------------------------------------------

    def _sweep(self, job, kept_as):
        return (self.plan(job, kept_as) or {}).get("sweep") or []

    def _laps_search_text(self):
        wind_sweep = self._sweep(self.wind_search, "ms_wind10_autoM_nlp")
        if not wind_sweep:
            return []
        calm_job = self.section("scaling").cyclical_auto
        calm_sweep = self._sweep(calm_job, "ratio_cyclical_6G_auto_nlp")
        wind, calm = self.wind_search.summary, calm_job.summary
        sweep_rows = [[r["laps"], pattern_label(r["pattern"], r["loops"]),
                       kj(r["initial_energy_J"], 1),
                       kj(r["energy_J"], 1) if r.get("energy_J") else "not refined"]
                      for r in wind_sweep]
        self.show_on_page(self.wind_search)
        out = ["M searched too (`examples/cyclical_6G_wind10_auto.json`, nlp): chose M = %s, %s, "
               "%s kJ (calm: `cyclical_6G_calm_auto`, M = %s, %s, %s kJ).\n"
               % (wind.get("laps"), wind.get("pattern"), kj(wind.get("energy_J"), 1),
                  calm.get("laps"), calm.get("pattern"), kj(calm.get("energy_J"), 1))]
        for name, search, sweep in (("wind10", wind, wind_sweep), ("calm", calm, calm_sweep)):
            comparison = self._search_against_fixed_laps(name, search, sweep)
            if comparison:
                out.append(comparison)
        out.append("<details><summary>the wind search's sweep (%d rows)</summary>\n\n%s\n"
                   "</details>\n" % (len(sweep_rows),
                                     md_table(["M", "pattern", "initial (kJ)", "refined (kJ)"],
                                              sweep_rows)))
        return out

    def _search_against_fixed_laps(self, wind, search, sweep):
        """The M search's plan against the best fixed-M plan of Fig. MVE in the same wind."""
        fixed = [(r["energy_J"], r["pattern"], r["M"]) for r in self.section("mve").rows
                 if r["wind"] == wind and r["method"] == "nlp" and r["passed"]]
        if not (fixed and search.get("passed")):
            return ""
        energy, pattern, laps = min(fixed)
        excess = search["energy_J"] / energy - 1
        row = next((r for r in sweep if r["laps"] == laps and r["pattern"] == pattern), None)
        skipped = row is not None and row.get("energy_J") is None
        why = ""
        if excess > 1e-3 and skipped:
            why = (" (it refines only the best two initial laps per pattern, and left %s M = %d "
                   "unrefined: its initial lap cost %s kJ)"
                   % (pattern, laps, kj(row["initial_energy_J"], 1)))
        return ("%s: the M search returned %s kJ; the best fixed-M run of Fig. MVE (%s, M = %d) "
                "has %s kJ, so the search is %s by %.1f %%%s.\n"
                % ("Wind" if wind == "wind10" else "Calm", kj(search["energy_J"], 2), pattern,
                   laps, kj(energy, 2), "worse" if excess > 0 else "better", 100 * abs(excess),
                   why))
