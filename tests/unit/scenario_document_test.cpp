// What a fleet's child solves travel as: a tour scenario written as a document, and a tour
// plan document read back as the plan it was.
#include <doctest/doctest.h>

#include "api/plan_json.h"
#include "api/scenario_document.h"
#include "api/scenario_json.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;

namespace {

Scenario small_tour() {
  Scenario s;
  TourMission& m = s.mission.emplace<TourMission>();
  m.start = Vec2(0, 0);
  m.end = Vec2(2500, 400);
  m.loiter_bits = 2e8;
  s.buoys = {{"near", Vec2(700, 100), 5e7}, {"far", Vec2(1800, 300), 3e8}};
  s.wind = Vec2(-3, 2);
  s.params.v_max = 40;
  s.params.battery_J = 9e4;
  s.solver.time_limit_s = buoyplan::testing::kNoWallClockLimit_s;
  s.solver.risk.seed = 7;
  return s;
}

}  // namespace

TEST_CASE("a scenario written as a document reads back as the same scenario") {
  const Scenario s = small_tour();
  const nlohmann::json doc = api::scenario_to_json(s);
  const Scenario back = api::parse_scenario(doc);
  CHECK(api::scenario_to_json(back) == doc);
  CHECK(back.params.v_max == 40);
  CHECK(back.params.battery_J == 9e4);
  CHECK(back.solver.risk.seed == 7);
  CHECK(std::get<TourMission>(back.mission).loiter_bits == 2e8);
  CHECK(back.buoys[1].position == Vec2(1800, 300));
}

TEST_CASE("a tour plan document reads back as its plan: legs, figures, every number re-evaluated") {
  const Scenario s = small_tour();
  const Plan solved = solve(s);
  REQUIRE(solved.status == PlanStatus::kOptimal);
  REQUIRE(solved.legs.size() == 3);  // to the loiter, the loiter, home
  const nlohmann::json doc = api::plan_to_json(solved, s);
  const Plan back = api::plan_from_json(doc, s);
  CHECK(back.status == solved.status);
  CHECK(back.energy_J == doctest::Approx(solved.energy_J).epsilon(1e-12));
  CHECK(back.evaluation.feasible);
  REQUIRE(back.legs.size() == solved.legs.size());
  for (std::size_t i = 0; i < back.legs.size(); ++i) {
    CAPTURE(i);
    const Leg& a = back.legs[i];
    const Leg& b = solved.legs[i];
    CHECK(a.name == b.name);
    CHECK(a.laps == b.laps);
    CHECK(a.first_point == b.first_point);
    CHECK(a.trajectory.num_slots() == b.trajectory.num_slots());
    CHECK(a.evaluation.energy_J == doctest::Approx(b.evaluation.energy_J).epsilon(1e-9));
    for (std::size_t k = 0; k < a.buoys.size(); ++k)
      CHECK(a.evaluation.collected_bits[k] ==
            doctest::Approx(b.evaluation.collected_bits[k]).epsilon(1e-9));
  }
  CHECK(api::plan_to_json(back, s)["legs"].size() == doc["legs"].size());
}

TEST_CASE("a document that is no tour plan is refused at the field") {
  const Scenario s = small_tour();
  nlohmann::json doc = {{"status", "done"}};
  CHECK_THROWS_AS(api::plan_from_json(doc, s), api::InvalidInput);
  doc["status"] = "failed";
  doc["trajectory"] = nlohmann::json::array();
  doc["schedule"] = nlohmann::json::array();
  const Plan failed = api::plan_from_json(doc, s);
  CHECK(failed.status == PlanStatus::kFailed);
  CHECK(failed.trajectory.q.empty());
}
