// The paper's chain-like flight (Section V-A), shared by the solver tests.
#pragma once

#include "solver/plan.h"

namespace buoyplan::testing {

// A time limit no solve in these tests reaches: an outcome a test asserts must not depend on
// how loaded the machine is (a 2-core CI box at load 10 ran 60 s solves out of time).
constexpr double kUnboundedTestTime = 3600.0;

// One buoy at the origin, q0 = (-600, 0), qF = (600, 0). wind_x > 0 is a tailwind.
inline Scenario chain_flight(double data_bits, double wind_x, Method method = Method::kNlp) {
  Scenario s;
  s.buoys = {{"b1", Vec2(0, 0), data_bits}};
  s.wind = Vec2(wind_x, 0);
  s.mission.start = Vec2(-600, 0);
  s.mission.end = Vec2(600, 0);
  s.solver.method = method;
  s.solver.time_limit_s = kUnboundedTestTime;
  return s;
}

}  // namespace buoyplan::testing
