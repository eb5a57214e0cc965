// The solver's front door: plans any mission. service/ and api/ call only this.
#pragma once

#include "solver/plan.h"

namespace buoyplan {

// Validates, plans by the mission's type, and returns a plan every number of which comes
// from the one evaluator. Bad input throws std::invalid_argument ("<field>: <what>").
Plan solve(const Scenario& scenario, const IterationCallback& progress = {});

// Empty when the scenario makes sense for its mission type; else "<field>: <what>".
std::string validate_scenario(const Scenario& scenario);

// What a plan's trajectory and schedule must meet: the buoys with the data the trajectory
// itself collects (Q_k / laps for a cyclical lap) and its boundary (closed for a lap).
struct Requirements {
  std::vector<Buoy> buoys;
  Boundary boundary;
};
Requirements requirements(const Scenario& scenario, int laps = 1);

}  // namespace buoyplan
