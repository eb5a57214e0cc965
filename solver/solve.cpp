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

std::string validate_scenario(const Scenario& scenario) {
  switch (scenario.type) {
    case MissionType::kCyclical: return validate_cyclical(scenario);
    case MissionType::kTour: return validate_tour(scenario);
    case MissionType::kTransit: break;
  }
  return validate(scenario);
}

Requirements requirements(const Scenario& scenario, int laps) {
  if (scenario.type != MissionType::kCyclical) return {scenario.buoys, boundary_of(scenario.mission)};
  Requirements r{per_lap(scenario.buoys, laps), {}};
  r.boundary.closed = true;
  return r;
}

}  // namespace buoyplan
