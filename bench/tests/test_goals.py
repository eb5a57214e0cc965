"""Issue 15's goals (sections/goals.py): each verdict is met at its limit, not met just beyond
it, and "not measured" (None) when a number is missing."""

import unittest

from buoybench import verdicts as v


class Outcome(unittest.TestCase):
    def test_a_feasible_mission_needs_a_plan_that_passed(self):
        self.assertTrue(v.outcome_goal_met("optimal", True, None, None))
        self.assertFalse(v.outcome_goal_met("optimal", False, None, None))
        self.assertFalse(v.outcome_goal_met("infeasible", False, "reach", None))

    def test_infeasible_only_with_the_bound_asked_for(self):
        self.assertTrue(v.outcome_goal_met("infeasible", False, "data_volume", "data_volume"))
        self.assertFalse(v.outcome_goal_met("infeasible", False, "reach", "data_volume"))
        self.assertFalse(v.outcome_goal_met("infeasible", False, None, "reach"))
        self.assertFalse(v.outcome_goal_met("failed", False, None, "reach"))
        self.assertFalse(v.outcome_goal_met("optimal", True, None, "reach"))


class ScaAgainstNlp(unittest.TestCase):
    def test_at_the_limits(self):
        self.assertTrue(v.sca_goal_met(5.0, 1.0, 1009.9, 1000.0))

    def test_just_beyond_the_time_ratio(self):
        self.assertFalse(v.sca_goal_met(5.01, 1.0, 1000.0, 1000.0))

    def test_just_beyond_the_energy_gap(self):
        self.assertFalse(v.sca_goal_met(1.0, 1.0, 1010.1, 1000.0))

    def test_a_run_stopped_by_its_time_limit_meets_no_goal(self):
        self.assertFalse(v.sca_goal_met(2.0, 1.0, 1000.0, 1000.0, sca_capped=True))
        self.assertFalse(v.sca_goal_met(None, 1.0, 1000.0, 1000.0, sca_capped=True))

    def test_a_cheaper_sca_plan_meets_the_energy_goal(self):
        self.assertTrue(v.sca_goal_met(1.0, 1.0, 900.0, 1000.0))

    def test_missing_numbers_are_not_measured(self):
        self.assertIsNone(v.sca_goal_met(None, 1.0, 1000.0, 1000.0))
        self.assertIsNone(v.sca_goal_met(1.0, 1.0, 1000.0, None))
        self.assertIsNone(v.sca_goal_met(1.0, 0.0, 1000.0, 1000.0))

    def test_the_recorded_cases(self):
        # 2026-12-14: only the two small headwind cases met both goals.
        from buoybench.config import ISSUE15_RECORDED_SCA
        met = [case for case, (ratio, gap) in ISSUE15_RECORDED_SCA.items()
               if v.sca_goal_met(ratio, 1.0, 1.0 + gap, 1.0)]
        self.assertEqual(sorted(met), [("headwind", 100), ("headwind", 200)])


class TimesAndEnergies(unittest.TestCase):
    def test_under_is_strict(self):
        self.assertTrue(v.under(1.99, v.CALM_AUTO_GOAL_S))
        self.assertFalse(v.under(2.0, v.CALM_AUTO_GOAL_S))
        self.assertIsNone(v.under(None, v.CALM_AUTO_GOAL_S))

    def test_at_or_below_allows_a_tenth_of_a_percent(self):
        self.assertTrue(v.at_or_below(84.9e3, 84.9e3))
        self.assertTrue(v.at_or_below(84.9e3 * 1.0009, 84.9e3))
        self.assertFalse(v.at_or_below(84.9e3 * 1.0011, 84.9e3))
        self.assertTrue(v.at_or_below(80e3, 84.9e3))
        self.assertIsNone(v.at_or_below(None, 84.9e3))
        self.assertIsNone(v.at_or_below(84.9e3, None))

    def test_recorded_calm_and_wind_searches(self):
        self.assertTrue(v.at_or_below(87565.0, v.CALM_AUTO_GOAL_J))  # 87.6 kJ, as recorded
        self.assertFalse(v.at_or_below(85440.0, 84899.0))  # the wind search missed M = 15

    def test_one_flight_against_the_cyclical_plan_plus_the_legs(self):
        self.assertTrue(v.one_flight_energy_met(1.0099 * 91e3, 88e3, 3e3))
        self.assertFalse(v.one_flight_energy_met(1.0101 * 91e3, 88e3, 3e3))
        self.assertTrue(v.one_flight_energy_met(90e3, 88e3, 3e3))  # its legs collect data too
        self.assertIsNone(v.one_flight_energy_met(90e3, None, 3e3))
        self.assertIsNone(v.one_flight_energy_met(90e3, 88e3, None))

    def test_iterations_in_line(self):
        self.assertTrue(v.iterations_in_line(78, 39))
        self.assertFalse(v.iterations_in_line(79, 39))
        self.assertFalse(v.iterations_in_line(297, 39))  # as recorded
        self.assertIsNone(v.iterations_in_line(None, 39))
        self.assertIsNone(v.iterations_in_line(28, None))

    def test_goal_words(self):
        self.assertEqual(v.goal_verdict(True), "met")
        self.assertEqual(v.goal_verdict(False), "**not met**")
        self.assertEqual(v.goal_verdict(None), "not measured")


if __name__ == "__main__":
    unittest.main()
