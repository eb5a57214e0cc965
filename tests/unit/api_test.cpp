// api/: the JSON contract of scenarios and plans.
#include <doctest/doctest.h>

#include "input_errors.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "api/plan_json.h"
#include "api/scenario_json.h"

using buoyplan::CyclicalMission;
using buoyplan::Method;
using buoyplan::Parameters;
using buoyplan::Plan;
using buoyplan::Scenario;
using buoyplan::SolverOptions;
using buoyplan::TourMission;
using buoyplan::TransitMission;
using buoyplan::Vec2;
using buoyplan::api::InvalidInput;
using buoyplan::api::Json;
using buoyplan::api::Pointer;

namespace {

Json full_example() {
  return Json::parse(R"({
    "buoys": [{"id": "north", "position": [10, 200], "data_bits": 1.4e9},
              {"position": [-50, -20], "data_bits": 2e8}],
    "wind": {"velocity": [5, -1]},
    "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0], "duration_s": 120,
                "start_velocity": [30, 0], "end_velocity": [29, 1]},
    "params": {"altitude_m": 90, "bandwidth_hz": 2e6, "snr_ref_db": 60, "v_max": 80,
               "v_stall": 4, "a_max": 6, "A": 1e-3, "C": 2000, "g": 9.81, "mass_kg": 12,
               "slot_s": 0.25},
    "solver": {"method": "sca", "max_iterations": 50, "time_limit_s": 30,
               "sca_tolerance": 1e-5}
  })");
}

Json minimal_example() {
  return Json::parse(R"({
    "buoys": [{"position": [0, 0], "data_bits": 2e8}],
    "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}
  })");
}

using buoyplan::testing::contains;
using buoyplan::testing::error_pointers;

void erase(Json& j, const std::string& pointer) {
  const Pointer p(pointer);
  j.at(p.parent_pointer()).erase(p.back());
}

// A 2-slot plan (3 points) for 2 buoys, every number distinct.
Plan small_plan() {
  Plan plan;
  plan.status = buoyplan::PlanStatus::kFeasible;
  plan.message = "hand-made";
  plan.trajectory.slot_s = 0.5;
  plan.trajectory.q = {Vec2(-10, 1), Vec2(5.25, 2.5), Vec2(20.125, 3.75)};
  plan.trajectory.v = {Vec2(30, 3), Vec2(29.5, 2), Vec2(29, 1.5)};
  plan.trajectory.a = {Vec2(-1, -2), Vec2(-1, -1)};
  plan.schedule.tau.resize(2, 2);
  plan.schedule.tau << 0.1, 0.4, 0.3, 0.2;
  plan.evaluation.energy_J = 150.0;
  plan.energy_J = 150.0;
  plan.evaluation.lower_bound_J = 100.0;
  plan.evaluation.collected_bits = {1e6, 2e6};
  plan.evaluation.duration_s = 1.0;
  plan.summary.energy_history = {160.0, 155.0};
  return plan;
}

Scenario small_scenario() {
  Scenario s;
  s.buoys = {{"a", Vec2(0, 0), 1e6}, {"b", Vec2(10, 0), 2e6}};
  std::get<TransitMission>(s.mission).start = Vec2(-10, 1);
  std::get<TransitMission>(s.mission).end = Vec2(20.125, 3.75);
  return s;
}

}  // namespace

TEST_CASE("parse_scenario reads every field of the full example") {
  const Scenario s = buoyplan::api::parse_scenario(full_example());
  REQUIRE(s.buoys.size() == 2);
  CHECK(s.buoys[0].id == "north");
  CHECK(s.buoys[0].position == Vec2(10, 200));
  CHECK(s.buoys[0].data_bits == 1.4e9);
  CHECK(s.buoys[1].id == "b2");  // default: "b<index+1>"
  CHECK(s.wind == Vec2(5, -1));
  CHECK(std::get<TransitMission>(s.mission).start == Vec2(-600, 0));
  CHECK(std::get<TransitMission>(s.mission).end == Vec2(600, 0));
  CHECK(std::get<TransitMission>(s.mission).duration_s == 120.0);
  CHECK(std::get<TransitMission>(s.mission).start_velocity == Vec2(30, 0));
  CHECK(std::get<TransitMission>(s.mission).end_velocity == Vec2(29, 1));
  CHECK(s.params.altitude_m == 90);
  CHECK(s.params.bandwidth_hz == 2e6);
  CHECK(s.params.snr_ref_db == 60);
  CHECK(s.params.v_max == 80);
  CHECK(s.params.v_stall == 4);
  CHECK(s.params.a_max == 6);
  CHECK(s.params.A == 1e-3);
  CHECK(s.params.C == 2000);
  CHECK(s.params.g == 9.81);
  CHECK(s.params.mass_kg == 12);
  CHECK(s.params.slot_s == 0.25);
  CHECK(s.solver.method == Method::kSca);
  CHECK(s.solver.max_iterations == 50);
  CHECK(s.solver.time_limit_s == 30);
  CHECK(s.solver.sca_tolerance == 1e-5);
}

TEST_CASE("parse_scenario applies the defaults of Parameters and SolverOptions") {
  const Scenario s = buoyplan::api::parse_scenario(minimal_example());
  const Parameters defaults;
  for (const auto& field : buoyplan::parameter_fields())
    CHECK_MESSAGE(s.params.*field.member == defaults.*field.member, field.name);
  const SolverOptions solver;
  CHECK(s.solver.method == solver.method);
  CHECK(s.solver.max_iterations == solver.max_iterations);
  CHECK(s.solver.time_limit_s == solver.time_limit_s);
  CHECK(s.wind == Vec2::Zero());
  CHECK(s.buoys[0].id == "b1");
  CHECK_FALSE(std::get<TransitMission>(s.mission).duration_s);
  CHECK_FALSE(std::get<TransitMission>(s.mission).start_velocity);
  CHECK_FALSE(std::get<TransitMission>(s.mission).end_velocity);
}

TEST_CASE("a south wind (from 180 degrees) blows toward the north") {
  Json j = minimal_example();
  j["wind"] = {{"speed", 10}, {"from_deg", 180}};
  const Vec2 wind = buoyplan::api::parse_scenario(j).wind;
  CHECK(wind.x() == doctest::Approx(0.0));
  CHECK(wind.y() == doctest::Approx(10.0));
}

TEST_CASE("each bad input is reported at its own pointer") {
  struct Case {
    const char* what;
    std::function<void(Json&)> spoil;
    const char* pointer;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"document not an object",
       [](Json& j) {
         j = Json::array({1, 2});
       },
       ""},
      {"missing buoys", [](Json& j) { j.erase("buoys"); }, "/buoys"},
      {"empty buoys", [](Json& j) { j["buoys"] = Json::array(); }, "/buoys"},
      {"buoys not an array", [](Json& j) { j["buoys"] = 3; }, "/buoys"},
      {"3-element position",
       [](Json& j) {
         j["buoys"][1]["position"] = {1, 2, 3};
       },
       "/buoys/1/position"},
      {"position of strings",
       [](Json& j) {
         j["buoys"][0]["position"] = {"0", "0"};
       },
       "/buoys/0/position"},
      {"negative data_bits", [](Json& j) { j["buoys"][0]["data_bits"] = -1; },
       "/buoys/0/data_bits"},
      {"infinite data_bits", [&](Json& j) { j["buoys"][0]["data_bits"] = inf; },
       "/buoys/0/data_bits"},
      {"missing data_bits", [](Json& j) { erase(j, "/buoys/1/data_bits"); }, "/buoys/1/data_bits"},
      {"empty id", [](Json& j) { j["buoys"][0]["id"] = ""; }, "/buoys/0/id"},
      {"duplicate id", [](Json& j) { j["buoys"][1]["id"] = "north"; }, "/buoys/1/id"},
      {"default id taken", [](Json& j) { j["buoys"][0]["id"] = "b2"; }, "/buoys/1/id"},
      {"unknown top-level key", [](Json& j) { j["buoy"] = Json::array(); }, "/buoy"},
      {"unknown buoy key", [](Json& j) { j["buoys"][0]["bits"] = 1; }, "/buoys/0/bits"},
      {"unknown params key", [](Json& j) { j["params"]["vmax"] = 90; }, "/params/vmax"},
      {"unknown solver key", [](Json& j) { j["solver"]["tolerance"] = 1e-3; }, "/solver/tolerance"},
      {"unknown mission key", [](Json& j) { j["mission"]["duration"] = 100; }, "/mission/duration"},
      {"unknown wind key", [](Json& j) { j["wind"]["direction"] = 90; }, "/wind/direction"},
      {"bad method", [](Json& j) { j["solver"]["method"] = "ipopt"; }, "/solver/method"},
      {"fractional max_iterations", [](Json& j) { j["solver"]["max_iterations"] = 2.5; },
       "/solver/max_iterations"},
      {"max_iterations over the limit", [](Json& j) { j["solver"]["max_iterations"] = 1e6; },
       "/solver/max_iterations"},
      {"zero duration", [](Json& j) { j["mission"]["duration_s"] = 0; }, "/mission/duration_s"},
      {"negative duration", [](Json& j) { j["mission"]["duration_s"] = -5; },
       "/mission/duration_s"},
      {"unsupported mission type", [](Json& j) { j["mission"]["type"] = "survey"; },
       "/mission/type"},
      {"missing mission", [](Json& j) { j.erase("mission"); }, "/mission"},
      {"missing start", [](Json& j) { erase(j, "/mission/start"); }, "/mission/start"},
      {"1-element start_velocity", [](Json& j) { j["mission"]["start_velocity"] = {1}; },
       "/mission/start_velocity"},
      {"both wind forms", [](Json& j) { j["wind"]["speed"] = 5; }, "/wind"},
      {"empty wind", [](Json& j) { j["wind"] = Json::object(); }, "/wind"},
      {"speed without from_deg",
       [](Json& j) {
         j["wind"] = {{"speed", 5}};
       },
       "/wind/from_deg"},
      {"negative wind speed",
       [](Json& j) {
         j["wind"] = {{"speed", -5}, {"from_deg", 0}};
       },
       "/wind/speed"},
      {"params not an object", [](Json& j) { j["params"] = Json::array(); }, "/params"},
      {"boolean v_max", [](Json& j) { j["params"]["v_max"] = true; }, "/params/v_max"},
      {"negative slot", [](Json& j) { j["params"]["slot_s"] = -0.5; }, "/params/slot_s"},
      {"v_stall above v_max", [](Json& j) { j["params"]["v_stall"] = 90; }, "/params/v_stall"},
      {"snr_ref_db out of range", [](Json& j) { j["params"]["snr_ref_db"] = 300; },
       "/params/snr_ref_db"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    Json j = full_example();
    c.spoil(j);
    const std::vector<std::string> pointers = error_pointers(j);
    CHECK_MESSAGE(contains(pointers, c.pointer), "expected an error at \"" << c.pointer << "\"");
  }
}

TEST_CASE("every bad field is reported, not only the first") {
  Json j = full_example();
  j["buoys"][0]["data_bits"] = -1;
  j["buoys"][1]["position"] = {1, 2, 3};
  j["params"]["v_max"] = "fast";
  j["solver"]["method"] = "ipopt";
  j["colour"] = "red";
  const std::vector<std::string> pointers = error_pointers(j);
  CHECK(pointers.size() == 5);
  for (const char* p :
       {"/buoys/0/data_bits", "/buoys/1/position", "/params/v_max", "/solver/method", "/colour"})
    CHECK_MESSAGE(contains(pointers, p), p);
}

// A section's own check (IsValid) is skipped after an error inside that section, not after
// one at a sibling whose name merely starts the same: /paramsX is not under /params.
TEST_CASE("an error under a sibling key with a longer name does not hide a section's check") {
  Json j = full_example();
  j["paramsX"] = 1;
  j["params"]["v_stall"] = 90;  // above v_max = 80: only Parameters::IsValid sees it
  const std::vector<std::string> pointers = error_pointers(j);
  CHECK(contains(pointers, "/paramsX"));
  CHECK(contains(pointers, "/params/v_stall"));
}

// Issue 21: a malformed body's detail read "400: : malformed JSON ...".
TEST_CASE("InvalidInput about the whole document prints no empty pointer before its reason") {
  try {
    buoyplan::api::parse_json_text("{\"buoys\": [");
    FAIL("no exception");
  } catch (const InvalidInput& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "");
    CHECK(std::string(e.what()) == e.errors[0].message);
    CHECK(std::string(e.what()).rfind("malformed JSON", 0) == 0);
  }
}

TEST_CASE("InvalidInput names the pointer and the reason in what()") {
  Json j = full_example();
  j["buoys"][0]["position"] = {1, 2, 3};
  try {
    buoyplan::api::parse_scenario(j);
    FAIL("no exception");
  } catch (const InvalidInput& e) {
    CHECK(std::string(e.what()) == "/buoys/0/position: must be an array of 2 numbers");
  }
}

TEST_CASE("malformed JSON text is an InvalidInput at the root pointer") {
  // 1e400 is well-formed JSON but overflows a double: refused as clearly as a syntax error.
  for (const char* text : {"{\"buoys\": [", "", "{buoys: 1}", "[1, 2,]", "{\"a\": 1e400}"}) {
    CAPTURE(text);
    try {
      buoyplan::api::parse_json_text(text);
      FAIL("no exception");
    } catch (const InvalidInput& e) {
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].pointer == "");
      CHECK(e.errors[0].message.rfind("malformed JSON", 0) == 0);
    }
  }
  CHECK(buoyplan::api::parse_json_text(R"({"a": [1, 2]})")["a"][1] == 2);
}

TEST_CASE("validate's dotted paths become JSON pointers") {
  const auto e = buoyplan::api::input_error({{"buoys", "2", "data_bits"}, "must be >= 0"});
  CHECK(e.pointer == "/buoys/2/data_bits");
  CHECK(e.message == "must be >= 0");
  const auto plain = buoyplan::api::input_error({{}, "start and end coincide"});
  CHECK(plain.pointer == "");
  CHECK(plain.message == "start and end coincide");
}

TEST_CASE("a plan's trajectory and schedule read back as written") {
  const Plan plan = small_plan();
  // Through text too: the numbers must survive printing.
  const Json j = Json::parse(buoyplan::api::plan_to_json(plan, small_scenario()).dump(2));
  REQUIRE(j["trajectory"].size() == 3);
  CHECK(j["trajectory"][2]["t"] == 1.0);
  CHECK(j["trajectory"][2]["ax"] == 0.0);  // the last point starts no slot

  const buoyplan::Trajectory t = buoyplan::api::parse_trajectory(j);
  CHECK(t.slot_s == plan.trajectory.slot_s);
  CHECK(t.q == plan.trajectory.q);
  CHECK(t.v == plan.trajectory.v);
  CHECK(t.a == plan.trajectory.a);
  const buoyplan::Schedule s = buoyplan::api::parse_schedule(j);
  CHECK(s.tau == plan.schedule.tau);

  const buoyplan::FlownPlan both = buoyplan::api::parse_plan(j, 2);
  CHECK(both.trajectory.q == plan.trajectory.q);
  CHECK(both.schedule.tau == plan.schedule.tau);
  CHECK(buoyplan::api::parse_trajectory(j["trajectory"], 0.5).a == plan.trajectory.a);
  CHECK(buoyplan::api::parse_schedule(j["schedule"]).tau == plan.schedule.tau);
}

TEST_CASE("plan_to_json writes the documented fields") {
  const Json j = buoyplan::api::plan_to_json(small_plan(), small_scenario());
  for (const char* key : {"status",     "message",    "energy_J",      "slot_s",
                          "duration_s", "trajectory", "schedule",      "collected_bits",
                          "buoys",      "violations", "lower_bound_J", "gap_to_lower_bound",
                          "benchmark",  "solver",     "params",        "wind",
                          "mission",    "version",    "power_W",       "warnings"})
    CHECK_MESSAGE(j.contains(key), key);
  CHECK(j.size() == 20);
  CHECK(j["status"] == "feasible");
  CHECK(j["energy_J"] == 150.0);
  CHECK(j["gap_to_lower_bound"].get<double>() == doctest::Approx(0.5));
  CHECK(j["buoys"][1]["id"] == "b");
  CHECK(j["violations"].size() == 13);  // 11 fields of Violations, worst_scaled, feasible
  CHECK(j["violations"].contains("throughput_relative"));
  CHECK(j["violations"].contains("worst_scaled"));
  CHECK(j["params"].size() == buoyplan::parameter_fields().size());
  CHECK(j["mission"]["type"] == "transit");
  CHECK_FALSE(j["mission"].contains("duration_s"));  // left out by the user: left out here
  for (const char* key : {"feasible", "energy_J", "airspeed", "ground_speed", "duration_s",
                          "capacity_bits", "message"})
    CHECK_MESSAGE(j["benchmark"].contains(key), key);
}

TEST_CASE("the params and mission echoed by a plan parse back as a scenario") {
  Scenario scenario = buoyplan::api::parse_scenario(full_example());
  Plan plan = small_plan();
  plan.params = scenario.params;
  const Json j = buoyplan::api::plan_to_json(plan, scenario);
  Json echo = {{"buoys", j["buoys"]},
               {"wind", j["wind"]},
               {"mission", j["mission"]},
               {"params", j["params"]}};
  const Scenario back = buoyplan::api::parse_scenario(echo);
  CHECK(back.params.slot_s == scenario.params.slot_s);
  CHECK(back.params.A == scenario.params.A);
  CHECK(std::get<TransitMission>(back.mission).end_velocity ==
        std::get<TransitMission>(scenario.mission).end_velocity);
  CHECK(back.wind == scenario.wind);
  CHECK(back.buoys[1].id == "b2");
}

TEST_CASE("non-finite numbers are written as null") {
  Plan plan = small_plan();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plan.summary.energy_history = {160.0, nan, std::numeric_limits<double>::infinity()};
  plan.summary.records = {{"nlp", 1, 10.0, 0.5, nan, nan, 0.1}};
  plan.evaluation.lower_bound_J = 0.0;
  const Json j = buoyplan::api::plan_to_json(plan, small_scenario());
  CHECK(j["solver"]["energy_history"][0] == 160.0);
  CHECK(j["solver"]["energy_history"][1].is_null());
  CHECK(j["solver"]["energy_history"][2].is_null());
  CHECK(j["solver"]["records"][0]["energy_J"].is_null());
  CHECK(j["solver"]["records"][0]["objective"] == 10.0);
  CHECK(j["gap_to_lower_bound"].is_null());  // no lower bound to compare with
  CHECK_NOTHROW(Json::parse(j.dump()));
}

TEST_CASE("evaluation_to_json carries the verdict") {
  buoyplan::Evaluation e;
  e.energy_J = 12.5;
  e.collected_bits = {3.0};
  e.lower_bound_J = 10;
  e.duration_s = 2;
  e.feasible = true;
  e.violations.tdma_s = 1e-9;
  const Json j = buoyplan::api::evaluation_to_json(e);
  CHECK(j["energy_J"] == 12.5);
  CHECK(j["collected_bits"] == Json::array({3.0}));
  CHECK(j["lower_bound_J"] == 10.0);
  CHECK(j["duration_s"] == 2.0);
  CHECK(j["feasible"] == true);
  CHECK(j["violations"]["tdma_s"] == 1e-9);
  CHECK(j["violations"]["feasible"] == true);
}

TEST_CASE("a bad plan file is reported at its pointers") {
  const Json good = buoyplan::api::plan_to_json(small_plan(), small_scenario());
  const auto pointers_of = [](const Json& j, std::size_t num_buoys) {
    std::vector<std::string> pointers;
    try {
      buoyplan::api::parse_plan(j, num_buoys);
    } catch (const InvalidInput& e) {
      for (const auto& error : e.errors) pointers.push_back(error.pointer);
    }
    return pointers;
  };
  CHECK(pointers_of(good, 2).empty());
  CHECK(contains(pointers_of(good, 3), "/schedule/0"));  // one entry per buoy

  Json j = good;
  j["trajectory"][1]["vx"] = "fast";
  j["trajectory"][2]["t"] = 7;
  j["trajectory"][0]["z"] = 0;
  j["schedule"][1] = {0.1};
  j["slot_s"] = 0;
  const auto pointers = pointers_of(j, 2);
  for (const char* p : {"/trajectory/1/vx", "/trajectory/0/z", "/schedule/1", "/slot_s"})
    CHECK_MESSAGE(contains(pointers, p), p);

  Json shifted = good;
  shifted["trajectory"][2]["t"] = 7;
  CHECK(contains(pointers_of(shifted, 2), "/trajectory/2/t"));  // t = n * slot_s

  Json short_schedule = good;
  short_schedule["schedule"].erase(1);
  CHECK(contains(pointers_of(short_schedule, 2), "/schedule"));  // one row per slot
}

TEST_CASE("a plan without slot_s (a tour's) reads each slot's length from its points' t") {
  Json j = buoyplan::api::plan_to_json(small_plan(), small_scenario());
  j.erase("slot_s");
  j["trajectory"][1]["t"] = 0.25;  // slots of 0.25 and 0.75 s
  const buoyplan::FlownPlan p = buoyplan::api::parse_plan(j, 2);
  CHECK(p.trajectory.t == std::vector<double>{0, 0.25, 1.0});
  CHECK(p.trajectory.slot_length(0) == 0.25);
  CHECK(p.trajectory.slot_length(1) == 0.75);
  CHECK(p.trajectory.duration_s() == 1.0);

  j["trajectory"][2]["t"] = 0.25;  // no time to fly slot 1 in
  try {
    buoyplan::api::parse_plan(j, 2);
    FAIL("a slot of no length was accepted");
  } catch (const buoyplan::api::InvalidInput& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/trajectory/2/t");
  }
}

TEST_CASE("cyclical and tour missions parse, with their own fields checked") {
  Json j = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 6e9}],
                           "mission": {"type": "cyclical", "laps": 20, "pattern": "eight",
                                       "start": [-900, 0]}})");
  const buoyplan::Scenario s = buoyplan::api::parse_scenario(j);
  CHECK(std::holds_alternative<CyclicalMission>(s.mission));
  CHECK(std::get<CyclicalMission>(s.mission).laps == 20);
  CHECK(std::get<CyclicalMission>(s.mission).pattern == buoyplan::Pattern::kEight);
  REQUIRE(std::get<CyclicalMission>(s.mission).start);
  CHECK(std::get<CyclicalMission>(s.mission).start->x() == -900);
  j["mission"]["pattern"] = "square";
  CHECK_THROWS_WITH(buoyplan::api::parse_scenario(j), doctest::Contains("/mission/pattern"));
  j["mission"]["pattern"] = "auto";
  j["mission"]["laps"] = 0;
  CHECK_THROWS_WITH(buoyplan::api::parse_scenario(j), doctest::Contains("/mission/laps"));
  const Json tour = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e9}],
                                   "mission": {"type": "tour", "start": [0, 0], "end": [5000, 0],
                                               "loiter_bits": 5e8}})");
  const buoyplan::Scenario t = buoyplan::api::parse_scenario(tour);
  CHECK(std::holds_alternative<TourMission>(t.mission));
  CHECK(std::get<TourMission>(t.mission).loiter_bits == 5e8);
}

TEST_CASE("a schedule's shape is checked before its matrix is allocated") {
  // Row 0 of 100 000 entries and 100 000 empty rows: 80 GB as a matrix, a few hundred KB
  // as JSON. Every short row is an error; nothing of the matrix's size is allocated.
  Json plan = buoyplan::api::plan_to_json(small_plan(), small_scenario());
  Json rows = Json::array();
  rows.push_back(Json(std::vector<double>(100000, 0.0)));
  for (int n = 0; n < 100000; ++n) rows.push_back(Json::array());
  plan["schedule"] = rows;
  try {
    buoyplan::api::parse_plan(plan, 2);
    FAIL("a ragged schedule was accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.errors.size() == buoyplan::api::JsonReader::kMaxErrors);
    CHECK(e.errors[0].pointer == "/schedule/1");
    CHECK(e.errors.back().message.find("more problems") != std::string::npos);
  }
}
