#include "solver/progress.h"

#include <cmath>

namespace buoyplan {

ProgressRelay::ProgressRelay(const IterationCallback& to)
    : to_(to), start_(internal::Clock::now()) {}

IterationCallback ProgressRelay::callback() {
  return [this](const IterationSummary& it) { return relay(it); };
}

bool ProgressRelay::relay(IterationSummary it) {
  if (it.iteration < last_run_iteration_) earlier_runs_ += last_run_iteration_;
  last_run_iteration_ = it.iteration;
  it.iteration += earlier_runs_;
  it.elapsed_s = internal::seconds_since(start_);
  best_energy_J_ = std::fmin(best_energy_J_, it.best_energy_J);
  it.best_energy_J = best_energy_J_;
  return !to_ || to_(it);
}

void ProgressRelay::finish(const Plan& plan) {
  // A cyclical plan's verdict is its mission's, the entry leg included.
  const bool feasible = plan.cyclical ? plan.cyclical->mission.feasible : plan.evaluation.feasible;
  const double plan_J = feasible ? plan.energy_J : IterationSummary::kUnknown;
  relay(IterationSummary::of_phase("done", last_run_iteration_, plan_J, 0));
}

IterationCallback part_of(const IterationCallback& to, std::string name) {
  return [&to, name = std::move(name)](IterationSummary it) {
    it.phase = name + " " + it.phase;
    it.best_energy_J = IterationSummary::kUnknown;
    return !to || to(it);
  };
}

}  // namespace buoyplan
