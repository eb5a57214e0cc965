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

// The bound and constraint multipliers of a solve, in Ipopt's sign convention.
struct Multipliers {
  std::vector<double> z_lower, z_upper, lambda;
};

// What the evaluator found of the plan an iterate stands for.
struct ProbedPlan {
  double energy_J = 0;
  bool feasible = false;
};

// Ipopt's acceptable stop: a solve also ends, converged, once `iterations` consecutive
// iterates meet these looser tolerances (the dual and complementarity ones unscaled).
struct AcceptableLevel {
  int iterations = 15;            // Ipopt's default
  double tol = 1e-6;              // on the scaled problem
  double constr_viol_tol = 1e-6;  // on the unscaled constraints
  double dual_inf_tol = 1e10;     // Ipopt's default: no bound
  double compl_inf_tol = 1e-2;    // Ipopt's default
};

struct IpoptSettings {
  int max_iterations = 3000;
  double tol = 1e-8;              // on the scaled problem
  double constr_viol_tol = 1e-7;  // on the unscaled constraints: keep them natural units
  AcceptableLevel acceptable;
  Clock::time_point deadline = Clock::time_point::max();
  // Called every Ipopt iteration with its iteration, objective and primal infeasibility
  // filled in. Return false to stop (cancel).
  IterationCallback on_iteration;
  // Evaluates the plan an iterate x stands for, by the one evaluator. When set, a report
  // of a probed iterate carries its energy_J, and every report carries in best_energy_J the
  // least energy of a probed plan the evaluator found feasible (NaN until one is). Called
  // only at iterates Ipopt finds nearly feasible, at most every probe_interval_s after the
  // first call.
  std::function<ProbedPlan(const std::vector<double>& x)> probe_plan;
  double probe_interval_s = 0.5;
  bool derivative_test = false;  // Ipopt's second-order derivative checker
  bool capture_output = false;   // keep Ipopt's printout (print_level 5) in the outcome
  // Warm start: the problem's starting point with these multipliers (a solve of a problem of
  // the same shape), a small barrier parameter and small pushes off the bounds, so that a
  // nearby optimum is found in a few iterations. Ignored when the sizes differ.
  const Multipliers* warm_start = nullptr;
};

struct IpoptOutcome {
  Termination termination = Termination::kFailure;
  std::string raw_status;
  std::vector<double> x;
  double objective = 0;
  Multipliers multipliers;  // at x
  int iterations = 0;
  std::string output;  // Ipopt's printout when captured
};

// Serialised process-wide: Debian's Ipopt 3.11.9 / MUMPS crashes when two solves share a
// process, so no two threads are ever inside Ipopt together.
IpoptOutcome run_ipopt(const SparseNlp& problem, const IpoptSettings& settings);

}  // namespace buoyplan::internal
