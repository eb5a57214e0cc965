// Issue 24's inputs and outputs in JSON: wind.uncertainty, params.battery_J, solver.risk
// (read, defaulted, refused at their pointers) and a plan's risk as written.
#include <doctest/doctest.h>

#include "input_errors.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "solver/validation.h"

using buoyplan::Plan;
using buoyplan::Risk;
using buoyplan::Scenario;
using buoyplan::Vec2;
using buoyplan::api::Json;
using buoyplan::testing::contains;
using buoyplan::testing::error_pointers;

namespace {

Json scenario_with(const Json& wind, const Json& params = Json::object(),
                   const Json& solver = Json::object()) {
  Json j = Json::parse(R"({
    "buoys": [{"position": [0, 0], "data_bits": 2e8}],
    "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}
  })");
  j["wind"] = wind;
  j["params"] = params;
  j["solver"] = solver;
  return j;
}

Json uncertain_wind(const Json& uncertainty) {
  return {{"velocity", {3, -1}}, {"uncertainty", uncertainty}};
}

// Every number distinct, so that a figure written in another's place shows.
Risk hand_built_risk() {
  Risk r;
  r.samples = 1000;
  r.seed = 9007199254740991u;  // 2^53 - 1: written as the integer it is
  r.out_of_sample = true;
  r.any = {0.125, 0.105, 0.147};
  r.data_shortfall = {0.1, 0.083, 0.12};
  r.envelope = {0.03, 0.021, 0.043};
  r.energy_J = {85000.5, 84900.25, 87000.75, 91000.125};
  r.duration_s = {612.5, 611.25, 620.75, 633.0};
  r.worst_fraction_p5 = 0.9875;
  r.worst_fraction_min = 0.95;
  return r;
}

}  // namespace

TEST_CASE("wind.uncertainty: std_mps as one number or [east, north], gusts defaulted") {
  const Scenario one =
      buoyplan::api::parse_scenario(scenario_with(uncertain_wind({{"std_mps", 2}})));
  REQUIRE(one.wind_uncertainty);
  CHECK(one.wind == Vec2(3, -1));  // the forecast mean is still the plan's wind
  CHECK(one.wind_uncertainty->std_mps == Vec2(2, 2));
  CHECK(one.wind_uncertainty->gust_std_mps == 0);
  CHECK(one.wind_uncertainty->gust_time_s == 5);
  CHECK_FALSE(one.wind_uncertainty->ensemble());

  const Scenario axes = buoyplan::api::parse_scenario(scenario_with(
      uncertain_wind({{"std_mps", {1.5, 0.5}}, {"gust_std_mps", 1}, {"gust_time_s", 7.5}})));
  REQUIRE(axes.wind_uncertainty);
  CHECK(axes.wind_uncertainty->std_mps == Vec2(1.5, 0.5));
  CHECK(axes.wind_uncertainty->gust_std_mps == 1);
  CHECK(axes.wind_uncertainty->gust_time_s == 7.5);

  const Scenario certain = buoyplan::api::parse_scenario(scenario_with({{"velocity", {3, -1}}}));
  CHECK_FALSE(certain.wind_uncertainty);
}

TEST_CASE("wind.uncertainty: samples are an ensemble's members, in order") {
  const Scenario s = buoyplan::api::parse_scenario(
      scenario_with(uncertain_wind({{"samples", {{4, -1}, {2.5, 0.5}, {3, -2}}}})));
  REQUIRE(s.wind_uncertainty);
  CHECK(s.wind_uncertainty->ensemble());
  CHECK(s.wind_uncertainty->samples == std::vector<Vec2>{Vec2(4, -1), Vec2(2.5, 0.5), Vec2(3, -2)});
  CHECK(s.wind_uncertainty->std_mps == Vec2::Zero());
}

TEST_CASE("params.battery_J and solver.risk are read; absent, their defaults stay") {
  const Scenario given = buoyplan::api::parse_scenario(
      scenario_with(uncertain_wind({{"std_mps", 1}}), {{"battery_J", 250000}},
                    {{"risk", {{"samples", 400}, {"seed", 77}, {"max_probability", 0.01}}}}));
  REQUIRE(given.params.battery_J);
  CHECK(*given.params.battery_J == 250000);
  CHECK(given.solver.risk.samples == 400);
  CHECK(given.solver.risk.seed == 77u);
  REQUIRE(given.solver.risk.max_probability);
  CHECK(*given.solver.risk.max_probability == 0.01);

  const Scenario bare = buoyplan::api::parse_scenario(scenario_with({{"velocity", {3, -1}}}));
  const buoyplan::RiskOptions defaults;
  CHECK_FALSE(bare.params.battery_J);
  CHECK(bare.solver.risk.samples == defaults.samples);
  CHECK(bare.solver.risk.seed == defaults.seed);
  CHECK_FALSE(bare.solver.risk.max_probability);
}

TEST_CASE("each bad field of issue 24 is reported at its own pointer") {
  struct Case {
    const char* what;
    Json document;
    const char* pointer;
  };
  const auto risk = [](const Json& options) {
    return scenario_with(uncertain_wind({{"std_mps", 1}}), Json::object(), {{"risk", options}});
  };
  std::vector<Json> too_many(buoyplan::kMaxEnsembleMembers + 1, Json::array({1, 0}));
  const std::vector<Case> cases = {
      {"both std_mps and samples",
       scenario_with(uncertain_wind({{"std_mps", 1}, {"samples", {{1, 0}, {2, 0}}}})),
       "/wind/uncertainty/samples"},
      {"neither std_mps nor samples", scenario_with(uncertain_wind({{"gust_std_mps", 1}})),
       "/wind/uncertainty"},
      {"uncertainty without a mean wind", scenario_with({{"uncertainty", {{"std_mps", 1}}}}),
       "/wind"},
      {"uncertainty not an object", scenario_with(uncertain_wind(2)), "/wind/uncertainty"},
      {"unknown uncertainty key", scenario_with(uncertain_wind({{"std_mps", 1}, {"sigma", 1}})),
       "/wind/uncertainty/sigma"},
      {"negative std_mps", scenario_with(uncertain_wind({{"std_mps", -1}})),
       "/wind/uncertainty/std_mps"},
      {"one negative axis", scenario_with(uncertain_wind({{"std_mps", {1, -0.5}}})),
       "/wind/uncertainty/std_mps"},
      {"std_mps of 3 numbers", scenario_with(uncertain_wind({{"std_mps", {1, 2, 3}}})),
       "/wind/uncertainty/std_mps"},
      {"std_mps a string", scenario_with(uncertain_wind({{"std_mps", "2"}})),
       "/wind/uncertainty/std_mps"},
      {"std_mps beyond any wind", scenario_with(uncertain_wind({{"std_mps", 150}})),
       "/wind/uncertainty/std_mps"},
      {"negative gust_std_mps",
       scenario_with(uncertain_wind({{"std_mps", 1}, {"gust_std_mps", -0.1}})),
       "/wind/uncertainty/gust_std_mps"},
      {"zero gust_time_s", scenario_with(uncertain_wind({{"std_mps", 1}, {"gust_time_s", 0}})),
       "/wind/uncertainty/gust_time_s"},
      {"gust_time_s a string",
       scenario_with(uncertain_wind({{"std_mps", 1}, {"gust_time_s", "5"}})),
       "/wind/uncertainty/gust_time_s"},
      {"an empty ensemble", scenario_with(uncertain_wind({{"samples", Json::array()}})),
       "/wind/uncertainty/samples"},
      {"an ensemble of one", scenario_with(uncertain_wind({{"samples", {{1, 0}}}})),
       "/wind/uncertainty/samples"},
      {"an ensemble too large", scenario_with(uncertain_wind({{"samples", too_many}})),
       "/wind/uncertainty/samples"},
      {"a member of 3 numbers", scenario_with(uncertain_wind({{"samples", {{1, 0}, {1, 2, 3}}}})),
       "/wind/uncertainty/samples/1"},
      {"a member beyond any wind", scenario_with(uncertain_wind({{"samples", {{1, 0}, {0, 101}}}})),
       "/wind/uncertainty/samples/1"},
      {"zero battery_J", scenario_with({{"velocity", {1, 0}}}, {{"battery_J", 0}}),
       "/params/battery_J"},
      {"battery_J a string", scenario_with({{"velocity", {1, 0}}}, {{"battery_J", "full"}}),
       "/params/battery_J"},
      {"risk not an object", risk(1000), "/solver/risk"},
      {"unknown risk key", risk({{"draws", 10}}), "/solver/risk/draws"},
      {"zero samples", risk({{"samples", 0}}), "/solver/risk/samples"},
      {"fractional samples", risk({{"samples", 10.5}}), "/solver/risk/samples"},
      {"samples over the solver's limit", risk({{"samples", 2000000}}), "/solver/risk/samples"},
      {"negative seed", risk({{"seed", -1}}), "/solver/risk/seed"},
      {"fractional seed", risk({{"seed", 1.5}}), "/solver/risk/seed"},
      {"seed a string", risk({{"seed", "7"}}), "/solver/risk/seed"},
      {"max_probability 0", risk({{"max_probability", 0}}), "/solver/risk/max_probability"},
      {"max_probability 1", risk({{"max_probability", 1}}), "/solver/risk/max_probability"},
      {"max_probability without uncertainty",
       scenario_with({{"velocity", {1, 0}}}, Json::object(),
                     {{"risk", {{"max_probability", 0.01}}}}),
       "/solver/risk/max_probability"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const std::vector<std::string> pointers = error_pointers(c.document);
    CHECK_MESSAGE(contains(pointers, c.pointer), "expected an error at \"" << c.pointer << "\"");
    // The one problem of each case, named once: no echo of it at another pointer.
    CHECK(pointers.size() == 1);
  }
}

// A seed is an integer a JSON number holds exactly: through a double, 2^53 + 1 would be
// read as 2^53, and a user's seed silently become another.
TEST_CASE("solver.risk.seed: integers up to 2^53 - 1, read exactly") {
  const auto seed_of = [](const std::string& seed_text) {
    const Json j = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 2e8}],
        "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
        "solver": {"risk": {"seed": )" +
                               seed_text + "}}}");
    return buoyplan::api::read_scenario(j);
  };
  CHECK(seed_of("9007199254740991").scenario.solver.risk.seed == 9007199254740991u);
  CHECK(seed_of("0").scenario.solver.risk.seed == 0u);
  CHECK(seed_of("12.0").scenario.solver.risk.seed == 12u);
  CHECK(seed_of("9007199254740991").errors.empty());
  for (const char* refused :
       {"9007199254740992", "9007199254740993", "18446744073709551615", "1e300", "-3"}) {
    CAPTURE(refused);
    const auto reading = seed_of(refused);
    REQUIRE(reading.errors.size() == 1);
    CHECK(reading.errors[0].pointer == "/solver/risk/seed");
    CHECK(reading.errors[0].message.find("9007199254740991") != std::string::npos);
  }
}

TEST_CASE("risk_to_json writes every figure of a hand-built Risk in its place") {
  Risk r = hand_built_risk();
  const Json j = buoyplan::api::risk_to_json(r);
  CHECK(j["samples"] == 1000);
  CHECK(j["seed"].get<std::uint64_t>() == 9007199254740991u);
  CHECK(j["out_of_sample"] == true);
  const Json& p = j["probability"];
  CHECK(p["any"] == Json::parse(R"({"value": 0.125, "ci95": [0.105, 0.147]})"));
  CHECK(p["data_shortfall"] == Json::parse(R"({"value": 0.1, "ci95": [0.083, 0.12]})"));
  CHECK(p["envelope"] == Json::parse(R"({"value": 0.03, "ci95": [0.021, 0.043]})"));
  CHECK(p.contains("battery"));
  CHECK(p["battery"].is_null());  // no battery_J: nothing to run flat
  CHECK(j["energy_J"] ==
        Json::parse(R"({"mean": 85000.5, "p50": 84900.25, "p95": 87000.75, "max": 91000.125})"));
  CHECK(j["duration_s"] ==
        Json::parse(R"({"mean": 612.5, "p50": 611.25, "p95": 620.75, "max": 633.0})"));
  CHECK(j["worst_buoy_fraction"] == Json::parse(R"({"p5": 0.9875, "min": 0.95})"));
  CHECK(j.size() == 7);

  r.battery = buoyplan::Probability{0.02, 0.013, 0.031};
  r.energy_J.max = NAN;  // written as null, as every figure that is not finite
  const Json with_battery = buoyplan::api::risk_to_json(r);
  CHECK(with_battery["probability"]["battery"] ==
        Json::parse(R"({"value": 0.02, "ci95": [0.013, 0.031]})"));
  CHECK(with_battery["energy_J"]["max"].is_null());
}

TEST_CASE("a plan carries risk only when it has one, and echoes the uncertainty and battery") {
  const Json input =
      scenario_with(uncertain_wind({{"std_mps", {2, 1}}, {"gust_std_mps", 1}, {"gust_time_s", 5}}),
                    {{"battery_J", 300000}});
  const Scenario s = buoyplan::api::parse_scenario(input);
  Plan plan;
  plan.params = s.params;
  CHECK_FALSE(buoyplan::api::plan_to_json(plan, s).contains("risk"));
  plan.risk = hand_built_risk();
  const Json j = buoyplan::api::plan_to_json(plan, s);
  CHECK(j["risk"] == buoyplan::api::risk_to_json(*plan.risk));
  CHECK(j["params"]["battery_J"] == 300000.0);
  CHECK(j["wind"]["uncertainty"] ==
        Json::parse(R"({"std_mps": [2, 1], "gust_std_mps": 1, "gust_time_s": 5})"));
  // The echo reads back as the scenario it came from.
  Json again = input;
  again["wind"] = j["wind"];
  again["params"] = j["params"];
  const Scenario back = buoyplan::api::parse_scenario(again);
  REQUIRE(back.wind_uncertainty);
  CHECK(back.wind_uncertainty->std_mps == Vec2(2, 1));
  CHECK(back.params.battery_J == s.params.battery_J);

  Plan certain;
  const Scenario no_battery = buoyplan::api::parse_scenario(scenario_with({{"velocity", {1, 0}}}));
  certain.params = no_battery.params;
  const Json plain = buoyplan::api::plan_to_json(certain, no_battery);
  CHECK_FALSE(plain["params"].contains("battery_J"));
  CHECK_FALSE(plain["wind"].contains("uncertainty"));

  const Scenario ensemble = buoyplan::api::parse_scenario(
      scenario_with(uncertain_wind({{"samples", {{4, -1}, {2.5, 0.5}}}})));
  CHECK(buoyplan::api::plan_to_json(certain, ensemble)["wind"]["uncertainty"] ==
        Json::parse(R"({"samples": [[4, -1], [2.5, 0.5]], "gust_std_mps": 0, "gust_time_s": 5})"));
}
