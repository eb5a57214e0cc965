// What both trajectory optimisers (the exact NLP and the SCA subproblem) are given.
#pragma once

#include <vector>

#include "solver/plan.h"

namespace buoyplan::internal {

struct FlightSetup {
  std::vector<Buoy> buoys;
  Vec2 wind = Vec2::Zero();
  Parameters params;
  Boundary boundary;
  Trajectory initial;               // starting point; its grid (N+1 slots) is kept
  Schedule schedule;                // starting TDMA times (fixed in an SCA subproblem)
  double slot_lo = 0, slot_hi = 0;  // bounds on the slot length; equal = fixed duration
  // Energy (J) charged per unit of relative data shortfall, so that a scenario that cannot
  // collect everything still yields its best attempt. Large: an exact penalty.
  double penalty_J = 0;

  int slots() const { return initial.num_slots(); }
  int num_buoys() const { return static_cast<int>(buoys.size()); }
  // Reference scales for Ipopt's variable and constraint scaling.
  static constexpr double kPosition = 100.0;  // m
  static constexpr double kSpeed = 10.0;      // m/s
  static constexpr double kPower = 100.0;     // W
};

}  // namespace buoyplan::internal
