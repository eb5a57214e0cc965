#include "solver/options.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "solver/plan.h"

namespace buoyplan {

const char* to_string(Method method) { return method == Method::kSca ? "sca" : "nlp"; }

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kConverged: return "converged";
    case Termination::kIterationLimit: return "iteration_limit";
    case Termination::kTimeLimit: return "time_limit";
    case Termination::kCancelled: return "cancelled";
    case Termination::kInfeasible: return "infeasible";
    case Termination::kFailure: return "failure";
  }
  return "failure";
}

const char* to_string(Pattern pattern) {
  switch (pattern) {
    case Pattern::kCircle: return "circle";
    case Pattern::kEight: return "eight";
    case Pattern::kLoops: return "loops";
    case Pattern::kAuto: return "auto";
  }
  return "auto";
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOptimal: return "optimal";
    case PlanStatus::kFeasible: return "feasible";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kTimeLimit: return "time_limit";
    case PlanStatus::kCancelled: return "cancelled";
    case PlanStatus::kFailed: return "failed";
  }
  return "infeasible";
}

IterationSummary IterationSummary::of_phase(std::string phase, int iteration, double best_energy_J,
                                            double elapsed_s) {
  IterationSummary it;
  it.phase = std::move(phase);
  it.iteration = iteration;
  it.best_energy_J = best_energy_J;
  it.elapsed_s = elapsed_s;
  return it;
}

BadFields SolverOptions::problems() const {
  BadFields errors;
  if (max_iterations < 1 || max_iterations > 100000)
    errors.push_back({{"max_iterations"}, "must be an integer in [1, 100000]"});
  if (!(std::isfinite(time_limit_s) && time_limit_s > 0))
    errors.push_back({{"time_limit_s"}, "must be a positive finite number"});
  if (!(std::isfinite(sca_tolerance) && sca_tolerance > 0 && sca_tolerance < 1))
    errors.push_back({{"sca_tolerance"}, "must be in (0, 1)"});
  if (max_slots < 2) errors.push_back({{"max_slots"}, "must be an integer >= 2"});
  for (BadField& e : within({"risk"}, risk.problems())) errors.push_back(std::move(e));
  return errors;
}

BadFields RiskOptions::problems() const {
  BadFields errors;
  if (samples < 1 || samples > 1000000)
    errors.push_back({{"samples"}, "must be an integer in [1, 1000000]"});
  if (max_probability && !(std::isfinite(*max_probability) && *max_probability > 0 &&
                           *max_probability < 1))
    errors.push_back({{"max_probability"}, "must be in (0, 1)"});
  return errors;
}

bool SolverOptions::IsValid(std::string* error) const { return first_problem(problems(), error); }

std::string Summary::BriefReport() const {
  std::ostringstream s;
  s << "buoyplan " << to_string(method) << ": " << to_string(termination) << ", " << iterations
    << " iterations (" << inner_iterations << " Ipopt iterations in " << ipopt_solves
    << " solves), " << wall_s << " s";
  if (!message.empty()) s << ": " << message;
  return s.str();
}

std::string Summary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\nraw status: " << raw_status << "\n";
  s << "iteration  objective  infeasibility  energy_J  elapsed_s\n";
  for (const IterationSummary& r : records)
    s << r.iteration << "  " << r.objective << "  " << r.infeasibility << "  " << r.energy_J << "  "
      << r.elapsed_s << "\n";
  return s.str();
}

}  // namespace buoyplan
