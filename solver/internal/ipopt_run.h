// One Ipopt solve of a SparseNlp: options, progress, cancel, deadline and status mapping.
// This is the only place that includes Ipopt's headers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "solver/internal/clock.h"
#include "solver/internal/sparse_nlp.h"
#include "solver/options.h"

namespace buoyplan::internal {

struct IpoptSettings {
  int max_iterations = 3000;
  double tol = 1e-8;              // on the scaled problem
  double constr_viol_tol = 1e-7;  // on the unscaled constraints: keep them natural units
  Clock::time_point deadline = Clock::time_point::max();
  // Called every Ipopt iteration with its iteration, objective and primal infeasibility
  // filled in. Return false to stop (cancel).
  IterationCallback on_iteration;
  bool derivative_test = false;  // Ipopt's second-order derivative checker
  bool capture_output = false;   // keep Ipopt's printout (print_level 5) in the outcome
};

struct IpoptOutcome {
  Termination termination = Termination::kFailure;
  std::string raw_status;
  std::vector<double> x;
  double objective = 0;
  int iterations = 0;
  std::string output;  // Ipopt's printout when captured
};

// Serialised process-wide: Debian's Ipopt 3.11.9 / MUMPS crashes when two solves share a
// process, so no two threads are ever inside Ipopt together.
IpoptOutcome run_ipopt(const SparseNlp& problem, const IpoptSettings& settings);

}  // namespace buoyplan::internal
