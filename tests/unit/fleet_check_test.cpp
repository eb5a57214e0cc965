// A fleet plan given back to the one evaluator (buoyplan check, POST /v1/evaluate).
#include <doctest/doctest.h>

#include "api/fleet_check.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;

namespace {

// Two aircraft at one base, a buoy 2 km either side, the makespan objective: each flies one.
Scenario two_sides() {
  return api::parse_scenario(nlohmann::json::parse(R"({
    "buoys": [{"id": "east", "position": [2000, 0], "data_bits": 5e7},
              {"id": "west", "position": [-2000, 0], "data_bits": 5e7}],
    "solver": {"time_limit_s": 3600},
    "mission": {"type": "fleet", "objective": "makespan", "uavs": [
      {"id": "alpha", "start": [0, 0], "battery_J": 60000},
      {"id": "bravo", "start": [0, 0], "battery_J": 60000}]}})"));
}

}  // namespace

TEST_CASE("a fleet plan checks as the solver judged it, and a changed flight does not" *
          doctest::test_suite("slow")) {
  const Scenario s = two_sides();
  const Plan solved = solve(s);
  REQUIRE(solved.status == PlanStatus::kOptimal);
  nlohmann::json plan = api::plan_to_json(solved, s);
  const nlohmann::json verdict = api::check_fleet_plan(s, plan);
  CHECK(verdict["feasible"] == true);
  CHECK(verdict["energy_J"].get<double>() == doctest::Approx(solved.energy_J).epsilon(1e-12));
  REQUIRE(verdict["fleet"].size() == 2);
  for (const auto& part : verdict["fleet"]) CHECK(part["within_battery"] == true);

  // One point of bravo's track moved 50 m: its dynamics break, and so does the fleet's plan.
  nlohmann::json& point = plan["fleet"][1]["plan"]["trajectory"][5];
  point["x"] = point["x"].get<double>() + 50;
  const nlohmann::json broken = api::check_fleet_plan(s, plan);
  CHECK(broken["feasible"] == false);
  CHECK(broken["violations"]["position_dynamics_m"].get<double>() > 1);

  // A battery too small for what the plan flies: every tour feasible, the fleet not.
  Scenario small = s;
  std::get<FleetMission>(small.mission).uavs[0].params.battery_J = 1000;
  const nlohmann::json short_of = api::check_fleet_plan(small, api::plan_to_json(solved, s));
  CHECK(short_of["feasible"] == false);
  CHECK(short_of["fleet"][0]["within_battery"] == false);
}

TEST_CASE("a fleet plan that is not one is refused at the field") {
  const Scenario s = two_sides();
  const auto pointer_of = [&](const nlohmann::json& plan) {
    try {
      api::check_fleet_plan(s, plan);
    } catch (const api::InvalidInput& e) {
      return e.errors.front().pointer;
    }
    return std::string("accepted");
  };
  CHECK(pointer_of(nlohmann::json::object()) == "/fleet");
  CHECK(pointer_of({{"fleet", {{{"uav", "charlie"}, {"buoys", nlohmann::json::array()}}}}}) ==
        "/fleet/0/uav");
  CHECK(pointer_of({{"fleet", {{{"uav", "alpha"}, {"buoys", {"north"}}}}}}) == "/fleet/0/buoys");
  CHECK(pointer_of({{"fleet", {{{"uav", "alpha"}, {"buoys", {"east"}}, {"plan", {{"status", "optimal"}}}}}}}) ==
        "/fleet/0/plan/trajectory");
}
