// The paper's baseline scheme: a straight line from start to end at a constant airspeed.
#pragma once

#include <vector>

#include "solver/paths.h"
#include "solver/plan.h"
#include "solver/schedule_lp.h"

namespace buoyplan {

// The range of ground speeds along the line start -> end whose airspeed lies in
// [V*, V_max] (first <= second when any exists).
std::pair<double, double> straight_line_ground_speeds(const Scenario& scenario);

// The benchmark: the least-energy feasible ground speed by a 1-D search (fixed by the
// duration when the mission gives one), its energy from the evaluator, and the line's
// capacity (at its slowest allowed speed, or at the fixed duration).
// The line, its schedule and its evaluation are returned through *line when given. At the
// deadline the search stops (each of its LPs too) and the message says so: its speed is
// then the best found so far.
struct BenchmarkLine {
  Trajectory trajectory;
  ScheduleResult schedule;
};
BenchmarkResult benchmark(const Scenario& scenario, BenchmarkLine* line = nullptr,
                          Deadline deadline = kNoDeadline);

}  // namespace buoyplan
