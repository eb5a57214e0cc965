#include "solver/solve.h"

#include "solver/cyclical.h"
#include "solver/patterns.h"
#include "solver/tour.h"
#include "solver/transit.h"

namespace buoyplan {

Plan solve(const Scenario& scenario, const IterationCallback& progress) {
  switch (scenario.type) {
    case MissionType::kCyclical: return solve_cyclical(scenario, progress);
    case MissionType::kTour: return solve_tour(scenario, progress);
    case MissionType::kTransit: break;
  }
  return solve_transit(scenario, progress);
}

BadFields validate_scenario(const Scenario& scenario) {
  switch (scenario.type) {
    case MissionType::kCyclical: return validate_cyclical(scenario);
    case MissionType::kTour: return validate_tour(scenario);
    case MissionType::kTransit: break;
  }
  return validate_transit(scenario);
}

ResourceEstimate estimate_resources(const Scenario& scenario) {
  switch (scenario.type) {
    case MissionType::kCyclical: return estimate_cyclical(scenario);
    case MissionType::kTour: return estimate_tour(scenario);
    case MissionType::kTransit: break;
  }
  return estimate_transit(scenario);
}

std::optional<int> stated_laps(const Scenario& scenario) {
  if (scenario.type == MissionType::kCyclical) return scenario.cyclical.laps;
  return std::nullopt;
}

Requirements requirements(const Scenario& scenario, int laps) {
  if (scenario.type != MissionType::kCyclical) return {scenario.buoys, boundary_of(scenario.mission)};
  Requirements r{per_lap(scenario.buoys, laps), {}};
  r.boundary.closed = true;
  return r;
}

}  // namespace buoyplan
