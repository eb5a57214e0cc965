"""Fig. MB: five clustered buoys (spread or in a line), Q0 = 100 and 200 Mbit per lap."""

from .. import verdicts
from ..files import write_csv
from ..geometry import served_distance_geometry
from ..scenarios import example
from ..text import fnum, kj, md_table, pattern_label, pct
from .base import Section

TOPOLOGIES = ("spread", "line")
Q0_MBIT = (100, 200)


class FiveBuoys(Section):
    title = "6. Fig. MB: five clustered buoys, Q0 = 100 and 200 Mbit per lap"

    def add_jobs(self):
        self.jobs = {}  # (topology, Q0 in Mbit) -> Job
        for topology in TOPOLOGIES:
            for q0 in Q0_MBIT:
                name = "five_buoys_%s_Q0_%dM" % (topology, q0)
                self.jobs[topology, q0] = self.add_job("mb_%s_Q0_%dM_nlp" % (topology, q0),
                                                       example(name), 25.0)

    def sweep(self, topology, q0):
        """The refined alternatives of the pattern search (rows of the plan's `sweep`)."""
        plan = self.plan(self.jobs[topology, q0], kept_as="mb_%s_Q0_%dM" % (topology, q0))
        return (plan or {}).get("sweep") or []

    def report(self):
        out = self.heading()
        out.append("Scenarios: `examples/five_buoys_{spread,line}_Q0_{100,200}M.json`: calm, "
                   "5 laps, 500 or 1000 Mbit per buoy (Q0 = 100 or 200 Mbit per buoy and lap), "
                   "pattern searched (circle, 8-shape, loops), nlp.\n")
        rows, self.data = [], []
        for (topology, q0), job in sorted(self.jobs.items()):
            self.show_on_page(job)
            row, datum = self._row(topology, q0, job)
            rows.append(row)
            self.data.append(datum)
        write_csv(self.data_path("mb.csv"), self.data)
        out.append(md_table(["topology", "Q0 (Mbit)", "initial pattern", "lap (kJ)",
                             "5 laps (kJ)", "period (s)", "mean distance to the buoy served (m)",
                             "closest approach b1 / … / b5 (m)", "length/width",
                             "gap", "refined alternatives (5 laps)"], rows))
        out.append("(Distance: horizontal, weighted by each slot's TDMA time; the UAV flies "
                   "100 m above.)\n")
        for (topology, q0), job in sorted(self.jobs.items()):
            figure = "fig_mb_%s_Q0_%dM.svg" % (topology, q0)
            if job.summary.get("passed") and self.draw(job, figure):
                out.append("| %s, Q0 = %d Mbit |\n|---|\n| ![](%s) |\n"
                           % (topology, q0, self.link(figure)))
        out.extend(self._verdicts())
        return "\n".join(out)

    def _row(self, topology, q0, job):
        s = job.summary
        alternatives = "; ".join(
            "%s %s" % (pattern_label(r["pattern"], r["loops"]),
                       kj(r["energy_J"]) if r.get("energy_J") else "–")
            for r in self.sweep(topology, q0))
        plan = self.plan(job, kept_as="mb_%s_Q0_%dM" % (topology, q0))
        geo = served_distance_geometry(plan) if plan and s.get("passed") else None
        row = [topology, q0, pattern_label(s.get("pattern"), s.get("loops")),
               kj(s.get("lap_energy_J")), kj(s.get("energy_J")), fnum(s.get("lap_period_s"), 3),
               "%.0f" % geo["served_m"] if geo else "–",
               " / ".join("%.0f" % c for c in geo["closest_m"]) if geo else "–",
               "%.1f" % geo["aspect"] if geo else "–", pct(s.get("gap")), alternatives]
        datum = dict(topology=topology, Q0_Mbit=q0, pattern=s.get("pattern"), loops=s.get("loops"),
                     lap_energy_J=s.get("lap_energy_J"), energy_J=s.get("energy_J"),
                     lap_period_s=s.get("lap_period_s"),
                     served_distance_m=geo and geo["served_m"],
                     closest_approach_m=geo and " ".join("%.1f" % c for c in geo["closest_m"]),
                     aspect=geo and geo["aspect"],
                     gap=s.get("gap"), passed=s.get("passed"), wall_s=s.get("wall_s"))
        return row, datum

    def _verdicts(self):
        by_run = {(r["topology"], r["Q0_Mbit"]): r for r in self.data}
        closer = {}  # topology -> (agrees, distance at 100 Mbit, at 200 Mbit)
        for topology in TOPOLOGIES:
            small = by_run[topology, 100]["served_distance_m"]
            large = by_run[topology, 200]["served_distance_m"]
            if small is not None and large is not None:
                closer[topology] = (verdicts.lap_gets_closer(small, large), small, large)
        line, spread = by_run["line", 200]["aspect"], by_run["spread", 200]["aspect"]
        flatter = verdicts.line_lap_flatter(line, spread)
        parts = ["%s: %.0f → %.0f m, **%s**" % (t, v[1], v[2], "agrees" if v[0] else "differs")
                 for t, v in ((t, closer.get(t)) for t in TOPOLOGIES) if v]
        out = ["Paper: with more data per lap the lap gets closer to each buoy — " +
               "; ".join(parts) + ". Paper: the line topology flattens the lap to fit the buoys "
               "— **%s** (length/width %s against %s for the spread buoys at 200 Mbit). "
               % ("agrees" if flatter else "differs", fnum(line, 2), fnum(spread, 2))]
        if "spread" in closer and not closer["spread"][0]:
            out.append(self._spread_text(by_run["spread", 200]))
        else:
            out.append("\n")
        return out

    def _spread_text(self, spread_200):
        single_loop = [r["energy_J"] for r in self.sweep("spread", 200)
                       if r.get("energy_J") and r.get("loops") == 1]
        return ("For the spread buoys our 200 Mbit lap is the 100 Mbit ellipse flown twice "
                "(pattern `%s`), which the pattern search found cheaper (%s kJ) than a single "
                "tighter lap (%s kJ): the paper had no multi-loop pattern, so it could not find "
                "this.\n" % (pattern_label(spread_200["pattern"], spread_200["loops"]),
                             kj(spread_200["energy_J"]), kj(min(single_loop, default=None))))
