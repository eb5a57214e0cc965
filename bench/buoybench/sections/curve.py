"""Fig. CurveTrajectory: the calm-air QVE plans at 1.4 and 2.2 Gbit, drawn and measured."""

from .. import verdicts
from ..config import CURVE_Q_MBIT
from ..geometry import heading_revolutions, median_airspeed
from ..text import fnum, kj, md_table, pct
from .base import Section


class Curve(Section):
    title = "2. Fig. CurveTrajectory: optimised trajectories at 1.4 and 2.2 Gbit, calm"

    def add_jobs(self):
        pass  # uses QVE's runs

    def report(self):
        qve = self.section("qve")
        out = self.heading()
        rows, figures = [], []
        self.revolutions, self.airspeed = {}, {}  # (Q, method) -> number
        for q in CURVE_Q_MBIT:
            for method in ("nlp", "sca"):
                job = qve.jobs.get(("calm", q, method))
                if not job or not job.summary.get("passed"):
                    continue
                figure = "fig_curve_%dM_%s.svg" % (q, method)
                drawn = self.draw(job, figure)
                plan = self.plan(job, kept_as="curve_%dM_%s" % (q, method))
                s = job.summary
                turns = heading_revolutions(plan)
                self.revolutions[q, method] = turns
                self.airspeed[q, method] = median_airspeed(plan)
                rows.append([q, method, kj(s["energy_J"]), fnum(s["duration_s"], 4), s["N"],
                             turns, pct(s["gap"]), s["termination"]])
                if drawn:
                    figures.append((q, method, figure))
        out.append(md_table(["Q (Mbit)", "method", "energy (kJ)", "flight time (s)", "slots N",
                             "turning (revolutions of heading)", "gap to bound", "termination"],
                            rows))
        for q, method, figure in figures:
            out.append("**Q = %d Mbit, %s**\n\n![%d Mbit %s](%s)\n"
                       % (q, method, q, method, self.link(figure)))
        out.append(self._verdict())
        return "\n".join(out)

    def _verdict(self):
        small, large = CURVE_Q_MBIT[0], CURVE_Q_MBIT[-1]
        turns_small = self.revolutions.get((small, "nlp"))
        turns_large = self.revolutions.get((large, "nlp"))
        agrees = verdicts.turning_grows(turns_small, turns_large)
        return ("**%s** The paper's figure is lost, but its text says the trajectory grows more "
                "complex with Q. Ours leaves the line to circle the buoy: its heading turns "
                "through %s revolutions at %d Mbit and %s at %d Mbit (nlp), at a median airspeed "
                "of %.1f and %.1f m/s (docs/model.md's best circle: 25.2 m/s).\n"
                % ("Agrees qualitatively." if agrees else "Differs:", fnum(turns_small), small,
                   fnum(turns_large), large, self.airspeed.get((small, "nlp"), 0),
                   self.airspeed.get((large, "nlp"), 0)))
