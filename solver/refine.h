// Refining one flight from an initial path by the chosen method (nlp or sca), with a fixed
// or free duration: the common core of a transit flight and of a cyclical lap.
#pragma once

#include <string>
#include <vector>

#include "solver/internal/sca.h"
#include "solver/plan.h"

namespace buoyplan {

// One flight to refine: the data it must collect, its boundary, and how.
struct Flight {
  std::vector<Buoy> buoys;
  Vec2 wind = Vec2::Zero();
  Parameters params;
  Boundary boundary;
  SolverOptions solver;
  bool free_duration = false;
};

struct Refined {
  Trajectory trajectory;
  Schedule schedule;
  Evaluation evaluation;
  Summary summary;
};

// nlp: one Ipopt solve of the exact (P); sca: the SCA loop. A free duration makes the slot
// length a variable of the solve (of every SCA subproblem), the grid rebuilt when it
// stretches too far. The result is the best iterate by exact energy (feasible first),
// evaluated by the one evaluator.
Refined refine(const Flight& flight, const Trajectory& initial, const internal::RunLimits& limits);

// Exact energy with infeasible flights ranked after every feasible one.
double ranked_energy(const Evaluation& e);

// A generic plan status from how the run ended and what the evaluator found.
PlanStatus status_of(Termination t, bool feasible);

// Why a flight is infeasible, in words and numbers ("collects 8e8 of 1.2e9 bits ...").
std::string describe_violation(const std::vector<Buoy>& buoys, const Evaluation& e);

// The run's clock, deadline (time_limit_s from now) and progress callback. The callback is
// held by pointer: it must outlive the run.
internal::RunLimits limits_for(const SolverOptions& options, const IterationCallback& progress);

}  // namespace buoyplan
