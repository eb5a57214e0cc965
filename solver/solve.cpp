#include "solver/solve.h"

#include <stdexcept>

#include "solver/cyclical.h"
#include "solver/progress.h"
#include "solver/tour.h"
#include "solver/transit.h"

namespace buoyplan {

const std::vector<MissionModule>& mission_modules() {
  static const std::vector<MissionModule> modules = {transit_module(), cyclical_module(),
                                                     tour_module()};
  return modules;
}

const MissionModule& mission_module(std::size_t index) {
  for (const MissionModule& m : mission_modules())
    if (m.index == index) return m;
  throw std::logic_error("no module for a mission type");
}

Plan solve(const Scenario& scenario, const IterationCallback& progress) {
  ProgressRelay relay(progress);
  const IterationCallback job = relay.callback();
  Plan plan = mission_module(scenario.mission).solve(scenario, job);
  relay.finish(plan);
  return plan;
}

BadFields validate_scenario(const Scenario& scenario) {
  return mission_module(scenario.mission).validate(scenario);
}

ResourceEstimate estimate_resources(const Scenario& scenario) {
  return mission_module(scenario.mission).estimate(scenario);
}

std::optional<int> stated_laps(const Scenario& scenario) {
  return mission_module(scenario.mission).stated_laps(scenario);
}

Requirements requirements(const Scenario& scenario, int laps) {
  return mission_module(scenario.mission).requirements(scenario, laps);
}

}  // namespace buoyplan
