"""Issue 24's section: its verdicts at and beyond their bounds, and the naive baseline's search
(the bisection's bounds, the budget, the choice, the candidate scenario), without a solver."""

import unittest

from buoybench import verdicts as v
from buoybench.sections.risk import _why
from buoybench.risk_measure import (SearchBudget, cheapest_meeting, clearly_beyond,
                                    least_meeting_scale, naive_candidate, wind_speed)


class RiskBoundedVerdicts(unittest.TestCase):
    def test_risk_at_the_bound_meets_it(self):
        self.assertTrue(v.risk_within_bound(0.01, 0.015))

    def test_risk_or_its_upper_bound_beyond_misses(self):
        self.assertFalse(v.risk_within_bound(0.0101, 0.012))
        self.assertFalse(v.risk_within_bound(0.008, 0.0151))

    def test_cheaper_than_baseline_is_strict(self):
        self.assertTrue(v.cheaper_than_baseline(99.0, 100.0))
        self.assertFalse(v.cheaper_than_baseline(100.0, 100.0))

    def test_no_baseline_is_not_measured(self):
        self.assertIsNone(v.cheaper_than_baseline(99.0, None))
        self.assertEqual(v.goal_verdict(v.cheaper_than_baseline(99.0, None)), "not measured")

    def test_premium_is_over_the_nominal_energy(self):
        self.assertAlmostEqual(v.premium(105.0, 100.0), 0.05)
        self.assertTrue(v.premium_within(0.05))
        self.assertFalse(v.premium_within(v.premium(105.1, 100.0)))
        self.assertIsNone(v.premium(105.0, None))

    def test_solve_time_within_ten_times(self):
        self.assertTrue(v.solve_time_within(v.ratio(10.0, 1.0)))
        self.assertFalse(v.solve_time_within(v.ratio(10.1, 1.0)))
        self.assertIsNone(v.solve_time_within(v.ratio(1.0, 0.0)))

    def test_timing_is_scaled_to_a_thousand_draws(self):
        self.assertTrue(v.risk_timing_within(1.0, 1000))
        self.assertFalse(v.risk_timing_within(1.1, 1000))
        self.assertTrue(v.risk_timing_within(1.9, 2000))


class WhyMissed(unittest.TestCase):
    BOUNDED = dict(p_any=0.6, p_envelope=0.6, p_shortfall=0.4, energy_mean_J=103.0)

    def test_the_failures_of_a_missed_bound(self):
        self.assertEqual(_why(0, self.BOUNDED, {}),
                         "envelope breaches in 60.0 % of flights, data shortfalls in 40.0 %")

    def test_a_cheaper_baseline_by_how_much(self):
        naive = dict(energy_mean_J=100.0, p_any=0.005, premium=0.02)
        self.assertEqual(_why(1, self.BOUNDED, naive),
                         "the naive baseline's plan is 2.9 % cheaper, at P(any) 0.50 %")
        self.assertEqual(_why(2, self.BOUNDED, naive), "the naive baseline's premium: 2.0 %")

    def test_no_baseline(self):
        self.assertIn("no naive candidate", _why(1, self.BOUNDED, {}))
        self.assertEqual(_why(2, self.BOUNDED, {}), "")


class Bisection(unittest.TestCase):
    def test_converges_from_above_to_the_threshold(self):
        tried = []

        def meets(s):
            tried.append(s)
            return s >= 1.23

        least = least_meeting_scale(meets, 1.0, 1.5, 4)
        self.assertEqual(tried[0], 1.5)  # the upper end first: is there anything to find?
        self.assertEqual(len(tried), 5)
        self.assertGreaterEqual(least, 1.23)
        self.assertLessEqual(least - 1.23, 0.5 / 2 ** 4)
        self.assertIn(least, tried)  # a scale that was solved and met, never interpolated

    def test_nothing_meets_at_the_upper_end(self):
        tried = []
        self.assertIsNone(least_meeting_scale(lambda s: tried.append(s) or False, 1, 1.5, 4))
        self.assertEqual(tried, [1.5])

    def test_lower_end_meeting_converges_to_it(self):
        self.assertAlmostEqual(least_meeting_scale(lambda s: True, 1.0, 1.5, 3), 1.0625)

    def test_a_spent_budget_keeps_the_least_found(self):
        answers = iter([True, True, None])  # 1.5 met, 1.25 met, then no more solves
        self.assertEqual(least_meeting_scale(lambda s: next(answers), 1.0, 1.5, 4), 1.25)


class Screening(unittest.TestCase):
    def test_only_an_interval_wholly_above_eps_stops_a_candidate(self):
        self.assertTrue(clearly_beyond({"p_any_ci95": [0.0101, 0.05]}, 0.01))
        self.assertFalse(clearly_beyond({"p_any_ci95": [0.01, 0.05]}, 0.01))
        self.assertFalse(clearly_beyond({}, 0.01))


class Budget(unittest.TestCase):
    def test_solve_count(self):
        budget = SearchBudget(2, 100.0, clock=lambda: 0.0)
        self.assertEqual([budget.take() for _ in range(3)], [True, True, False])
        self.assertEqual(budget.stopped, "2 solves")

    def test_wall_time_from_the_first_candidate(self):
        now = [50.0]
        budget = SearchBudget(10, 10.0, clock=lambda: now[0])
        self.assertTrue(budget.take())
        now[0] = 60.0
        self.assertTrue(budget.take())
        now[0] = 60.1
        self.assertFalse(budget.take())
        self.assertEqual(budget.stopped, "10 s")


class NaiveChoice(unittest.TestCase):
    CANDIDATES = [dict(p_any=0.009, energy_mean_J=120.0), dict(p_any=0.0101, energy_mean_J=100.0),
                  dict(p_any=0.01, energy_mean_J=110.0), dict(status="failed"),
                  dict(p_any=0.0, energy_mean_J=None)]

    def test_cheapest_within_eps(self):
        self.assertEqual(cheapest_meeting(self.CANDIDATES, 0.01)["energy_mean_J"], 110.0)

    def test_none_meets(self):
        self.assertIsNone(cheapest_meeting(self.CANDIDATES, 0.001))

    def test_candidate_scales_data_and_raises_the_envelope_margins(self):
        scenario = {"buoys": [{"data_bits": 1e9}, {"data_bits": 2e9}],
                    "wind": {"velocity": [-3.0, 4.0]}, "params": {"v_max": 40}}
        params = {"v_stall": 3.0, "a_max": 5.0}
        c = naive_candidate(scenario, params, wind_speed(scenario), 1.25, 2.0, 0.6)
        self.assertEqual([b["data_bits"] for b in c["buoys"]], [1.25e9, 2.5e9])
        self.assertEqual(c["params"], {"v_max": 40, "v_stall": 7.0, "a_max": 3.0})
        self.assertEqual(scenario["buoys"][0]["data_bits"], 1e9)  # the original untouched

    def test_wind_speed_of_either_form(self):
        self.assertEqual(wind_speed({"wind": {"speed": 10, "from_deg": 180}}), 10.0)
        self.assertEqual(wind_speed({}), 0.0)


if __name__ == "__main__":
    unittest.main()
