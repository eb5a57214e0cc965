// The solver's front door: plans any mission. service/ and api/ call only this.
#pragma once

#include "solver/mission.h"

namespace buoyplan {

// Validates, plans by the mission's type, and returns a plan every number of which comes
// from the one evaluator. Bad input throws InvalidScenario, naming every bad field.
// Progress is reported as one job's (progress.h): iterations and time counted over the whole
// solve, and a last report, phase "done", with the plan's energy.
Plan solve(const Scenario& scenario, const IterationCallback& progress = {});

// What the scenario will ask of the machine (resources.h), by its mission type.
ResourceEstimate estimate_resources(const Scenario& scenario);

// The laps the mission itself asks for, if it fixes them (a cyclical mission's "laps").
std::optional<int> stated_laps(const Scenario& scenario);

// Every bad field of the scenario for its mission type; empty when it makes sense.
BadFields validate_scenario(const Scenario& scenario);

// What a plan's trajectory and schedule must meet (mission.h).
Requirements requirements(const Scenario& scenario, int laps = 1);

// The one evaluator over all that a plan flies: its trajectory against requirements(), and
// the entry leg before it when the mission has one (a plan that needs an entry and has none
// is infeasible by the distance it does not fly). The totals add entry + laps x trajectory;
// `buoyplan check`, /v1/evaluate and the solvers report these.
MissionEvaluation evaluate_mission(const Scenario& scenario, const FlownPlan& plan);

}  // namespace buoyplan
