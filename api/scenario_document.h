// A solver scenario written as a scenario document, and a tour plan document read back as a
// solver plan: what a fleet's child solves travel as (a fleet job's tours are child jobs of
// the job store; solver/fleet.h). No HTTP here.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/plan.h"

namespace buoyplan::api {

// The scenario as a document read_scenario reads back to the same scenario: buoys (metres),
// wind (and its uncertainty), mission, params (every field), solver options (every field).
// Equal scenarios give equal texts (the job store's result cache keys on the text).
nlohmann::json scenario_to_json(const Scenario& scenario);

// A plan document (plan_to_json) of a tour or a cyclical scenario, as the scenario's plan:
// its status and message, trajectory and schedule, and a tour's legs (each leg's lap cut
// out of the flight) or a cyclical plan's laps and shape; every figure re-evaluated by the
// one evaluator. What a fleet's children (its tours and the loiters they share) answer.
// Throws InvalidInput (naming the field) for a document that is not such a plan.
Plan plan_from_json(const nlohmann::json& plan, const Scenario& scenario);

}  // namespace buoyplan::api
