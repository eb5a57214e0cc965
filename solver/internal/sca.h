// The SCA loop: alternate the TDMA LP and the trajectory subproblem (flight time included)
// until the upper bound stops falling by more than the tolerance (relative); each subproblem
// is warm-started from the last one. The bound never rises. Keeps the least exact energy.
#pragma once

#include "solver/internal/flight_setup.h"
#include "solver/internal/ipopt_run.h"
#include "solver/options.h"

namespace buoyplan::internal {

struct RunLimits {
  int max_iterations = 200;
  double tolerance = 1e-4;
  Clock::time_point start, deadline;
  const IterationCallback* progress = nullptr;
};

// What one optimiser run returns: its best iterate and its account of the run.
struct OptimiserRun {
  Trajectory trajectory;
  Schedule schedule;
  Summary summary;
  double best_energy_J = 0;   // exact energy of the returned iterate (NaN if none)
  double best_shortfall = 1;  // its relative data shortfall
};

OptimiserRun run_sca(FlightSetup setup, const RunLimits& limits);

// Passes one iteration to the run's progress callback, if any; false means cancel.
bool report(const RunLimits& limits, const IterationSummary& it);

// Ipopt settings that stop at the deadline and report progress/cancel through limits.
IpoptSettings settings_for(const RunLimits& limits, const char* phase, Summary* summary);

}  // namespace buoyplan::internal
