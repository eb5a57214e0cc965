"""Issue 25's section without a server: the percentiles and the histogram of the latencies,
the mid-lap states built from a plan document, the draw of the calls, what the evaluator is
sent and how an answer is judged."""

import math
import unittest

from buoybench import verdicts as v
from buoybench.replan_measure import (bits_before, channel_rate, draw_calls,
                                      judge, lap_state, rest_scenario)
from buoybench.sections.replan import histogram, latency_figures
from buoybench.stats import percentile

PARAMS = {"bandwidth_hz": 1e6, "snr_ref_db": 70.0, "altitude_m": 100.0}


def plan_document(entry=None, laps=15):
    """A lap of three slots around one buoy at the origin (lap figures as the evaluator sums
    them), flown in a 10 m/s wind from the south."""
    points = [{"t": 0.5 * n, "x": 100.0 * n, "y": -50.0, "vx": 20.0, "vy": -10.0}
              for n in range(4)]
    plan = {"trajectory": points, "schedule": [[0.5], [0.25], [0.1]], "params": PARAMS,
            "buoys": [{"position": [0.0, 0.0], "data_bits": 6e9}], "laps": laps,
            "wind": {"velocity": [0.0, 10.0]}}
    plan["lap"] = {"duration_s": 1.5, "collected_bits": bits_before(plan, 3)}
    if entry:
        plan["entry"] = entry
    return plan


class Percentiles(unittest.TestCase):
    def test_nearest_rank_of_two_hundred(self):
        xs = list(range(200, 0, -1))  # unsorted on purpose
        self.assertEqual(percentile(xs, 50), 100)
        self.assertEqual(percentile(xs, 95), 190)
        self.assertEqual(percentile(xs, 99), 198)
        self.assertEqual(percentile(xs, 100), 200)

    def test_always_a_measured_value(self):
        self.assertEqual(percentile([3.0], 99), 3.0)
        self.assertEqual(percentile([1.0, 2.0], 50), 1.0)
        self.assertEqual(percentile([None, 5.0, None], 95), 5.0)
        self.assertIsNone(percentile([None], 50))

    def test_latency_figures_client_and_server(self):
        rows = [{"latency_ms": float(i), "server_elapsed_ms": i / 10.0} for i in range(1, 101)]
        f = latency_figures(rows)
        self.assertEqual((f["p50_ms"], f["p95_ms"], f["p99_ms"], f["max_ms"]),
                         (50.0, 95.0, 99.0, 100.0))
        self.assertEqual((f["server_p50_ms"], f["server_p95_ms"]), (5.0, 9.5))

    def test_histogram_narrowest_width_within_the_bins(self):
        self.assertEqual(histogram([0.2, 0.7, 1.9], widths=(0.5, 1), max_bins=4),
                         [(0.0, 0.5, 1), (0.5, 1.0, 1), (1.0, 1.5, 0), (1.5, 2.0, 1)])
        self.assertEqual(histogram([0.2, 2.5], widths=(0.5, 1), max_bins=4),
                         [(0, 1, 1), (1, 2, 0), (2, 3, 1)])


class MidLapStates(unittest.TestCase):
    def test_rate_right_above_the_buoy(self):
        self.assertAlmostEqual(channel_rate(PARAMS, (0, 0), (0, 0)), 1e6 * math.log2(1001))

    def test_bits_before_a_point_are_its_slots(self):
        plan = plan_document()
        first = 0.5 * channel_rate(PARAMS, (0, -50), (0, 0))
        second = 0.25 * channel_rate(PARAMS, (100, -50), (0, 0))
        self.assertEqual(bits_before(plan, 0), [0.0])
        self.assertAlmostEqual(bits_before(plan, 2)[0], first + second)

    def test_state_on_the_track_in_ground_velocity(self):
        state = lap_state(plan_document(), 3, 1)
        self.assertEqual(state["position"], [100.0, -50.0])
        self.assertEqual(state["velocity"], [20.0, 0.0])  # airspeed (20, -10) + wind (0, 10)
        self.assertEqual(state["lap"], 3)
        self.assertAlmostEqual(state["time_s"], 2 * 1.5 + 0.5)

    def test_collected_so_far_counts_the_laps_before(self):
        plan = plan_document()
        lap = plan["lap"]["collected_bits"][0]
        self.assertAlmostEqual(lap_state(plan, 2, 0)["collected_bits"][0], lap)
        # The end of lap 3's slots is where lap 4 begins.
        self.assertAlmostEqual(lap_state(plan, 3, 3)["collected_bits"][0],
                               lap_state(plan, 4, 0)["collected_bits"][0])

    def test_the_entry_leg_comes_first(self):
        plan = plan_document({"duration_s": 20.0, "collected_bits": [1e8]})
        state = lap_state(plan, 2, 1)
        self.assertAlmostEqual(state["time_s"], 20.0 + 1.5 + 0.5)
        self.assertAlmostEqual(state["collected_bits"][0],
                               1e8 + plan["lap"]["collected_bits"][0] + bits_before(plan, 1)[0])

    def test_calls_are_seeded_inside_laps_two_to_m_minus_one(self):
        plan = plan_document(laps=4)
        calls = draw_calls(plan, 300, seed=5, wind_std_mps=2.0)
        self.assertEqual(calls, draw_calls(plan, 300, seed=5, wind_std_mps=2.0))
        self.assertNotEqual(calls, draw_calls(plan, 300, seed=6, wind_std_mps=2.0))
        self.assertEqual({c["state"]["lap"] for c in calls}, {2, 3})
        self.assertEqual({c["_point"] for c in calls}, {0, 1, 2})
        north = [c["wind"]["velocity"][1] for c in calls]
        self.assertAlmostEqual(sum(north) / len(north), 10.0, delta=0.4)
        self.assertTrue(all("deadline_ms" not in c for c in calls))


class JudgingAnAnswer(unittest.TestCase):
    ANSWER = {"status": "feasible", "energy_J": 5e4, "collected_bits": [4e9],
              "violations": {"feasible": True}, "buoys": [{"data_bits": 4e9}],
              "wind": {"velocity": [1, 11]}, "mission": {"type": "cyclical", "start": [1, 2]},
              "params": PARAMS, "replan": {}, "entry": {"trajectory": []}}

    def test_the_rest_scenario_is_the_echo(self):
        self.assertEqual(rest_scenario(self.ANSWER),
                         {k: self.ANSWER[k] for k in ("buoys", "wind", "mission", "params")})

    def test_passes_with_the_evaluators_numbers(self):
        verdict = judge(self.ANSWER, {"energy_J": 5e4 * (1 + 1e-10), "feasible": True},
                        [2e9], [6e9])
        self.assertEqual(verdict, dict(energy_agrees=True, feasibility_agrees=True,
                                       data_in=True, passed=True))

    def test_energy_beyond_1e9_or_another_feasibility_fails(self):
        self.assertFalse(judge(self.ANSWER, {"energy_J": 5e4 * (1 + 2e-9), "feasible": True},
                               [2e9], [6e9])["passed"])
        self.assertFalse(judge(self.ANSWER, {"energy_J": 5e4, "feasible": False},
                               [2e9], [6e9])["passed"])

    def test_data_short_beyond_1e4(self):
        self.assertTrue(v.replan_data_in([2e9], [4e9 * (1 - 1e-4)], [6e9]))
        verdict = judge(self.ANSWER, {"energy_J": 5e4, "feasible": True}, [1.99e9], [6e9])
        self.assertEqual((verdict["data_in"], verdict["passed"]), (False, False))

    def test_data_is_not_asked_of_a_failed_answer(self):
        failed = dict(self.ANSWER, status="infeasible", violations={"feasible": False})
        verdict = judge(failed, {"energy_J": 5e4, "feasible": False}, [0.0], [6e9])
        self.assertEqual((verdict["data_in"], verdict["passed"]), (None, True))

    def test_latency_goals_at_their_bounds(self):
        self.assertTrue(v.latency_within(100.0, v.REPLAN_P95_GOAL_MS))
        self.assertFalse(v.latency_within(100.01, v.REPLAN_P95_GOAL_MS))
        self.assertFalse(v.latency_within(250.5, v.REPLAN_P99_GOAL_MS))
        self.assertIsNone(v.latency_within(None, v.REPLAN_P95_GOAL_MS))
        self.assertTrue(v.all_passed(200, 200))
        self.assertFalse(v.all_passed(199, 200))
        self.assertIsNone(v.all_passed(0, 0))


if __name__ == "__main__":
    unittest.main()
