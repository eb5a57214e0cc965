// The flown simulator's scenarios, shared by its tests and the exports' (flight_sim_test,
// export_flight_test): a transit, a cyclical plan with an entry and a tour, small enough to
// solve in the test, each solved once per test binary.
#pragma once

#include <utility>
#include <vector>

#include "solver/solve.h"
#include "test_scenarios.h"

namespace buoyplan::testing {

// The plan's own path, as the evaluator judges it.
inline FlownPlan flown(const Plan& p) {
  FlownPlan f{p.trajectory, p.schedule, p.cyclical ? p.cyclical->laps : 1, std::nullopt, {}};
  if (p.cyclical && p.cyclical->entry)
    f.entry = p.cyclical->entry->trajectory, f.entry_schedule = p.cyclical->entry->schedule;
  return f;
}

// 300 Mbit over 1200 m into a 5 m/s headwind: the chain of test_scenarios.h.
inline const Scenario& transit() {
  static const Scenario s = chain_flight(3e8, -5);
  return s;
}

// Five laps of an 8-shape around one buoy in a 10 m/s wind from the south, entered from
// (-800, -300): an entry part, then a lap flown five times.
inline const Scenario& cyclical() {
  static const Scenario s = [] {
    Scenario c;
    c.mission = CyclicalMission{5, Pattern::kEight, std::nullopt, Vec2(-800, -300)};
    c.buoys = {{"b1", Vec2(0, 0), 1.5e9}};
    c.wind = Vec2(0, 10);
    c.solver.time_limit_s = kNoWallClockLimit_s;
    return c;
  }();
  return s;
}

// A loiter at a far buoy between two transits that collect from a near one: legs of
// different slots in one trajectory.
inline const Scenario& tour() {
  static const Scenario s = [] {
    Scenario t;
    t.mission = TourMission{Vec2(0, 0), Vec2(3000, 0)};
    t.buoys = {{"far", Vec2(2000, 1000), 1.5e9}, {"near", Vec2(800, 100), 1e8}};
    t.wind = Vec2(-5, 0);
    t.solver.time_limit_s = kNoWallClockLimit_s;
    return t;
  }();
  return s;
}

inline const Plan& solved(const Scenario& s) {
  static std::vector<std::pair<const Scenario*, Plan>> plans;
  for (const auto& [scenario, plan] : plans)
    if (scenario == &s) return plan;
  return plans.emplace_back(&s, solve(s)).second;
}

}  // namespace buoyplan::testing
