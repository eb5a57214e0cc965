// Typed validation errors, the resource estimate, and how the evaluations of several
// flights combine.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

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

// One check for every mission type (validate_common): a cyclical or tour scenario's bad
// uncertainty is no less bad than a transit's.
TEST_CASE("the wind's uncertainty and the risk's bound are checked for every mission type") {
  const std::vector<MissionOptions> missions = {TransitMission{Vec2(-600, 0), Vec2(600, 0)},
                                                CyclicalMission{}, TourMission{}};
  for (const MissionOptions& mission : missions) {
    CAPTURE(mission.index());
    Scenario s = testing::chain_flight(1e8, 0);
    s.mission = mission;
    WindUncertainty& u = s.wind_uncertainty.emplace();
    u.std_mps = Vec2(2, -0.5);
    u.gust_time_s = 0;
    u.gust_std_mps = NAN;
    BadFields errors = validate_scenario(s);
    CHECK(names(errors, {"wind", "uncertainty", "std_mps"}));
    CHECK(names(errors, {"wind", "uncertainty", "gust_time_s"}));
    CHECK(names(errors, {"wind", "uncertainty", "gust_std_mps"}));
    u = WindUncertainty{};
    u.samples = {Vec2(3, 1), Vec2(NAN, 0), Vec2(0, 100.5)};
    errors = validate_scenario(s);
    CHECK_FALSE(names(errors, {"wind", "uncertainty", "samples", "0"}));
    CHECK(names(errors, {"wind", "uncertainty", "samples", "1"}));
    CHECK(names(errors, {"wind", "uncertainty", "samples", "2"}));
    u.samples = {Vec2(3, 1), Vec2(0, 100)};  // at the bound: valid
    s.solver.risk.max_probability = 0.05;
    CHECK_FALSE(names(validate_scenario(s), {"wind", "uncertainty", "samples", "1"}));
    CHECK_FALSE(names(validate_scenario(s), {"solver", "risk", "max_probability"}));
    s.wind_uncertainty.reset();
    CHECK(names(validate_scenario(s), {"solver", "risk", "max_probability"}));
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
  CHECK(first == "a_max: must be a number in [0.5, 100] m/s^2");
}

TEST_CASE("every parameter outside its range is named with the range, alone") {
  CHECK(Parameters{}.problems().empty());  // the paper's defaults are in range
  for (const ParameterField& field : parameter_fields()) {
    CAPTURE(std::string(field.name));
    const NumberRange& range = field.range;
    REQUIRE(std::isfinite(range.low));
    REQUIRE(std::isfinite(range.high));
    const double outside[] = {range.low - 1e-9 * std::max(1.0, std::abs(range.low)),
                              range.high * (1 + 1e-9) + 1e-9, 0.0, 1e308, 5e-324, NAN};
    for (double x : outside) {
      if (range.contains(x)) continue;  // 0 is in snr_ref_db's range
      CAPTURE(x);
      Parameters p;
      p.*field.member = x;
      const BadFields errors = p.problems();
      REQUIRE(errors.size() == 1);
      CHECK(errors[0].field == FieldPath{field.name});
      CHECK(errors[0].message == "must be a number " + range.bounds());
      CHECK(errors[0].message.find(std::string(" ") + range.unit) != std::string::npos);
    }
    for (double x : {range.low, range.high}) {
      Parameters p;
      p.*field.member = x;
      if (std::string(field.name) == "v_stall") p.v_max = 350;  // v_stall 100 < v_max
      if (std::string(field.name) == "v_max") p.v_stall = 1;     // v_max 5 > v_stall
      CHECK_MESSAGE(p.problems().empty(), x);
    }
  }
}

TEST_CASE("v_stall below v_max is checked only when both are in range") {
  Parameters p;
  p.v_stall = 90;
  p.v_max = 80;
  BadFields errors = p.problems();
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].field == FieldPath{"v_stall"});
  CHECK(errors[0].message == "must be below v_max (80 m/s)");
  p.v_stall = 3;
  for (double bad_v_max : {2.0, std::nan("")}) {  // judging v_stall by it would only echo its problem
    p.v_max = bad_v_max;
    errors = p.problems();
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].field == FieldPath{"v_max"});
  }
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
    "mission": {"type": "transit", "start": [0, 0], "end": [3e7, 0]}})"));
  REQUIRE(reading.errors.size() == 2);  // the mission's own check does not wait for params
  CHECK(reading.errors[0].pointer == "/params/v_stall");
  CHECK(reading.errors[0].message == "must be below v_max (40 m/s)");
  CHECK(reading.errors[1].pointer == "/mission/end");
}

namespace {

std::map<std::string, std::string> problems_of(const char* document) {
  std::map<std::string, std::string> out;
  for (const api::InputError& e : api::read_scenario(nlohmann::json::parse(document)).errors)
    out[e.pointer] = e.message;
  return out;
}

}  // namespace

// Issue 21: the relation showed only once the ranges were fixed, and the mission's and the
// wind's checks only once everything else was.
TEST_CASE("one reading lists every problem: ranges, the relation, buoys, wind and mission") {
  const auto problems = problems_of(R"({
    "buoys": [{"position": [0, 0], "data_bits": -1}, {"position": [3e7, 0], "data_bits": 1}],
    "wind": {"speed": 5, "from_deg": 400},
    "params": {"v_stall": 90, "v_max": 80, "a_max": 1e-300, "mass_kg": 1e308,
               "altitude_m": "high"},
    "solver": {"max_iterations": 0},
    "mission": {"type": "transit", "start": [0, 0], "end": [3e7, 0]}})");
  CHECK(problems.size() == 9);
  CHECK(problems.at("/params/v_stall") == "must be below v_max (80 m/s)");
  CHECK(problems.at("/params/a_max") == "must be a number in [0.5, 100] m/s^2");
  CHECK(problems.at("/params/mass_kg") == "must be a number in [0.1, 1e+06] kg");
  CHECK(problems.at("/params/altitude_m") == "must be a number in [1, 20000] m");
  CHECK(problems.at("/wind/from_deg") == "must be a number in [0, 360] degrees");
  for (const char* pointer : {"/buoys/0/data_bits", "/buoys/1/position",
                              "/solver/max_iterations", "/mission/end"})
    CHECK_MESSAGE(problems.count(pointer) == 1, pointer);
}

TEST_CASE("a check that relates a bad field is left out, not judged by its default") {
  // v_max 1e308 is bad: by the default v_max (100) v_stall 100 and a 150 m/s wind would both
  // be told to be below it.
  for (const char* v_max : {"1e308", "\"fast\""}) {
    CAPTURE(v_max);
    const auto problems = problems_of((R"({
      "buoys": [{"position": [0, 0], "data_bits": 1e8}],
      "wind": {"velocity": [150, 0]},
      "params": {"v_stall": 100, "v_max": )" + std::string(v_max) + R"(},
      "mission": {"type": "transit", "start": [0, 0], "end": [100, 0]}})").c_str());
    REQUIRE(problems.size() == 1);
    CHECK(problems.at("/params/v_max") == "must be a number in [5, 350] m/s");
  }
  // A mission whose start is bad stays at the default start: end != start says nothing.
  const auto mission = problems_of(R"({
    "buoys": [{"position": [0, 0], "data_bits": 1e8}],
    "mission": {"type": "transit", "start": "here", "end": [0, 0]}})");
  REQUIRE(mission.size() == 1);
  CHECK(mission.count("/mission/start") == 1);
}

TEST_CASE("a wind direction outside [0, 360] is refused; 360 is north, as 0 is") {
  const auto wind_from = [](const char* degrees) {
    return std::string(R"({"buoys": [{"position": [0, 0], "data_bits": 1e8}],
      "mission": {"type": "transit", "start": [0, 0], "end": [100, 0]},
      "wind": {"speed": 10, "from_deg": )") + degrees + "}}";
  };
  for (const char* bad : {"400", "-90", "360.5"}) {
    CAPTURE(bad);
    const auto problems = problems_of(wind_from(bad).c_str());
    REQUIRE(problems.size() == 1);
    CHECK(problems.count("/wind/from_deg") == 1);
  }
  const Vec2 north = api::parse_scenario(nlohmann::json::parse(wind_from("0"))).wind;
  const Vec2 also_north = api::parse_scenario(nlohmann::json::parse(wind_from("360"))).wind;
  CHECK(north.y() == doctest::Approx(-10));
  CHECK((also_north - north).norm() < 1e-9);
}

namespace {

std::size_t indent(const std::string& line) { return line.find_first_not_of(' '); }

// The number after `key: ` in openapi.yaml's schema `schema`, property `property`; NaN when
// that property has no such line.
double spec_bound(const std::string& spec, const std::string& schema, const std::string& property,
                  const std::string& key) {
  std::istringstream lines(spec);
  std::string line;
  bool in_schema = false, in_property = false;
  while (std::getline(lines, line)) {
    if (line.empty() || indent(line) == std::string::npos) continue;
    if (indent(line) <= 4) in_schema = line == "    " + schema + ":";
    if (!in_schema) continue;
    if (indent(line) <= 8) in_property = line == "        " + property + ":";
    const std::string prefix = std::string(10, ' ') + key + ": ";
    if (in_property && line.compare(0, prefix.size(), prefix) == 0)
      return std::stod(line.substr(prefix.size()));
  }
  return NAN;
}

}  // namespace

TEST_CASE("openapi.yaml's minimum and maximum of every parameter are the validator's table") {
  std::ifstream file(std::string(BUOYPLAN_SOURCE_DIR) + "/openapi.yaml");
  const std::string spec{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  for (const ParameterField& field : parameter_fields()) {
    CAPTURE(std::string(field.name));
    CHECK(!field.range.low_open);  // else the spec would say exclusiveMinimum
    CHECK(spec_bound(spec, "Parameters", field.name, "minimum") == field.range.low);
    CHECK(spec_bound(spec, "Parameters", field.name, "maximum") == field.range.high);
  }
  CHECK(spec_bound(spec, "Wind", "from_deg", "minimum") == 0);
  CHECK(spec_bound(spec, "Wind", "from_deg", "maximum") == 360);
  // battery_J is optional, so outside the table: its own rule, > 0 and no upper bound.
  CHECK(spec_bound(spec, "Parameters", "battery_J", "exclusiveMinimum") == 0);
  CHECK(std::isnan(spec_bound(spec, "Parameters", "battery_J", "maximum")));
  Parameters battery;
  battery.battery_J = 0;
  CHECK(!battery.problems().empty());
  battery.battery_J = 1e-9;
  CHECK(battery.problems().empty());
}

// Issue 24's bounds, as the spec states them, are the ones the checks keep.
TEST_CASE("openapi.yaml's bounds of wind.uncertainty and solver.risk are the validator's") {
  std::ifstream file(std::string(BUOYPLAN_SOURCE_DIR) + "/openapi.yaml");
  const std::string spec{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  const auto accepted = [](int samples) {
    RiskOptions risk;
    risk.samples = samples;
    return risk.problems().empty();
  };
  const double most_samples = spec_bound(spec, "RiskOptions", "samples", "maximum");
  CHECK(spec_bound(spec, "RiskOptions", "samples", "minimum") == 1);
  CHECK(!accepted(0));
  CHECK(accepted(1));
  CHECK(accepted(static_cast<int>(most_samples)));
  CHECK(!accepted(static_cast<int>(most_samples) + 1));
  CHECK(spec_bound(spec, "RiskOptions", "samples", "default") == RiskOptions{}.samples);
  CHECK(spec_bound(spec, "RiskOptions", "seed", "default") == RiskOptions{}.seed);
  CHECK(spec_bound(spec, "RiskOptions", "seed", "maximum") ==
        static_cast<double>(api::kLargestExactInteger));
  CHECK(spec_bound(spec, "WindUncertainty", "samples", "maxItems") == kMaxEnsembleMembers);
  CHECK(spec_bound(spec, "WindUncertainty", "gust_std_mps", "maximum") ==
        kLargestUncertainWindMps);
  CHECK(spec_bound(spec, "WindUncertainty", "gust_std_mps", "default") ==
        WindUncertainty{}.gust_std_mps);
  CHECK(spec_bound(spec, "WindUncertainty", "gust_time_s", "default") ==
        WindUncertainty{}.gust_time_s);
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
