// The replan request's JSON (api/replan_json.h): the aircraft's state and the measured wind,
// as a ground station or an autopilot's MAVLink stream gives them.
#include <doctest/doctest.h>

#include "input_errors.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "api/geo.h"
#include "api/plan_json.h"
#include "api/replan_json.h"
#include "api/scenario_json.h"
#include "flight_scenarios.h"

using buoyplan::Scenario;
using buoyplan::Vec2;
using buoyplan::api::InvalidInput;
using buoyplan::api::Json;
using buoyplan::api::parse_replan_request;
using buoyplan::api::ReplanInput;
using buoyplan::testing::contains;

namespace {

Scenario two_buoys() {
  Scenario s;
  s.buoys = {{"a", Vec2(0, 0), 1e6}, {"b", Vec2(500, 0), 2e6}};
  s.mission = buoyplan::CyclicalMission{};
  return s;
}

Json state() {
  return {{"position", {100, 50}},
          {"velocity", {20, 0}},
          {"time_s", 30},
          {"lap", 1},
          {"collected_bits", {1e5, 2e5}}};
}

Json body_with_wind(const Json& wind) { return {{"state", state()}, {"wind", wind}}; }

ReplanInput parse(const Json& body, const Json& plan_document = Json::object(),
                  const Scenario& scenario = two_buoys()) {
  return parse_replan_request(body, scenario, plan_document);
}

std::vector<std::string> error_pointers(const Json& body,
                                        const Json& plan_document = Json::object(),
                                        const Scenario& scenario = two_buoys()) {
  std::vector<std::string> pointers;
  try {
    parse(body, plan_document, scenario);
  } catch (const InvalidInput& e) {
    for (const auto& error : e.errors) pointers.push_back(error.pointer);
  }
  return pointers;
}

Vec2 wind_of(const Json& wind) { return parse(body_with_wind(wind)).request.wind; }

}  // namespace

TEST_CASE("replan request: the state and a wind velocity, read as sent") {
  const ReplanInput input = parse(body_with_wind({{"velocity", {3, -4}}}));
  CHECK(input.request.state.position.isApprox(Vec2(100, 50)));
  CHECK(input.request.state.velocity.isApprox(Vec2(20, 0)));
  CHECK(input.request.state.time_s == 30);
  CHECK(input.request.state.lap == 1);
  CHECK(input.request.state.collected_bits == std::vector<double>{1e5, 2e5});
  CHECK(input.request.wind.isApprox(Vec2(3, -4)));
  CHECK_FALSE(input.request.wind_uncertainty.has_value());
  CHECK(input.deadline_ms == 100);
}

TEST_CASE("replan request: ArduPilot's WIND and PX4's WIND_COV give one wind") {
  // The pair: from 270 deg (the west) at 5 m/s, and PX4's (north 0, east 5).
  const Vec2 ardupilot = wind_of({{"mavlink", "WIND"}, {"direction_deg", 270}, {"speed", 5}});
  const Vec2 px4 = wind_of({{"mavlink", "WIND_COV"}, {"wind_x", 0}, {"wind_y", 5}});
  CHECK(ardupilot.x() == doctest::Approx(5));
  CHECK(ardupilot.y() == doctest::Approx(0).epsilon(1e-12));
  CHECK(px4.x() == 5);
  CHECK(px4.y() == 0);
}

TEST_CASE("replan request: ArduPilot's WIND at a non-axis angle, and as atan2 sends it") {
  // From 30 deg at 4 m/s: blowing towards 210 deg, (-4 sin 30, -4 cos 30).
  const Vec2 from_30 = wind_of({{"mavlink", "WIND"}, {"direction_deg", 30}, {"speed", 4}});
  CHECK(from_30.x() == doctest::Approx(-2.0));
  CHECK(from_30.y() == doctest::Approx(-3.4641016151));
  // ArduPlane sends degrees(atan2f(-wind.y, -wind.x)), in (-180, 180]: -135 is from the
  // south-west, blowing north-east.
  const Vec2 from_sw = wind_of({{"mavlink", "WIND"}, {"direction_deg", -135}, {"speed", 2}});
  CHECK(from_sw.x() == doctest::Approx(std::sqrt(2.0)));
  CHECK(from_sw.y() == doctest::Approx(std::sqrt(2.0)));
}

TEST_CASE("replan request: PX4's WIND_COV is (north, east) and var_horiz the sum of variances") {
  Scenario scenario = two_buoys();
  scenario.wind_uncertainty.emplace();
  scenario.wind_uncertainty->gust_std_mps = 1.5;
  scenario.wind_uncertainty->gust_time_s = 7;
  const Json wind = {{"mavlink", "WIND_COV"}, {"wind_x", 1.5}, {"wind_y", -2.5},
                     {"var_horiz", 0.5}};
  const ReplanInput input = parse(body_with_wind(wind), Json::object(), scenario);
  CHECK(input.request.wind.isApprox(Vec2(-2.5, 1.5)));
  REQUIRE(input.request.wind_uncertainty.has_value());
  // 0.5 = 0.25 north + 0.25 east: 0.5 m/s on each axis.
  CHECK(input.request.wind_uncertainty->std_mps.isApprox(Vec2(0.5, 0.5)));
  CHECK(input.request.wind_uncertainty->gust_std_mps == 1.5);
  CHECK(input.request.wind_uncertainty->gust_time_s == 7);
}

TEST_CASE("replan request: a {lat, lon} position and a UTC time, through the plan's echo") {
  const Json plan_document = {{"origin", {{"lat", 54.0}, {"lon", 10.0}}},
                              {"start_time", "2026-12-21T09:30:00Z"}};
  const buoyplan::api::GeoFrame frame({54.0, 10.0});
  const buoyplan::api::LatLon where = frame.to_geo(Vec2(120, -80));
  Json body = body_with_wind({{"velocity", {0, 0}}});
  body["state"]["position"] = {{"lat", where.lat}, {"lon", where.lon}};
  body["state"].erase("time_s");
  body["state"]["time"] = "2026-12-21T09:31:15.5Z";
  const ReplanInput input = parse(body, plan_document);
  CHECK(input.request.state.position.x() == doctest::Approx(120).epsilon(1e-6));
  CHECK(input.request.state.position.y() == doctest::Approx(-80).epsilon(1e-6));
  CHECK(input.request.state.time_s == doctest::Approx(75.5));
}

TEST_CASE("replan request: every bad field is named") {
  const Json wind = {{"velocity", {0, 0}}};
  CHECK(contains(error_pointers({{"wind", wind}}), "/state"));

  Json short_bits = body_with_wind(wind);
  short_bits["state"]["collected_bits"] = {1e5};
  CHECK(contains(error_pointers(short_bits), "/state/collected_bits"));

  CHECK(contains(error_pointers(body_with_wind({{"mavlink", "WIND_RAW"}})), "/wind/mavlink"));

  Json not_a_number = body_with_wind(wind);
  not_a_number["state"]["velocity"] = {std::numeric_limits<double>::quiet_NaN(), 0};
  CHECK(contains(error_pointers(not_a_number), "/state/velocity"));
  CHECK(contains(error_pointers(body_with_wind({{"mavlink", "WIND"},
                                                {"direction_deg", NAN},
                                                {"speed", 5}})),
                 "/wind/direction_deg"));

  Json negative_deadline = body_with_wind(wind);
  negative_deadline["deadline_ms"] = -1;
  CHECK(contains(error_pointers(negative_deadline), "/deadline_ms"));
  Json long_deadline = body_with_wind(wind);
  long_deadline["deadline_ms"] = buoyplan::api::kMaxReplanDeadlineMs + 1;
  CHECK(contains(error_pointers(long_deadline), "/deadline_ms"));
  long_deadline["deadline_ms"] = buoyplan::api::kMaxReplanDeadlineMs;
  CHECK(error_pointers(long_deadline).empty());

  Json geo_without_origin = body_with_wind(wind);
  geo_without_origin["state"]["position"] = {{"lat", 54.0}, {"lon", 10.0}};
  CHECK(contains(error_pointers(geo_without_origin), "/state/position"));

  Json clock_without_start = body_with_wind(wind);
  clock_without_start["state"].erase("time_s");
  clock_without_start["state"]["time"] = "2026-12-21T09:31:00Z";
  CHECK(contains(error_pointers(clock_without_start), "/state/time"));

  Json negative_bits = body_with_wind(wind);
  negative_bits["state"]["collected_bits"] = {1e5, -1};
  CHECK(contains(error_pointers(negative_bits), "/state/collected_bits/1"));
  CHECK(contains(error_pointers(body_with_wind({{"velocity", {1e3, 0}}})), "/wind"));

  Scenario transit = two_buoys();
  transit.mission = buoyplan::TransitMission{};
  CHECK(contains(error_pointers(body_with_wind(wind), Json::object(), transit), "/mission/type"));

  Json misspelt = body_with_wind(wind);
  misspelt["state"].erase("collected_bits");
  misspelt["state"]["colected_bits"] = {0, 0};
  CHECK(contains(error_pointers(misspelt), "/state/colected_bits"));
  CHECK(contains(error_pointers(misspelt), "/state/collected_bits"));
}

TEST_CASE("replan answer: the plan document of the rest, its clock moved on to the state's now") {
  buoyplan::Replan rest;
  rest.rest = two_buoys();
  rest.rest.mission = buoyplan::TransitMission{};
  rest.laps_left = 3;
  rest.time_scale = 1.05;
  rest.elapsed_s = 0.004;
  Json request = body_with_wind({{"velocity", {1, 2}}});
  request["state"]["time_s"] = 75.5;
  const Json plan_document = {{"origin", {{"lat", 54.0}, {"lon", 10.0}}},
                              {"start_time", "2026-12-21T09:30:00Z"}};
  const ReplanInput input = parse(request, plan_document);
  const Json answer = buoyplan::api::replan_to_json(rest, input, plan_document);
  CHECK(answer["start_time"] == "2026-12-21T09:31:15.500Z");
  CHECK(answer["origin"] == plan_document["origin"]);
  const Json& replan = answer["replan"];
  CHECK(replan["from_time_s"] == 75.5);
  CHECK(replan["lap"] == 1);
  CHECK(replan["laps_left"] == 3);
  CHECK(replan["time_scale"] == 1.05);
  CHECK(replan["wind_reserve_mps"] == 0.0);
  CHECK(replan["wind"] == Json::array({1.0, 2.0}));
  CHECK(replan["deadline_ms"] == 100.0);
  CHECK(replan["elapsed_ms"] == doctest::Approx(4.0));
  CHECK(replan["deadline_reached"] == false);
}

TEST_CASE("replan answer: the rest of an 8-shape flies the job's 8-shape, and says so") {
  const Scenario& sc = buoyplan::testing::cyclical();
  const buoyplan::Plan& plan = buoyplan::testing::solved(sc);
  const Json plan_document = buoyplan::api::plan_to_json(plan, sc);
  REQUIRE(plan_document["pattern"] == "eight");
  const int n = plan.trajectory.num_slots() / 2;
  Json request = {{"state",
                   {{"position", buoyplan::api::vec2_json(plan.trajectory.q[n])},
                    {"velocity", buoyplan::api::vec2_json(plan.trajectory.v[n] + sc.wind)},
                    {"time_s", 100},
                    {"lap", 2},
                    {"collected_bits", {0.3 * sc.buoys[0].data_bits}}}},
                  {"wind", {{"velocity", buoyplan::api::vec2_json(sc.wind)}}}};
  const ReplanInput input = parse_replan_request(request, sc, plan_document);
  const buoyplan::Replan rest = buoyplan::replan(
      sc, buoyplan::testing::flown(plan), input.request, buoyplan::Deadline::max());
  REQUIRE(rest.plan.cyclical);
  const Json answer = buoyplan::api::replan_to_json(rest, input, plan_document);
  CHECK(answer["pattern"] == "eight");
  CHECK(answer["orientation_deg"] == plan_document["orientation_deg"]);
  CHECK(answer["initial"] == plan_document["initial"]);
  CHECK(answer["laps"] == rest.laps_left);
  // The answer reads back as a plan the one evaluator gives the same figures (its entry's
  // slots vary: their lengths come from the points' t).
  CHECK(!answer["entry"].contains("slot_s"));
  const buoyplan::FlownPlan read_back = buoyplan::api::parse_plan(answer, sc.buoys.size());
  const buoyplan::MissionEvaluation again = buoyplan::evaluate_mission(rest.rest, read_back);
  CHECK(again.total.energy_J == doctest::Approx(answer["energy_J"].get<double>()).epsilon(1e-12));
  CHECK(again.total.feasible == rest.plan.cyclical->mission.feasible);
}
