// The paper's chain-like flight (Section V-A), shared by the solver tests.
#pragma once

#include "solver/plan.h"

namespace buoyplan::testing {

// Tests check what a solve finds, not how fast (GUIDE: no timing threshold in a test). The
// default 60 s wall-clock limit is one: on a loaded shared machine a solve that would end
// optimal ends time_limit, and a test fails for the load, not for a bug. Iteration limits
// still bound every solve.
constexpr double kNoWallClockLimit_s = 3600;

// One buoy at the origin, q0 = (-600, 0), qF = (600, 0). wind_x > 0 is a tailwind.
inline Scenario chain_flight(double data_bits, double wind_x, Method method = Method::kNlp) {
  Scenario s;
  s.buoys = {{"b1", Vec2(0, 0), data_bits}};
  s.wind = Vec2(wind_x, 0);
  std::get<TransitMission>(s.mission).start = Vec2(-600, 0);
  std::get<TransitMission>(s.mission).end = Vec2(600, 0);
  s.solver.method = method;
  s.solver.time_limit_s = kNoWallClockLimit_s;
  return s;
}

}  // namespace buoyplan::testing
