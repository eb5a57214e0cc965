// Typed validation errors, the resource estimate, and how the evaluations of several
// flights combine.
#include <doctest/doctest.h>

#include "api/scenario_json.h"
#include "solver/evaluate.h"
#include "solver/solve.h"
#include "test_scenarios.h"

using namespace buoyplan;

namespace {

bool names(const BadFields& errors, const FieldPath& field) {
  for (const BadField& e : errors)
    if (e.field == field) return true;
  return false;
}

Scenario far_apart_cyclical() {
  Scenario s;
  s.mission = CyclicalMission{};
  s.buoys = {{"near", Vec2(0, 0), 1e9}, {"far", Vec2(1e6, 0), 1e9}};
  return s;
}

}  // namespace

TEST_CASE("the solver names every bad field in its own terms, not only the first") {
  Scenario s = testing::chain_flight(1e8, 0);
  s.buoys.push_back({"b2", Vec2(1, 1), -5});
  s.buoys[0].data_bits = -1;
  std::get<TransitMission>(s.mission).duration_s = -3;
  const BadFields errors = validate_scenario(s);
  CHECK(names(errors, {"buoys", "0", "data_bits"}));
  CHECK(names(errors, {"buoys", "1", "data_bits"}));
  CHECK(names(errors, {"mission", "duration_s"}));
  CHECK_THROWS_AS(solve(s), InvalidScenario);
  try {
    solve(s);
  } catch (const InvalidScenario& e) {
    CHECK(e.errors.size() == errors.size());
  }
}

TEST_CASE("positions past half the Earth's circumference are refused, each at its field") {
  Scenario s = testing::chain_flight(1e8, 0);
  s.buoys.push_back({"far", Vec2(1e308, 1e308), 1e6});
  std::get<TransitMission>(s.mission).end = Vec2(2.5e7, 0);
  const BadFields errors = validate_scenario(s);
  CHECK(names(errors, {"buoys", "1", "position"}));
  CHECK(names(errors, {"mission", "end"}));
  CHECK_FALSE(names(errors, {"buoys", "0", "position"}));
  CHECK(is_position(Vec2(2e7, -2e7)));
  CHECK_FALSE(is_position(Vec2(2.0001e7, 0)));
}

TEST_CASE("parameters list each bad field; IsValid still names the first") {
  Parameters p;
  p.a_max = 0;
  p.g = -1;
  const BadFields errors = p.problems();
  REQUIRE(errors.size() == 2);
  CHECK(errors[0].field == FieldPath{"a_max"});
  CHECK(errors[1].field == FieldPath{"g"});
  std::string first;
  CHECK_FALSE(p.IsValid(&first));
  CHECK(first == "a_max: must be a positive finite number");
}

TEST_CASE("a tour may end where it starts; a cyclical mission has no start or end to check") {
  Scenario tour = testing::chain_flight(1e8, 0);
  tour.mission = TourMission{};
  std::get<TourMission>(tour.mission).start = std::get<TourMission>(tour.mission).end =
      Vec2(100, 100);
  CHECK(validate_scenario(tour).empty());
  std::get<TourMission>(tour.mission).loiter_bits = 0;
  CHECK(names(validate_scenario(tour), {"mission", "loiter_bits"}));

  Scenario lap = far_apart_cyclical();
  CHECK(validate_scenario(lap).empty());
  std::get<CyclicalMission>(lap.mission).laps = 0;
  CHECK(names(validate_scenario(lap), {"mission", "laps"}));
}

TEST_CASE("api maps solver fields to JSON pointers, and parsing reports them") {
  CHECK(api::input_error({{"params", "v_stall"}, "must be below v_max"}).pointer ==
        "/params/v_stall");
  const auto reading = api::read_scenario(nlohmann::json::parse(R"({
    "buoys": [{"position": [0, 0], "data_bits": 1e8}],
    "params": {"v_stall": 50, "v_max": 40},
    "mission": {"type": "transit", "start": [0, 0], "end": [0, 0]}})"));
  REQUIRE(reading.errors.size() == 1);  // the mission's check waits for valid parameters
  CHECK(reading.errors[0].pointer == "/params/v_stall");
  CHECK(reading.errors[0].message == "must be below v_max");
}

TEST_CASE("the resource estimate sees a lap's length, not only the data") {
  const ResourceEstimate near = estimate_resources(testing::chain_flight(2e8, 0));
  CHECK(near.slots < 100);
  CHECK(near.distance_m == doctest::Approx(1200));
  const ResourceEstimate far = estimate_resources(far_apart_cyclical());
  // 2 Gbit take about 200 s at the best rate; a lap reaching both buoys is 3142 km long.
  CHECK(far.data_s < 300);
  CHECK(far.distance_m == doctest::Approx(2 * M_PI * 5e5));
  CHECK(far.slots > 20000);
  CHECK(far.slots_field == FieldPath{"buoys"});
  Scenario timed = testing::chain_flight(2e8, 0);
  std::get<TransitMission>(timed.mission).duration_s = 5000;
  CHECK(estimate_resources(timed).slots == 10000);
  CHECK(estimate_resources(timed).slots_field == FieldPath{"mission", "duration_s"});
}
