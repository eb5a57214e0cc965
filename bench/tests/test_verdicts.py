"""The page's verdicts: each agrees on the paper's numbers, within its tolerance, and differs
just outside it or when the comparison goes the other way."""

import unittest

from buoybench import verdicts as v


class EvaluatorCheck(unittest.TestCase):
    def test_same_energy_agrees(self):
        self.assertTrue(v.energies_agree(12345.678, 12345.678))

    def test_relative_tolerance(self):
        self.assertTrue(v.energies_agree(1e4 * (1 + 0.9e-6), 1e4))
        self.assertFalse(v.energies_agree(1e4 * (1 + 2e-6), 1e4))

    def test_small_energies_use_an_absolute_tolerance(self):
        self.assertTrue(v.energies_agree(0.5 + 0.9e-6, 0.5))
        self.assertFalse(v.energies_agree(0.5 + 2e-6, 0.5))

    def test_missing_energy_does_not_agree(self):
        self.assertFalse(v.energies_agree(None, 1.0))
        self.assertFalse(v.energies_agree(1.0, None))


# The benchmark line of Fig. QVE (J at 200 and 600 Mbit, capacities in bits), as measured.
SMALL = {"calm": 7000.0, "tailwind": 6000.0, "headwind": 9000.0}
LARGE = {"calm": 20000.0, "tailwind": 30000.0, "headwind": 18000.0}
CAPACITY = {"calm": 2.79e9, "tailwind": 0.838e9, "headwind": 8.38e9}


class BenchmarkLineInWind(unittest.TestCase):
    def test_cheapest_and_dearest(self):
        self.assertEqual(v.cheapest_and_dearest(SMALL), ("tailwind", "headwind"))
        self.assertEqual(v.cheapest_and_dearest(LARGE), ("headwind", "tailwind"))

    def test_ties_keep_the_order_given(self):
        self.assertEqual(v.cheapest_and_dearest({"a": 1.0, "b": 1.0, "c": 2.0}), ("a", "c"))

    def test_the_measured_order_agrees(self):
        self.assertTrue(v.benchmark_wind_order_agrees(SMALL, LARGE, CAPACITY))

    def test_tailwind_not_cheapest_at_small_q_differs(self):
        small = dict(SMALL, calm=5000.0)
        self.assertFalse(v.benchmark_wind_order_agrees(small, LARGE, CAPACITY))

    def test_tailwind_not_dearest_at_large_q_differs(self):
        large = dict(LARGE, calm=40000.0)
        self.assertFalse(v.benchmark_wind_order_agrees(SMALL, large, CAPACITY))

    def test_an_infeasible_line_differs(self):
        self.assertFalse(v.benchmark_wind_order_agrees(dict(SMALL, calm=None), LARGE, CAPACITY))

    def test_tailwind_capacity_must_be_the_smallest(self):
        capacity = dict(CAPACITY, calm=0.8e9)
        self.assertFalse(v.benchmark_wind_order_agrees(SMALL, LARGE, capacity))

    def test_tailwind_capacity_about_1_gbit(self):
        for bits, agrees in ((0.76e9, True), (1.24e9, True), (0.74e9, False), (1.26e9, False)):
            capacity = dict(CAPACITY, tailwind=bits)
            self.assertEqual(v.benchmark_wind_order_agrees(SMALL, LARGE, capacity), agrees,
                             bits)

    def test_same_as_benchmark_below_a_tenth_of_a_percent(self):
        self.assertTrue(v.same_as_benchmark(0.0))
        self.assertTrue(v.same_as_benchmark(0.0009))
        self.assertFalse(v.same_as_benchmark(0.0011))


class CurveTrajectory(unittest.TestCase):
    def test_more_turning_with_more_data_agrees(self):
        self.assertTrue(v.turning_grows(3.4, 6.1))

    def test_less_or_equal_turning_differs(self):
        self.assertFalse(v.turning_grows(6.1, 3.4))
        self.assertFalse(v.turning_grows(3.4, 3.4))

    def test_missing_plan_differs(self):
        self.assertFalse(v.turning_grows(None, 6.1))
        self.assertFalse(v.turning_grows(3.4, None))


LAPS = [6, 8, 10, 12, 15, 20, 25, 30]
CIRCLE = {6: 60.0, 8: 58.0, 10: 56.0, 12: 55.0, 15: 50.0, 20: 48.0, 25: 49.0, 30: 51.0}
EIGHT = {6: 55.0, 8: 54.0, 10: 57.0, 12: 56.0, 15: 52.0, 20: 50.0, 25: 53.0, 30: 55.0}


class EnergyVersusLaps(unittest.TestCase):
    def test_calm_optimum_within_five_laps_of_20(self):
        for laps, agrees in ((20, True), (15, True), (25, True), (12, False), (30, False)):
            self.assertEqual(v.calm_optimum_agrees("circle", laps), agrees, laps)

    def test_calm_optimum_must_be_a_circle(self):
        self.assertFalse(v.calm_optimum_agrees("eight", 20))

    def test_circle_beats_eight_from_15(self):
        self.assertTrue(v.circle_beats_eight_from(LAPS, CIRCLE, EIGHT))

    def test_eight_cheaper_at_15_differs(self):
        self.assertFalse(v.circle_beats_eight_from(LAPS, CIRCLE, {**EIGHT, 15: 49.0}))

    def test_eight_never_cheaper_differs(self):
        eight = {m: e + 100 for m, e in EIGHT.items()}
        self.assertFalse(v.circle_beats_eight_from(LAPS, CIRCLE, eight))

    def test_a_missing_plan_from_15_on_differs(self):
        circle = {m: e for m, e in CIRCLE.items() if m != 20}
        self.assertFalse(v.circle_beats_eight_from(LAPS, circle, EIGHT))

    def test_wind_beats_calm(self):
        self.assertTrue(v.wind_beats_calm(40.0, 48.0))
        self.assertFalse(v.wind_beats_calm(48.0, 48.0))

    def test_wind_optimum_eight_within_100_mbit_of_400(self):
        for q0, agrees in ((400, True), (300, True), (500, True), (250, False), (600, False)):
            self.assertEqual(v.wind_optimum_agrees("eight", q0), agrees, q0)
        self.assertFalse(v.wind_optimum_agrees("circle", 400))


class LapsInWind(unittest.TestCase):
    def test_eight_across_the_wind_turning_into_it(self):
        self.assertTrue(v.eight_across_wind(90.0, [-1.0, -0.99]))
        self.assertTrue(v.eight_across_wind(70.0, [-0.5, -0.5]))

    def test_eight_along_the_wind_differs(self):
        self.assertFalse(v.eight_across_wind(69.0, [-1.0, -1.0]))

    def test_an_end_flown_with_the_wind_differs(self):
        self.assertFalse(v.eight_across_wind(90.0, [-1.0, 0.1]))

    def test_lies_along_the_wind_below_45_degrees(self):
        self.assertTrue(v.lies_along_wind(10.0))
        self.assertTrue(v.lies_along_wind(44.4))
        self.assertFalse(v.lies_along_wind(44.6))  # printed as 45°
        self.assertFalse(v.lies_along_wind(89.0))


class ThreeBuoys(unittest.TestCase):
    PAPER = (11.17, 10.44)  # kJ, calm and headwind: 6.5 % less

    def test_saving(self):
        self.assertAlmostEqual(v.saving(100.0, 80.0), 0.2)

    def test_same_direction_smaller_saving(self):
        self.assertEqual(v.headwind_saving_verdict(10.38, 10.15, *self.PAPER),
                         "Agrees in direction, differs in size.")

    def test_same_direction_similar_saving_agrees(self):
        self.assertEqual(v.headwind_saving_verdict(10.0, 9.4, *self.PAPER), "Agrees.")

    def test_headwind_dearer_differs(self):
        self.assertEqual(v.headwind_saving_verdict(10.0, 10.3, *self.PAPER), "Differs.")


class FiveBuoys(unittest.TestCase):
    def test_closer_by_more_than_five_percent(self):
        self.assertTrue(v.lap_gets_closer(136.0, 107.0))
        self.assertTrue(v.lap_gets_closer(100.0, 94.0))

    def test_not_closer_enough_differs(self):
        self.assertFalse(v.lap_gets_closer(78.0, 78.0))
        self.assertFalse(v.lap_gets_closer(100.0, 96.0))

    def test_line_lap_flatter(self):
        self.assertTrue(v.line_lap_flatter(5.7, 1.2))
        self.assertFalse(v.line_lap_flatter(1.2, 5.7))
        self.assertFalse(v.line_lap_flatter(None, 1.2))


class ComputationalCost(unittest.TestCase):
    def test_much_slower_growth_differs_favourably(self):
        self.assertEqual(v.complexity_verdict([0.78, 1.18], 3.5), "Differs, favourably.")

    def test_growth_near_the_bound_agrees(self):
        self.assertEqual(v.complexity_verdict([3.1, 3.9], 3.5), "Agrees.")

    def test_faster_growth_differs_unfavourably(self):
        self.assertEqual(v.complexity_verdict([4.2, 4.5], 3.5), "Differs, unfavourably.")

    def test_mixed_growth_differs(self):
        self.assertEqual(v.complexity_verdict([1.0, 3.5], 3.5), "Differs.")

    def test_nothing_measured(self):
        self.assertEqual(v.complexity_verdict([], 3.5), "Not measured.")

    def test_speedup(self):
        self.assertEqual(v.speedup_verdict(1.43, 3.5), "Differs.")
        self.assertEqual(v.speedup_verdict(3.2, 3.5), "Agrees.")


class SolutionQuality(unittest.TestCase):
    def test_bits_per_joule_near_the_reference_agrees(self):
        self.assertEqual(v.bits_per_joule_verdict(68.4, 68.5), "Agrees.")

    def test_bits_per_joule_above_the_reference_differs(self):
        self.assertEqual(v.bits_per_joule_verdict(72.0, 68.5), "Differs.")

    def test_bits_per_joule_below_the_reference_says_how_far(self):
        self.assertEqual(v.bits_per_joule_verdict(60.0, 68.5), "Agrees within 12 %.")

    def test_relative_spread(self):
        self.assertAlmostEqual(v.relative_spread([122.0, 100.0, 110.0]), 0.22)

    def test_start_matters_beyond_one_percent(self):
        self.assertTrue(v.start_matters([0.005, 0.22]))
        self.assertFalse(v.start_matters([0.005, 0.009]))
        self.assertFalse(v.start_matters([]))

    def test_auto_matches_best_within_a_tenth_of_a_percent(self):
        self.assertTrue(v.auto_matches_best(100.05, 100.0))
        self.assertTrue(v.auto_matches_best(99.0, 100.0))
        self.assertFalse(v.auto_matches_best(100.2, 100.0))


class LongTransits(unittest.TestCase):
    def test_all_optimal(self):
        self.assertTrue(v.all_optimal(["optimal", "optimal"]))
        self.assertFalse(v.all_optimal(["optimal", "time_limit"]))
        self.assertIsNone(v.all_optimal([]))

    def test_iterations_short_up_to_one_second(self):
        self.assertTrue(v.iterations_short([0.3, 1.0]))
        self.assertFalse(v.iterations_short([0.3, 1.01]))
        self.assertIsNone(v.iterations_short([0.3, None]))

    def test_exponent_within_one_point_three(self):
        self.assertTrue(v.exponent_within(1.3))
        self.assertFalse(v.exponent_within(1.31))
        self.assertIsNone(v.exponent_within(None))

    def test_free_flight_optimal_and_no_more_iterations(self):
        self.assertTrue(v.still_optimal_not_slower("optimal", 31, 31))
        self.assertFalse(v.still_optimal_not_slower("optimal", 32, 31))
        self.assertFalse(v.still_optimal_not_slower("time_limit", 20, 31))
        self.assertIsNone(v.still_optimal_not_slower(None, None, 31))


if __name__ == "__main__":
    unittest.main()
