// How the solver runs (SolverOptions) and what it reports of a run (Summary).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "solver/validation.h"

namespace buoyplan {

enum class Method {
  kSca,  // the paper's successive convex approximation
  kNlp,  // Ipopt on the exact non-convex problem (P): our addition
};
const char* to_string(Method method);

// How a plan's risk is measured (issue 24): seeded draws of the wind, each flown by the
// flown simulator (flight_sim.h). The default seed is fixed, so the same plan gets the same
// risk every time.
struct RiskOptions {
  int samples = 1000;
  std::uint64_t seed = 1;
  // epsilon: when set, the solver returns the plan of least expected energy whose
  // probability of any failure is at most this.
  std::optional<double> max_probability;

  BadFields problems() const;  // fields named as here ("samples")
};

struct SolverOptions {
  Method method = Method::kNlp;
  int max_iterations = 200;     // SCA iterations, or Ipopt iterations for nlp
  double time_limit_s = 60.0;   // wall clock, whole solve
  double sca_tolerance = 1e-4;  // stop on relative energy change below this
  // The longest time grid any phase builds (an initial pattern lap too): its memory and
  // time grow with it. A server makes its --max-slots explicit here.
  int max_slots = 20000;
  RiskOptions risk;

  // Every bad option, named as here; empty when the options make sense.
  BadFields problems() const;
  // Ceres style: false with the first problem in *error ("time_limit_s: must be ...").
  bool IsValid(std::string* error) const;
};

// Tolerances under which the evaluator calls a plan feasible, per constraint unit.
struct Tolerances {
  double position_m = 1e-3;
  double velocity_mps = 1e-3;
  double acceleration_mps2 = 1e-3;
  double time_s = 1e-6;
  double throughput_relative = 1e-4;
};

// One report per iteration of any phase of a solve, as Ceres's IterationSummary is: what
// the progress callback receives and what Summary::records keeps (an Ipopt iteration for
// nlp, an SCA step for sca). A number not known in the phase is NaN.
// solve() relays them as one job's (progress.h): iterations and time over the whole job, a
// tour's legs named in the phase ("leg 2/3 nlp"), and a last report, phase "done".
struct IterationSummary {
  std::string phase;  // "benchmark", "patterns", "nlp", "sca", "tour", "risk", "done"
  int iteration = 0;  // within its run: an Ipopt solve numbers its iterations from 0
  double objective = kUnknown;      // the method's own objective (upper bound for sca)
  double infeasibility = kUnknown;  // Ipopt's primal infeasibility, or the SCA data shortfall
  double energy_J = kUnknown;       // exact energy of this iterate
  double best_energy_J = kUnknown;  // of the best iterate so far
  double elapsed_s = 0;             // since the solve started

  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  // A report of a phase with no objective of its own (benchmark, patterns, tour).
  static IterationSummary of_phase(std::string phase, int iteration, double best_energy_J,
                                   double elapsed_s);
};

// Called from the solving thread at every iteration; return false to cancel the solve.
using IterationCallback = std::function<bool(const IterationSummary&)>;

// Generic outcome of one run, with the raw Ipopt detail kept alongside.
enum class Termination {
  kConverged,
  kIterationLimit,
  kTimeLimit,
  kCancelled,
  kInfeasible,
  kFailure
};
const char* to_string(Termination t);

struct Summary {
  Method method = Method::kNlp;
  Termination termination = Termination::kFailure;
  std::string message;       // one line, human-readable
  std::string raw_status;    // Ipopt's last ApplicationReturnStatus, by name
  int iterations = 0;        // outer iterations (SCA steps, or Ipopt iterations)
  int inner_iterations = 0;  // Ipopt iterations summed over every solve
  int ipopt_solves = 0;
  double wall_s = 0;
  std::vector<IterationSummary> records;
  std::vector<double> energy_history;  // exact energy of every accepted iterate (sca)

  std::string BriefReport() const;
  std::string FullReport() const;
};

}  // namespace buoyplan
