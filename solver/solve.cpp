#include "solver/solve.h"

#include "solver/cyclical.h"
#include "solver/patterns.h"
#include "solver/transit.h"

namespace buoyplan {

Plan solve(const Scenario& scenario, const ProgressCallback& progress) {
  return scenario.type == MissionType::kCyclical ? solve_cyclical(scenario, progress)
                                                 : solve_transit(scenario, progress);
}

std::string validate_scenario(const Scenario& scenario) {
  return scenario.type == MissionType::kCyclical ? validate_cyclical(scenario) : validate(scenario);
}

Requirements requirements(const Scenario& scenario, int laps) {
  if (scenario.type == MissionType::kTransit) return {scenario.buoys, boundary_of(scenario.mission)};
  Requirements r{per_lap(scenario.buoys, laps), {}};
  r.boundary.closed = true;
  return r;
}

}  // namespace buoyplan
