"""Fig. Multi: three buoys far apart, calm against a 10 m/s headwind, T = 100 s."""

from .. import verdicts
from ..config import PAPER
from ..files import load_json, write_csv
from ..geometry import nearest_share
from ..scenarios import EXAMPLES, example
from ..text import kj, md_table, pct, secs
from .base import Section

WINDS = (("calm", "three_buoys_far_calm"), ("headwind10", "three_buoys_far_headwind10"))
PAPER_KJ = {"calm": PAPER["multi_calm_kJ"], "headwind10": PAPER["multi_headwind_kJ"]}


class ThreeBuoys(Section):
    title = "5. Fig. Multi: three buoys far apart, T = 100 s"

    def add_jobs(self):
        self.jobs = {}  # (wind, method) -> Job
        for wind, name in WINDS:
            self.jobs[wind, "nlp"] = self.add_job("multi_%s_nlp" % wind, example(name), 4.0)
            self.jobs[wind, "sca"] = self.add_job(
                "multi_%s_sca" % wind, example(name, "sca", {"time_limit_s": 60}), 30.0)

    def report(self):
        out = self.heading()
        scenario = load_json(EXAMPLES / "three_buoys_far_calm.json")
        positions = ", ".join("%s (%g, %g)" % (b["id"], *b["position"])
                              for b in scenario["buoys"])
        out.append("Scenarios: `examples/three_buoys_far_calm.json` and "
                   "`three_buoys_far_headwind10.json`: q0 = (0, 0), qF = (1200, 0), T = 100 s, "
                   "200 Mbit per buoy, calm or 10 m/s from the east. The paper's buoy positions "
                   "are in a lost figure; **ours: %s**.\n" % positions)
        rows, data = [], []
        for (wind, method), job in sorted(self.jobs.items()):
            s = job.summary
            self.show_on_page(job)
            energy = kj(s.get("energy_J")) if s.get("passed") else s.get("status")
            rows.append([wind, method, energy,
                         "%.2f (paper's positions)" % PAPER_KJ[wind], kj(s.get("bench_energy_J")),
                         kj(s.get("lower_bound_J")), pct(s.get("gap")), secs(s.get("wall_s"))])
            data.append(dict(wind=wind, method=method, energy_J=s.get("energy_J"),
                             paper_kJ=PAPER_KJ[wind], benchmark_J=s.get("bench_energy_J"),
                             lower_bound_J=s.get("lower_bound_J"), gap=s.get("gap"),
                             passed=s.get("passed"), wall_s=s.get("wall_s"),
                             collected_bits=s.get("collected_bits")))
        write_csv(self.data_path("multi.csv"), data)
        out.append(md_table(["wind", "method", "energy (kJ)", "paper (kJ)", "benchmark line (kJ)",
                             "lower bound (kJ)", "gap", "solve (s)"], rows))
        for wind, _ in WINDS:
            job = self.jobs[wind, "nlp"]
            figure = "fig_multi_%s.svg" % wind
            if job.summary.get("passed") and self.draw(job, figure):
                out.append("**%s (nlp)**: trajectory, airspeed and the TDMA time allocation\n\n"
                           "![multi %s](%s)\n" % (wind, wind, self.link(figure)))
        calm, headwind = self.jobs["calm", "nlp"].summary, self.jobs["headwind10", "nlp"].summary
        if calm.get("passed") and headwind.get("passed"):
            plans = {wind: self.plan(self.jobs[wind, "nlp"], kept_as="multi_%s" % wind)
                     for wind, _ in WINDS}
            out.append(self._verdict(calm, headwind, plans))
        return "\n".join(out)

    @staticmethod
    def _verdict(calm, headwind, plans):
        verdict = verdicts.headwind_saving_verdict(calm["energy_J"], headwind["energy_J"],
                                                   PAPER["multi_calm_kJ"],
                                                   PAPER["multi_headwind_kJ"])
        ours = verdicts.saving(calm["energy_J"], headwind["energy_J"])
        return ("**%s** The headwind plan costs %.1f %% %s than the calm one (paper: %.1f %% "
                "less). Our energies are below the paper's, but its buoys sat elsewhere: any "
                "100 s flight costs at least P_min·T = %.2f kJ, and ours are within %.1f %% and "
                "%.1f %% of that bound. In %.0f %% (calm) and %.0f %% (headwind) of the slots "
                "the largest share of time goes to the nearest buoy (TDMA panel), as in the "
                "paper's Fig. Multi(b).\n"
                % (verdict, 100 * abs(ours), "less" if ours > 0 else "more",
                   100 * verdicts.saving(PAPER["multi_calm_kJ"], PAPER["multi_headwind_kJ"]),
                   calm["lower_bound_J"] / 1e3, 100 * calm["gap"], 100 * headwind["gap"],
                   100 * nearest_share(plans["calm"]), 100 * nearest_share(plans["headwind10"])))
