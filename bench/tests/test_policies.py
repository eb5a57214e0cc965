"""Issue 25's four-policy section without a solver: the cell's scenarios, the laps of breaches,
the pairing of the online policy with the clairvoyant plans, and the goals' verdicts."""

import unittest

from buoybench import verdicts as v
from buoybench.policies_measure import (breach_counts, cell_scenario, clairvoyant_scenario,
                                        episode_rows, gusts_only, lap_of, paired,
                                        paired_figures, plan_lap_timing)
from buoybench.sections.policies import online_verdicts

FORECAST = {"buoys": [{"data_bits": 6e9}], "wind": {"speed": 10, "from_deg": 180},
            "params": {"a_max": 5}, "mission": {"type": "cyclical"}}


def episode(draw, energy_J, breaches=(), data_in=True):
    return dict(draw=draw, energy_J=energy_J, data_in=data_in, envelope=bool(breaches),
                battery=False, replans=3, mean_wind=[0.1 * draw, 10.0],
                breaches=[{"kind": k, "time_s": t} for k, t in breaches])


class CellScenarios(unittest.TestCase):
    def test_a_cell_adds_its_uncertainty_and_battery_and_keeps_the_forecast(self):
        s = cell_scenario(FORECAST, 2.0, {"gust_std_mps": 1.0, "gust_time_s": 5.0}, 1.3e5)
        self.assertEqual(s["wind"], {"speed": 10, "from_deg": 180, "uncertainty": {
            "std_mps": 2.0, "gust_std_mps": 1.0, "gust_time_s": 5.0}})
        self.assertEqual(s["params"], {"a_max": 5, "battery_J": 1.3e5})
        self.assertNotIn("uncertainty", FORECAST["wind"])  # the forecast is not changed

    def test_the_clairvoyant_flies_in_gusts_alone(self):
        s = gusts_only(clairvoyant_scenario(FORECAST, [1.5, 9.0]),
                       {"gust_std_mps": 1.0, "gust_time_s": 5.0})
        self.assertEqual(s["wind"], {"velocity": [1.5, 9.0], "uncertainty": {
            "std_mps": 0, "gust_std_mps": 1.0, "gust_time_s": 5.0}})

    def test_the_clairvoyant_knows_the_true_mean_exactly(self):
        s = clairvoyant_scenario(cell_scenario(FORECAST, 2.0, {}, 1.0), [1.5, 9.0])
        self.assertEqual(s["wind"], {"velocity": [1.5, 9.0]})


class BreachLaps(unittest.TestCase):
    def test_laps_count_from_the_entry(self):
        self.assertEqual(lap_of(5.0, 10.0, 50.0), 0)
        self.assertEqual(lap_of(10.0, 10.0, 50.0), 1)
        self.assertEqual(lap_of(59.9, 10.0, 50.0), 1)
        self.assertEqual(lap_of(60.0, 10.0, 50.0), 2)

    def test_the_entry_is_what_the_laps_leave_over(self):
        self.assertEqual(plan_lap_timing({"duration_s": 110.0, "laps": 2,
                                          "lap": {"duration_s": 50.0}}), (10.0, 50.0))

    def test_an_episode_counts_once_per_kind_and_lap(self):
        eps = [episode(0, 1.0, [("above_max_acceleration", 12.0),
                                ("above_max_acceleration", 20.0), ("below_stall", 70.0)]),
               episode(1, 1.0, [("above_max_acceleration", 65.0)]), episode(2, 1.0)]
        self.assertEqual(breach_counts(eps, 10.0, 50.0), {
            "kinds": {"above_max_acceleration": 2, "below_stall": 1},
            "laps": {"1": 1, "2": 2}})

    def test_the_first_k_keep_their_mean_wind(self):
        rows = episode_rows([episode(d, 1.0) for d in range(3)], 2)
        self.assertEqual([("mean_wind" in r) for r in rows], [True, True, False])
        self.assertNotIn("breaches", rows[0])


class Pairing(unittest.TestCase):
    ONLINE = [dict(draw=d, energy_J=e) for d, e in ((0, 110.0), (1, 103.0), (2, 200.0),
                                                    (3, 120.0))]
    CLAIRVOYANT = [dict(draw=1, energy_J=90.0, status="optimal"),
                   dict(draw=0, energy_J=100.0, status="feasible"),
                   dict(draw=2, energy_J=100.0, status="failed"),
                   dict(draw=3, energy_J=80.0, status="optimal")]

    def test_pairs_by_draw_without_unusable_clairvoyant_plans(self):
        self.assertEqual(paired(self.ONLINE, self.CLAIRVOYANT),
                         ([110.0, 103.0, 120.0], [100.0, 90.0, 80.0]))

    def test_median_of_ratios_and_the_medians_themselves(self):
        f = paired_figures(self.ONLINE, self.CLAIRVOYANT)
        self.assertEqual(f["pairs"], 3)
        self.assertAlmostEqual(f["median_ratio"], 103.0 / 90.0)  # of 1.10, 1.144, 1.50,
        self.assertEqual(f["online_median_J"], 110.0)  # not 110 / 90, the medians' ratio
        self.assertEqual(f["clairvoyant_median_J"], 90.0)

    def test_the_floor_is_the_clairvoyant_plan_flown_in_gusts_when_it_was(self):
        flown = [dict(c, flown_energy_J=c["energy_J"] * 1.1) for c in self.CLAIRVOYANT]
        flown[0]["flown_energy_J"] = None  # not flown: its planned energy stands
        for got, want in zip(paired(self.ONLINE, flown)[1], [110.0, 90.0, 88.0]):
            self.assertAlmostEqual(got, want)

    def test_no_pairs_no_figures(self):
        f = paired_figures(self.ONLINE, [])
        self.assertEqual((f["pairs"], f["median_ratio"]), (0, None))


class Goals(unittest.TestCase):
    def test_shares_at_the_goal_meet_it(self):
        self.assertTrue(v.share_at_least(0.99, v.POLICY_DATA_IN_GOAL))
        self.assertFalse(v.share_at_least(0.988, v.POLICY_DATA_IN_GOAL))
        self.assertIsNone(v.share_at_least(None, v.POLICY_DATA_IN_GOAL))

    def test_the_gap_to_the_clairvoyant_is_at_most_three_percent(self):
        self.assertTrue(v.clairvoyant_gap_within(1.03))
        self.assertFalse(v.clairvoyant_gap_within(1.0301))

    def test_below_every_other_is_strict_and_needs_them_all(self):
        self.assertTrue(v.below_every(99.0, [100.0, 101.0]))
        self.assertFalse(v.below_every(100.0, [100.0, 101.0]))
        self.assertIsNone(v.below_every(99.0, [100.0, None]))

    def test_a_goal_over_cells(self):
        self.assertTrue(v.every_cell([True, True]))
        self.assertFalse(v.every_cell([True, None, False]))
        self.assertIsNone(v.every_cell([True, None]))
        self.assertIsNone(v.every_cell([]))

    def test_the_online_cell(self):
        online = dict(data_in=0.995, envelope=0.02, paired_median_ratio=1.02,
                      energy_median_J=95.0)
        got = online_verdicts(online, dict(energy_median_J=96.0), dict(energy_median_J=94.0))
        self.assertEqual([met for _, met in got], [True, False, True, False])
        self.assertAlmostEqual(got[1][0], 0.98)   # the share with no envelope breach
        self.assertAlmostEqual(got[2][0], 0.02)   # the gap, not the ratio


if __name__ == "__main__":
    unittest.main()
