// TDMA time allocation for a fixed trajectory: the paper's "linear programming" step.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "solver/plan.h"

namespace buoyplan {

struct ScheduleResult {
  bool feasible = false;  // every buoy's data fits: min_ratio >= 1
  double min_ratio = 0;   // max over schedules of min_k collected_k / Q_k
  Schedule schedule;      // the schedule reaching min_ratio
  std::string raw_status;
};

// Finds tau_k[n] >= 0 with sum_k tau_k[n] <= slot_s that maximises the smallest ratio of
// collected to required bits over the buoys (buoys needing no data are left out of the
// minimum). points holds q[0..N], one per slot. One LP, solved by Ipopt, for any K; at the
// deadline Ipopt stops and the schedule is its last iterate (feasible says what it reaches).
// One LP of 20 000 slots and 20 buoys takes minutes: a solve's phases pass its deadline.
using Deadline = std::chrono::steady_clock::time_point;
inline constexpr Deadline kNoDeadline = Deadline::max();
ScheduleResult schedule_lp(const std::vector<Buoy>& buoys, const Parameters& params,
                           const std::vector<Vec2>& points, double slot_s,
                           Deadline deadline = kNoDeadline);

// The same LP over a trajectory's slots: the points q[0..N] (each slot starts at one; the
// last point q[N+1] starts none) and its slot length.
ScheduleResult schedule_lp(const std::vector<Buoy>& buoys, const Parameters& params,
                           const Trajectory& trajectory, Deadline deadline = kNoDeadline);

// The LP's optimum alone (ScheduleResult::min_ratio, without a schedule), for rating many
// laps. With at most kDualBuoys buoys needing data it is the dual's value,
// min over the simplex of T sum_n max_k mu_k R_k[n] / Q_k, which is convex in mu: nested
// golden sections find it in about 1 ms for a lap of 96 slots and 3 buoys, where an Ipopt
// solve of the LP took 30 ms. With more buoys, schedule_lp's (which stops at the deadline).
inline constexpr int kDualBuoys = 3;
double max_min_ratio(const std::vector<Buoy>& buoys, const Parameters& params,
                     const Trajectory& trajectory, Deadline deadline = kNoDeadline);

}  // namespace buoyplan
