"""Figs. Circular / 8-shape: the refined laps of Fig. MVE in 10 m/s wind, drawn and measured."""

from .. import verdicts
from ..config import LAP_FIG_M, MVE_M, MVE_Q_BITS
from ..geometry import lap_geometry
from ..text import fnum, kj, md_table
from .base import Section


def axis_deg(x):
    """An axis angle in [0, 180), rounded to a degree."""
    return "%d°" % (round(x) % 180)


def _cosines(geometry):
    return ", ".join("%.2f" % x for x in geometry["cos_at_ends"])


class LapFigures(Section):
    title = "4. Figs. Circular / 8-shape: refined laps in 10 m/s wind"

    def add_jobs(self):
        pass  # uses MVE's runs

    def wind_lap(self, pattern, laps):
        """(job, lap geometry) of the nlp lap in wind, or (None, None) if it did not pass."""
        job = self.section("mve").jobs.get(("wind10", pattern, laps, "nlp"))
        if not job or not job.summary.get("passed"):
            return None, None
        plan = self.plan(job, kept_as="lap_%s_wind_M%d" % (pattern, laps))
        return job, lap_geometry(plan)

    def report(self):
        laps_values = self.bench.sample(MVE_M)
        laps = LAP_FIG_M if LAP_FIG_M in laps_values else laps_values[0]
        out = self.heading()
        out.append("The M = %d laps (Q0 = %.0f Mbit) of Fig. MVE in 10 m/s wind from the south. "
                   "The render shows the ground track coloured by airspeed, the airspeed over "
                   "time and the TDMA panel.\n" % (laps, MVE_Q_BITS / laps / 1e6))
        rows, self.geometry = [], {}  # geometry: pattern -> lap geometry at M = laps
        for pattern in ("circle", "eight"):
            job = self.section("mve").jobs.get(("wind10", pattern, laps, "nlp"))
            if not job or not job.summary.get("passed"):
                continue
            figure = "fig_%s_wind_M%d.svg" % (pattern, laps)
            if self.draw(job, figure):
                out.append("**%s**\n\n![%s](%s)\n" % ("Circular" if pattern == "circle"
                                                      else "8-shape", pattern, self.link(figure)))
            _, geometry = self.wind_lap(pattern, laps)
            rows.append(self._lap_row(pattern, job.summary, geometry))
            self.geometry[pattern] = geometry
        out.append(md_table(["pattern", "lap energy (kJ)", "period (s)",
                             "initial axis (pattern search)",
                             "refined axis (principal axis, from east)", "axis vs wind",
                             "length/width", "airspeed (m/s)",
                             "mean airspeed into / with the wind",
                             "cos(airspeed, wind) at the two ends of the long axis"], rows))
        orientation_rows, along = self._orientation_rows(laps_values)
        out.append("8-shape orientation found at every M (wind blows towards 90°):\n")
        out.append(md_table(["M", "initial axis (deg from east)", "refined axis", "axis vs wind",
                             "length/width", "cos at the ends"], orientation_rows))
        eight = self.geometry.get("eight")
        if eight:
            out.append(self._eight_verdict(eight))
            if along:
                out.append(" Not at every M: at M = %s (Q0 ≥ %.0f Mbit) the refined 8-shape is "
                           "nearly round and lies along the wind."
                           % (", ".join(map(str, along)), MVE_Q_BITS / max(along) / 1e6))
        out.append(self._circle_text(self.geometry.get("circle")))
        return "\n".join(out)

    @staticmethod
    def _lap_row(pattern, s, g):
        eight = pattern == "eight"
        return [pattern, kj(s["lap_energy_J"]), fnum(s["lap_period_s"], 3),
                fnum(s.get("orientation_deg"), 3) if eight else "–",
                axis_deg(g["axis_deg"]) if eight else "–",
                axis_deg(g["axis_vs_wind_deg"]) if eight else "–",
                "%.1f" % g["aspect"], "%.1f–%.1f" % (g["airspeed_min"], g["airspeed_max"]),
                "%.1f / %.1f" % (g["airspeed_into_wind"] or 0, g["airspeed_with_wind"] or 0),
                _cosines(g) if eight else "–"]

    def _orientation_rows(self, laps_values):
        """The 8-shape's axis at every M, and the M at which it lies along the wind."""
        rows, along = [], []
        for laps in laps_values:
            job, g = self.wind_lap("eight", laps)
            if not job:
                continue
            rows.append([laps, fnum(job.summary.get("orientation_deg"), 3),
                         axis_deg(g["axis_deg"]), axis_deg(g["axis_vs_wind_deg"]),
                         "%.1f" % g["aspect"], _cosines(g)])
            if verdicts.lies_along_wind(g["axis_vs_wind_deg"]):
                along.append(laps)
        return rows, along

    @staticmethod
    def _eight_verdict(g):
        agrees = verdicts.eight_across_wind(g["axis_vs_wind_deg"], g["cos_at_ends"])
        return (("**Agrees.**" if agrees else "**Differs.**") + " The refined 8-shape lies "
                "across the wind (axis %.0f° from the wind; paper: about 90°), is flattened "
                "(%.1f : 1), and both of its ends are flown into the wind (cos = %s: negative is "
                "a headwind), where the UAV slows down to turn, as the paper describes."
                % (g["axis_vs_wind_deg"], g["aspect"], _cosines(g)))

    @staticmethod
    def _circle_text(g):
        if not (g and g["airspeed_into_wind"] and g["airspeed_with_wind"]):
            return "\n"
        return (" The circle's airspeed averages %.1f m/s on the half flown into the wind and "
                "%.1f m/s on the half flown with it (ground speed %.1f–%.1f m/s): the trade-off "
                "between airspeed and turning the paper describes for its two halves.\n"
                % (g["airspeed_into_wind"], g["airspeed_with_wind"], g["ground_min"],
                   g["ground_max"]))
