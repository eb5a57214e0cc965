// A fleet plan document judged by the one evaluator, aircraft by aircraft: what
// `buoyplan check` and POST /v1/evaluate answer for a fleet scenario. No HTTP here.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/plan.h"

namespace buoyplan::api {

// Each aircraft's tour plan ("fleet"/i/"plan", matched to the mission's uavs by "uav", its
// buoys by "buoys") re-evaluated against its own tour scenario, and the fleet's totals
// (evaluate_fleet): the totals' figures (evaluation_to_json) and "fleet", per aircraft
// {uav, battery_J, within_battery, and its evaluation, or null when it flies nothing}.
// Throws InvalidInput naming the field (/fleet/1/uav, /fleet/0/plan/trajectory, ...).
nlohmann::json check_fleet_plan(const Scenario& fleet, const nlohmann::json& plan);

}  // namespace buoyplan::api
