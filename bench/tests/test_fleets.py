"""Issue 26's section without a server: flight times in the wind (solver/tour.cpp's formula),
the clusters, the best order of a few stops, the assignment of a fleet plan, two plans
compared, a fleet plan's figures from its aircraft's checks, and the verdicts of its goals."""

import math
import unittest

from buoybench import verdicts as v
from buoybench.fleet_measure import (assignment, cluster_owners, clusters, fleet_figures,
                                     flight_time, part_scenario, range_airspeed,
                                     ranked_assignments, round_trip_s, same_plan, tour_time_s)
from buoybench.sections.fleets import _example_met, _stretch

PAPER = {"A": 9.26e-4, "C": 2250.0, "v_stall": 3.0}


def buoy(name, x, y, data=1e8):
    return {"id": name, "position": [x, y], "data_bits": data}


def fleet_plan(parts, energy=None, baseline=None, objective="energy"):
    """A fleet plan document of PARTS: (uav, buoys, energy_J)."""
    return {"objective": objective,
            "energy_J": sum(e for _, _, e in parts) if energy is None else energy,
            "baseline": baseline or {"energy_J": 1e9, "fits": True},
            "fleet": [{"uav": u, "buoys": list(b), "energy_J": e} for u, b, e in parts]}


def checked(uav, buoys, energy, bits, battery=7e4):
    """One row of fleet_measure.checked_parts: the aircraft's re-checked figures."""
    return dict(uav=uav, buoys=buoys, flies=bool(buoys), checked=True,
                checked_energy_J=energy, plan_buoys=buoys, checked_bits=bits,
                within_battery=v.within_battery(energy, battery))


class FlightTime(unittest.TestCase):
    def test_calm_is_length_over_airspeed(self):
        self.assertAlmostEqual(flight_time([0, 0], [3000, 4000], [0, 0], 40.0), 125.0)

    def test_along_the_wind_ground_speed_adds_the_wind(self):
        self.assertAlmostEqual(flight_time([0, 0], [1000, 0], [10, 0], 40.0), 20.0)
        self.assertAlmostEqual(flight_time([1000, 0], [0, 0], [10, 0], 40.0), 1000 / 30)

    def test_across_the_wind_the_crab_costs_ground_speed(self):
        self.assertAlmostEqual(flight_time([0, 0], [0, 1000], [10, 0], 40.0),
                               1000 / math.sqrt(40 ** 2 - 10 ** 2))

    def test_a_round_trip_along_the_wind_takes_longer_than_in_calm(self):
        calm = round_trip_s([0, 0], [4000, 0], [0, 0], 40.0)
        windy = round_trip_s([0, 0], [4000, 0], [10, 0], 40.0)
        self.assertAlmostEqual(calm, 200.0)
        self.assertAlmostEqual(windy, 4000 / 50 + 4000 / 30)
        self.assertGreater(windy, calm)

    def test_no_distance_no_time(self):
        self.assertEqual(flight_time([5, 5], [5, 5], [10, 0], 40.0), 0.0)

    def test_range_airspeed_least_power_or_above_the_wind(self):
        self.assertAlmostEqual(range_airspeed(PAPER, [10, 0]), (2250 / 9.26e-4) ** 0.25)
        self.assertAlmostEqual(range_airspeed(PAPER, [0, 45]), 46.0)


class Clusters(unittest.TestCase):
    def test_single_linkage_chains_within_the_radius(self):
        buoys = [buoy("a", 0, 0), buoy("far", 5000, 0), buoy("b", 250, 0), buoy("c", 500, 0)]
        self.assertEqual(clusters(buoys, 300), [["a", "b", "c"], ["far"]])

    def test_at_the_radius_together_beyond_it_apart(self):
        self.assertEqual(clusters([buoy("a", 0, 0), buoy("b", 300, 0)], 300), [["a", "b"]])
        self.assertEqual(clusters([buoy("a", 0, 0), buoy("b", 301, 0)], 300), [["a"], ["b"]])

    def test_best_order_over_every_permutation(self):
        # Out along a line and back: the order 1000, 2000 flies 4000 m, any other more.
        points = [[2000, 0], [1000, 0]]
        self.assertAlmostEqual(tour_time_s([0, 0], points, [0, 0], 40.0), 100.0)
        self.assertEqual(tour_time_s([0, 0], [], [0, 0], 40.0), 0.0)

    def test_assignments_ranked_by_flight_time_at_most_two_each(self):
        buoys = [buoy("w", -1000, 0), buoy("e", 1000, 0), buoy("e2", 1100, 0)]
        groups = [["w"], ["e", "e2"]]
        launches = {"left": [-1200, 0], "right": [1200, 0]}
        ranked = ranked_assignments(groups, buoys, launches, [0, 0], 40.0, 1)
        self.assertEqual([owners for _, owners in ranked], [("left", "right"), ("right", "left")])
        self.assertAlmostEqual(ranked[0][0], (2 * 200 + 2 * 150) / 40.0)
        self.assertEqual(len(ranked_assignments(groups, buoys, launches, [0, 0], 40.0, 2)), 4)

    def test_cluster_owners_names_a_split_cluster_none(self):
        plan = fleet_plan([("west", ["a1", "a2"], 1.0), ("east", ["b1"], 1.0),
                           ("north", ["b2"], 1.0)])
        self.assertEqual(cluster_owners(plan, [["a1", "a2"], ["b1", "b2"]]), ["west", None])


class Plans(unittest.TestCase):
    def test_assignment_sorts_each_aircraft_buoys(self):
        plan = fleet_plan([("west", ["a2", "a1"], 1.0), ("east", [], 0.0)])
        self.assertEqual(assignment(plan), {"west": ["a1", "a2"], "east": []})

    def test_same_plan_to_1e_9(self):
        a = fleet_plan([("west", ["a1"], 5e4), ("east", ["b1"], 6e4)])
        b = fleet_plan([("east", ["b1"], 6e4 * (1 + 5e-10)), ("west", ["a1"], 5e4)])
        self.assertTrue(same_plan(a, b))
        c = fleet_plan([("west", ["a1"], 5e4), ("east", ["b1"], 6e4 * (1 + 1e-8))])
        self.assertFalse(same_plan(a, c))

    def test_other_buoys_are_another_plan(self):
        a = fleet_plan([("west", ["a1"], 5e4), ("east", ["b1"], 6e4)])
        b = fleet_plan([("west", ["b1"], 5e4), ("east", ["a1"], 6e4)])
        self.assertFalse(same_plan(a, b))
        self.assertFalse(same_plan(a, None))

    def test_part_scenario_is_the_tour_the_plan_echoes(self):
        tour = {"buoys": [buoy("a1", 0, 0)], "wind": {"velocity": [1, 2]},
                "mission": {"type": "tour"}, "params": PAPER, "trajectory": [], "legs": []}
        scenario = part_scenario({"origin": {"lat": 1, "lon": 2}}, {"plan": tour})
        self.assertEqual(sorted(scenario), ["buoys", "mission", "origin", "params", "wind"])


class Figures(unittest.TestCase):
    DATA = {"a1": 1e8, "b1": 2e8}

    def figures(self, parts, **plan):
        energies = [(p["uav"], p["buoys"], p["checked_energy_J"]) for p in parts]
        return fleet_figures(fleet_plan(energies, **plan), parts, self.DATA)

    def test_a_plan_that_meets_every_goal(self):
        f = self.figures([checked("west", ["a1"], 3e4, [1e8]),
                          checked("east", ["b1"], 4e4, [2e8])])
        self.assertEqual(f, dict(each_buoy_once=True, all_data_in=True, all_within_battery=True,
                                 all_checked=True, energy_agrees=True, never_worse=True))

    def test_data_short_by_more_than_the_tolerance(self):
        f = self.figures([checked("west", ["a1"], 3e4, [1e8]),
                          checked("east", ["b1"], 4e4, [2e8 * (1 - 2e-4)])])
        self.assertFalse(f["all_data_in"])

    def test_a_buoy_nobody_serves(self):
        f = self.figures([checked("west", ["a1"], 3e4, [1e8]), checked("east", [], 0.0, [])])
        self.assertFalse(f["each_buoy_once"])
        self.assertFalse(f["all_data_in"])

    def test_an_aircraft_beyond_its_battery(self):
        f = self.figures([checked("west", ["a1"], 7.1e4, [1e8]),
                          checked("east", ["b1"], 4e4, [2e8])])
        self.assertFalse(f["all_within_battery"])

    def test_worse_than_the_baseline(self):
        parts = [checked("west", ["a1"], 3e4, [1e8]), checked("east", ["b1"], 4e4, [2e8])]
        self.assertFalse(self.figures(parts, baseline={"energy_J": 6.9e4, "fits": True})
                         ["never_worse"])
        self.assertTrue(self.figures(parts, baseline={"energy_J": 6.9e4, "fits": False})
                        ["never_worse"])

    def test_the_plan_energy_not_the_sum_of_its_aircraft(self):
        parts = [checked("west", ["a1"], 3e4, [1e8]), checked("east", ["b1"], 4e4, [2e8])]
        self.assertFalse(fleet_figures(fleet_plan([("west", ["a1"], 3e4),
                                                   ("east", ["b1"], 4e4)], energy=6.9e4),
                                       parts, self.DATA)["energy_agrees"])


class ExampleVerdict(unittest.TestCase):
    MET = dict(each_buoy_once=True, all_data_in=True, all_within_battery=True,
               all_checked=True, energy_agrees=True, never_worse=True)

    def test_met_only_when_every_figure_is(self):
        self.assertTrue(_example_met({"figures": self.MET}))
        for key in self.MET:
            self.assertFalse(_example_met({"figures": dict(self.MET, **{key: False})}), key)
        self.assertFalse(_example_met({}))  # no plan

    def test_a_round_trip_stretched_by_the_wind(self):
        along = round_trip_s([0, 0], [4000, 0], [10, 0], 40.0) / round_trip_s(
            [0, 0], [4000, 0], [0, 0], 40.0)
        across = round_trip_s([0, 0], [0, 4000], [10, 0], 40.0) / round_trip_s(
            [0, 0], [0, 4000], [0, 0], 40.0)
        self.assertAlmostEqual(_stretch([10, 0], 40.0, 1.0), along)
        self.assertAlmostEqual(_stretch([10, 0], 40.0, 0.5), across)


class Verdicts(unittest.TestCase):
    def test_data_in_at_and_beyond_the_tolerance(self):
        self.assertTrue(v.fleet_data_in({"a": 1e8 * (1 - 1e-4)}, {"a": 1e8}))
        self.assertFalse(v.fleet_data_in({"a": 1e8 * (1 - 2e-4)}, {"a": 1e8}))
        self.assertFalse(v.fleet_data_in({}, {"a": 1e8}))

    def test_within_battery(self):
        self.assertTrue(v.within_battery(7e4, 7e4))
        self.assertFalse(v.within_battery(7e4 + 1, 7e4))
        self.assertIsNone(v.within_battery(None, 7e4))

    def test_never_worse_at_equality(self):
        self.assertTrue(v.never_worse_than_baseline(5e4, 5e4, True))
        self.assertFalse(v.never_worse_than_baseline(5e4 * (1 + 1e-6), 5e4, True))
        self.assertIsNone(v.never_worse_than_baseline(None, 5e4, True))

    def test_speedup_at_and_below_the_goal(self):
        self.assertTrue(v.speedup_met(v.speedup(32.0, 20.0)))
        self.assertFalse(v.speedup_met(v.speedup(31.9, 20.0)))
        self.assertIsNone(v.speedup_met(v.speedup(None, 20.0)))

    def test_large_fleet_within_120_s(self):
        self.assertTrue(v.under(119.9, v.FLEET_LARGE_GOAL_S))
        self.assertFalse(v.under(120.1, v.FLEET_LARGE_GOAL_S))

    def test_one_tour_beyond_every_battery(self):
        self.assertTrue(v.beyond_every_battery(8e4, [7e4, 7e4, 7e4]))
        self.assertFalse(v.beyond_every_battery(6e4, [7e4, 5e4]))
        self.assertIsNone(v.beyond_every_battery(None, [7e4]))

    def test_at_least_three_example_fleets_each_met(self):
        self.assertTrue(v.example_fleets_met([True, True, True]))
        self.assertFalse(v.example_fleets_met([True, True]))
        self.assertFalse(v.example_fleets_met([True, False, True, True]))

    def test_assigns_differently(self):
        self.assertTrue(v.assigns_differently({"w": ["a"], "e": ["b"]},
                                              {"w": ["b"], "e": ["a"]}))
        self.assertFalse(v.assigns_differently({"w": ["a"]}, {"w": ["a"]}))
        self.assertIsNone(v.assigns_differently(None, {"w": ["a"]}))


if __name__ == "__main__":
    unittest.main()
