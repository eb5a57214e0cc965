"""The numbers behind the verdicts: plan geometry, power-law fits, the page's number format."""

import math
import unittest

from buoybench import geometry, stats, text
from buoybench.sections import scaling


def ellipse_lap(a, b, axis_deg, n=72, speed=20.0, wind=(0.0, 0.0)):
    """A closed lap on an ellipse (semi-axes a, b, long axis at axis_deg from east), flown
    counter-clockwise at the airspeed `speed` relative to the given wind."""
    c, s = math.cos(math.radians(axis_deg)), math.sin(math.radians(axis_deg))
    points = []
    for k in range(n + 1):
        t = 2 * math.pi * k / n
        x, y = a * math.cos(t), b * math.sin(t)
        tx, ty = -a * math.sin(t), b * math.cos(t)
        norm = math.hypot(tx, ty)
        gx, gy = speed * (c * tx - s * ty) / norm, speed * (s * tx + c * ty) / norm
        points.append({"x": c * x - s * y, "y": s * x + c * y,
                       "vx": gx - wind[0], "vy": gy - wind[1]})
    return {"trajectory": points, "wind": {"velocity": list(wind)}}


class PlanGeometry(unittest.TestCase):
    def test_one_circle_turns_one_revolution(self):
        self.assertEqual(geometry.heading_revolutions(ellipse_lap(100, 100, 0)), 1.0)

    def test_a_straight_line_does_not_turn(self):
        line = {"trajectory": [{"x": float(i), "y": 0.0, "vx": 10.0, "vy": 0.0}
                               for i in range(5)]}
        self.assertEqual(geometry.heading_revolutions(line), 0.0)

    def test_no_plan_has_no_turning(self):
        self.assertIsNone(geometry.heading_revolutions(None))

    def test_principal_axis_and_flatness(self):
        lap = ellipse_lap(300, 100, 30)["trajectory"][:-1]
        axis, aspect, centre = geometry.principal_axis_deg([(p["x"], p["y"]) for p in lap])
        self.assertAlmostEqual(axis, 30.0, places=6)
        self.assertAlmostEqual(aspect, 3.0, places=6)
        self.assertAlmostEqual(centre[0], 0.0, places=6)

    def test_lap_across_the_wind(self):
        # Long axis east-west, wind towards the north: the ends are flown north and south.
        g = geometry.lap_geometry(ellipse_lap(300, 100, 0, wind=(0.0, 10.0)))
        self.assertAlmostEqual(g["axis_vs_wind_deg"], 90.0, places=6)
        self.assertAlmostEqual(g["aspect"], 3.0, places=6)
        self.assertLess(min(g["cos_at_ends"]), 0.0)  # one end is flown into the wind
        self.assertIsNotNone(g["airspeed_into_wind"])

    def test_nearest_share(self):
        plan = {"buoys": [{"position": [0, 0]}, {"position": [100, 0]}],
                "trajectory": [{"x": 10, "y": 0}, {"x": 90, "y": 0}, {"x": 50, "y": 0}],
                "schedule": [[1.0, 0.0], [0.2, 0.8], [0.0, 0.0]]}
        self.assertEqual(geometry.nearest_share(plan), 1.0)
        plan["schedule"][1] = [0.8, 0.2]
        self.assertEqual(geometry.nearest_share(plan), 0.5)


class PowerLawFits(unittest.TestCase):
    def test_recovers_exponent_and_coefficient(self):
        ns = [100, 200, 400, 800]
        slope, coef = stats.loglog_fit(ns, [0.01 * n ** 1.5 for n in ns])
        self.assertAlmostEqual(slope, 1.5)
        self.assertAlmostEqual(coef, 0.01)

    def test_too_few_points(self):
        self.assertEqual(stats.loglog_fit([100], [1.0]), (None, None))
        self.assertEqual(stats.loglog_fit([100, 200], [1.0, None]), (None, None))

    def test_median_ignores_missing_values(self):
        self.assertEqual(stats.median([3.0, None, 1.0, 2.0]), 2.0)
        self.assertIsNone(stats.median([None]))


def run_row(n, wall_s, termination="converged", solves=1, iterations=20):
    return dict(family="flight", method="nlp", N=n, passed=True, wall_s=wall_s,
                termination=termination, iterations=iterations,
                per_subproblem_s=wall_s / solves)


class CostFits(unittest.TestCase):
    def test_time_limited_runs_are_left_out_of_the_total_fit(self):
        rows = [run_row(n, 0.001 * n ** 1.2) for n in (100, 200, 400)]
        rows.append(run_row(800, 1.0, termination="time_limit"))
        f = scaling.fit(rows)
        self.assertAlmostEqual(f["total_exponent"], 1.2)
        self.assertEqual((f["points"], f["finished"]), (4, 3))
        self.assertEqual(f["N_range"], [100, 800])

    def test_fit_without_the_largest_n(self):
        rows = [run_row(n, 0.001 * n) for n in (100, 200, 400, 800)]
        rows.append(run_row(1600, 100.0))
        label, f = scaling.fit_without_largest(rows)
        self.assertEqual(label, "flight, N < 1600")
        self.assertAlmostEqual(f["total_exponent"], 1.0)
        self.assertIsNone(scaling.fit_without_largest(rows[:3]))

    def test_jump_note_only_for_a_step_off_the_trend(self):
        steady = [run_row(n, 0.001 * n) for n in (100, 200, 400, 800)]
        self.assertEqual(scaling.jump_note(steady), "")
        jump = steady[:3] + [run_row(800, 0.4 * 5)]
        self.assertIn("N = 400 → 800, took 5.0× the time where the trend predicts 2.0×",
                      scaling.jump_note(jump))


class PageNumbers(unittest.TestCase):
    def test_formats(self):
        self.assertEqual(text.fnum(None), "–")
        self.assertEqual(text.fnum(float("nan")), "–")
        self.assertEqual(text.fnum(0), "0")
        self.assertEqual(text.fnum(1234.5), "1.23e+03")
        self.assertEqual(text.kj(12345.0), "12.35")
        self.assertEqual(text.pct(0.1234), "12.3 %")
        self.assertEqual(text.secs(12.345), "12.3")
        self.assertEqual(text.secs(123.4), "123")

    def test_pattern_label(self):
        self.assertEqual(text.pattern_label("eight", 1), "eight")
        self.assertEqual(text.pattern_label("circle", None), "circle")
        self.assertEqual(text.pattern_label("circle", 2), "circle×2")

    def test_md_table(self):
        self.assertEqual(text.md_table(["a", "b"], [[1, "x"]]),
                         "| a | b |\n|---|---|\n| 1 | x |\n")


if __name__ == "__main__":
    unittest.main()
