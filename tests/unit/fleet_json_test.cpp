// api/: a fleet mission read from JSON (fleet_json.cpp): every bad field in one answer, each
// at its own JSON pointer.
#include <doctest/doctest.h>

#include "input_errors.h"

#include <set>
#include <string>
#include <vector>

#include "api/geo.h"
#include "api/scenario_json.h"

namespace {

using Json = nlohmann::json;
using buoyplan::testing::error_pointers;

std::set<std::string> pointer_set(const Json& scenario) {
  const std::vector<std::string> pointers = error_pointers(scenario);
  return {pointers.begin(), pointers.end()};
}

Json fleet_with(const Json& mission) {
  Json scenario = {{"origin", {{"lat", 54.5}, {"lon", 10.4}}},
                   {"buoys", {{{"id", "w1"}, {"position", {-1500, 300}}, {"data_bits", 5e7}}}},
                   {"mission", mission}};
  scenario["mission"]["type"] = "fleet";
  return scenario;
}

}  // namespace

TEST_CASE("every bad field of a fleet mission is named, in one answer") {
  const Json scenario = fleet_with(Json::parse(R"({
    "objective": "fastest", "loiter_bits": 0, "uavs": [
      {"id": "alpha", "start": [-300, 0], "battery_J": 40000},
      {"id": "alpha", "start": "here", "end": [1], "battery_J": 0, "params": {"v_max": -3}},
      {"start": [0, 0]},
      {"id": "d", "battery_J": -1}]})"));
  CHECK(pointer_set(scenario) == std::set<std::string>{
                                     "/mission/objective",
                                     "/mission/loiter_bits",
                                     "/mission/uavs/1/id",  // a second alpha
                                     "/mission/uavs/1/start",
                                     "/mission/uavs/1/end",
                                     "/mission/uavs/1/battery_J",
                                     "/mission/uavs/1/params/v_max",
                                     "/mission/uavs/2/id",
                                     "/mission/uavs/2/battery_J",  // missing
                                     "/mission/uavs/3/start",
                                     "/mission/uavs/3/battery_J",
                                 });
}

TEST_CASE("a fleet's uavs must be a non-empty array") {
  CHECK(pointer_set(fleet_with(Json::object())) == std::set<std::string>{"/mission/uavs"});
  CHECK(pointer_set(fleet_with({{"uavs", Json::array()}})) ==
        std::set<std::string>{"/mission/uavs"});
  CHECK(pointer_set(fleet_with({{"uavs", {{"id", "a"}}}})) ==
        std::set<std::string>{"/mission/uavs"});
}

TEST_CASE("a parameter an aircraft inherits is named once, where the scenario gives it") {
  Json scenario = fleet_with(Json::parse(R"({"uavs": [
      {"id": "a", "start": [0, 0], "battery_J": 40000},
      {"id": "b", "start": [0, 0], "battery_J": 40000, "params": {"v_stall": 500}}]})"));
  scenario["params"] = {{"v_max", -3}};
  CHECK(pointer_set(scenario) ==
        std::set<std::string>{"/params/v_max", "/mission/uavs/1/params/v_stall"});
}

TEST_CASE("a fleet's launch and recovery points may be {lat, lon} with an origin") {
  const Json scenario = fleet_with(Json::parse(R"({"uavs": [
      {"id": "a", "start": {"lat": 54.5, "lon": 10.41}, "end": {"lat": 54.501, "lon": 10.4},
       "battery_J": 40000}]})"));
  const buoyplan::Scenario s = buoyplan::api::parse_scenario(scenario);
  const buoyplan::api::GeoFrame frame({54.5, 10.4});
  const auto& uav = std::get<buoyplan::FleetMission>(s.mission).uavs.at(0);
  CHECK((uav.start - frame.to_local({54.5, 10.41})).norm() < 1e-6);
  CHECK((uav.end - frame.to_local({54.501, 10.4})).norm() < 1e-6);
}
