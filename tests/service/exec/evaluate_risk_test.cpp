// POST /v1/evaluate's risk (issue 24): beside the evaluation when the scenario has wind
// uncertainty, the same as `buoyplan check` and a solved plan give (risk_as_flown).
#include "tests/service/helpers.h"

#include "api/plan_json.h"
#include "service/exec/evaluate_request.h"
#include "solver/risk.h"
#include "solver/solve.h"

namespace {

Json chain_scenario(bool uncertain) {
  Json s = Json::parse(R"({"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 3e8}],
      "wind": {"velocity": [-5, 0]},
      "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
      "solver": {"risk": {"samples": 40, "seed": 11}}})");
  if (uncertain)
    s["wind"]["uncertainty"] = {{"std_mps", 2}, {"gust_std_mps", 1}, {"gust_time_s", 5}};
  return s;
}

}  // namespace

TEST_CASE("evaluate: a scenario with wind uncertainty gets the plan's risk, as a solve gives it") {
  const Json scenario_json = chain_scenario(true);
  const buoyplan::Scenario scenario = buoyplan::api::parse_scenario(scenario_json);
  const buoyplan::Plan solved = buoyplan::solve(scenario);
  REQUIRE(solved.risk);
  const Json plan = buoyplan::api::plan_to_json(solved, scenario);
  const Json answer =
      evaluate_request({{"scenario", scenario_json}, {"plan", plan}}, AdmissionLimits{});
  REQUIRE(answer.contains("risk"));
  CHECK(answer["risk"] == buoyplan::api::risk_to_json(*solved.risk));
  CHECK(answer["risk"]["samples"] == 40);
  CHECK(answer["risk"]["seed"] == 11);
  // The same plan without the uncertainty: the evaluation alone.
  const Json certain =
      evaluate_request({{"scenario", chain_scenario(false)}, {"plan", plan}}, AdmissionLimits{});
  CHECK_FALSE(certain.contains("risk"));
  CHECK(certain["energy_J"] == answer["energy_J"]);
}
