// api/: a fleet plan's outputs (fleet_plan.h, output_formats.h): one aircraft's flight in
// every format, and the whole fleet in the formats that hold one.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "api/fleet_plan.h"
#include "api/geo.h"
#include "api/output_formats.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "solver/fleet.h"
#include "solver/solve.h"

namespace {

using buoyplan::FleetMission;
using buoyplan::FleetPart;
using buoyplan::FleetResult;
using buoyplan::Plan;
using buoyplan::Scenario;
using buoyplan::Vec2;
using buoyplan::api::render_plan;
using Json = nlohmann::json;

const buoyplan::api::GeoOrigin kOrigin{54.5, 10.4};
const buoyplan::api::UtcTime kStart{1.8e9};

// Three aircraft, two buoys: alpha collects a1, bravo b1, charlie stays at [0, 500].
Scenario fleet_scenario() {
  return buoyplan::api::parse_scenario(Json::parse(R"({
    "buoys": [{"id": "a1", "position": [-800, 200], "data_bits": 3e7},
              {"id": "b1", "position": [900, -100], "data_bits": 3e7}],
    "mission": {"type": "fleet", "uavs": [
      {"id": "alpha", "start": [-300, 0], "battery_J": 40000},
      {"id": "bravo", "start": [300, 0], "battery_J": 40000},
      {"id": "charlie", "start": [0, 500], "battery_J": 40000}]}})"));
}

// A fleet plan document as a solve writes it: each aircraft's one-buoy tour solved, the
// whole evaluated aircraft by aircraft by the one evaluator.
const Json& fleet_document() {
  static const Json document = [] {
    const Scenario s = fleet_scenario();
    const FleetMission& mission = std::get<FleetMission>(s.mission);
    FleetResult result;
    for (std::size_t i = 0; i < mission.uavs.size(); ++i) {
      FleetPart part;
      part.uav = mission.uavs[i].id;
      part.battery_J = *mission.uavs[i].params.battery_J;
      std::vector<buoyplan::Buoy> buoys;
      if (i < s.buoys.size()) buoys.push_back(s.buoys[i]);
      part.tour = buoyplan::aircraft_tour(s, i, buoys);
      if (!buoys.empty()) {
        part.buoys = {buoys[0].id};
        part.plan = std::make_shared<const Plan>(buoyplan::solve(part.tour));
      }
      result.aircraft.push_back(std::move(part));
    }
    Plan plan;
    plan.evaluation = buoyplan::evaluate_fleet(s, result.aircraft);
    plan.energy_J = plan.evaluation.energy_J;
    plan.status = plan.evaluation.feasible ? buoyplan::PlanStatus::kOptimal
                                           : buoyplan::PlanStatus::kFailed;
    result.makespan_s = plan.evaluation.duration_s;
    plan.fleet = std::move(result);
    return buoyplan::api::plan_to_json(plan, s, kOrigin, kStart);
  }();
  return document;
}

// Alpha's tour plan where the fleet flies it.
Json alpha_placed() {
  Json alpha = fleet_document()["fleet"][0]["plan"];
  alpha["origin"] = fleet_document()["origin"];
  alpha["start_time"] = fleet_document()["start_time"];
  return alpha;
}

const buoyplan::api::OutputFormat& format(const char* name) {
  return *buoyplan::api::find_output_format(name);
}

std::vector<Json> features_of_kind(const Json& geojson, const std::string& kind) {
  std::vector<Json> out;
  for (const Json& f : geojson["features"])
    if (f["properties"]["kind"] == kind) out.push_back(f);
  return out;
}

// The text of the KML Folder named `name`.
std::string kml_folder(const std::string& kml, const std::string& name) {
  const std::size_t begin = kml.find("<Folder><name>" + name + "</name>");
  if (begin == std::string::npos) return "";
  return kml.substr(begin, kml.find("</Folder>", begin) - begin);
}

}  // namespace

TEST_CASE("a fleet plan is solved for these tests: every aircraft with a buoy has a tour") {
  const Json& doc = fleet_document();
  REQUIRE(doc["fleet"].size() == 3);
  CHECK(doc["fleet"][0]["plan"]["trajectory"].size() > 2);
  CHECK(doc["fleet"][1]["plan"]["trajectory"].size() > 2);
  CHECK(doc["fleet"][2]["plan"].is_null());
}

TEST_CASE("one aircraft's flight of a fleet plan renders in every format as its tour plan does") {
  const Json alpha = alpha_placed();
  for (const buoyplan::api::OutputFormat& f : buoyplan::api::output_formats()) {
    CAPTURE(f.name);
    // Its tour, at the fleet's origin and start time: what a mission format needs.
    CHECK(render_plan(f, fleet_document(), {}, std::string("alpha")).body ==
          f.render(alpha, {}).body);
  }
  CHECK(Json::parse(render_plan(format("json"), fleet_document(), {}, std::string("alpha")).body) ==
        alpha);
}

TEST_CASE("an aircraft the fleet has not is answered with the fleet's aircraft") {
  try {
    render_plan(format("qgc-plan"), fleet_document(), {}, std::string("zulu"));
    FAIL("zulu rendered");
  } catch (const buoyplan::api::AircraftChoice& e) {
    CHECK(std::string(e.what()).find("zulu") != std::string::npos);
    CHECK(e.uav_list() == "alpha, bravo, charlie");
  }
  // A plan of one aircraft has no aircraft to choose.
  CHECK_THROWS_AS(render_plan(format("svg"), alpha_placed(), {}, std::string("alpha")),
                  buoyplan::api::AircraftChoice);
}

TEST_CASE("a mission or table format of a whole fleet asks which aircraft") {
  std::set<std::string> one_aircraft;
  for (const buoyplan::api::OutputFormat& f : buoyplan::api::output_formats()) {
    if (f.render_fleet) continue;
    one_aircraft.insert(f.name);
    try {
      render_plan(f, fleet_document());
      FAIL(f.name << " rendered a whole fleet");
    } catch (const buoyplan::api::AircraftChoice& e) {
      CHECK(e.uav_list() == "alpha, bravo, charlie");
    }
  }
  CHECK(one_aircraft == std::set<std::string>{"csv", "qgc-plan", "mavlink-wpl"});
}

TEST_CASE("an aircraft with nothing to do has nothing to fly, and the error says so") {
  try {
    render_plan(format("kml"), fleet_document(), {}, std::string("charlie"));
    FAIL("charlie rendered");
  } catch (const buoyplan::api::NothingToFly& e) {
    CHECK(std::string(e.what()).find("charlie") != std::string::npos);
    CHECK(std::string(e.what()).find("nothing to collect") != std::string::npos);
  }
}

TEST_CASE("a fleet's GeoJSON has a feature per aircraft's flight with its figures") {
  const Json g = Json::parse(render_plan(format("geojson"), fleet_document()).body);
  const Json& fleet = fleet_document()["fleet"];
  const std::vector<Json> flights = features_of_kind(g, "flight");
  REQUIRE(flights.size() == 2);
  double total = 0;
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const Json& p = flights[i]["properties"];
    CHECK(p["uav"] == fleet[i]["uav"]);
    CHECK(p["energy_J"] == fleet[i]["energy_J"]);
    CHECK(p["battery_J"] == fleet[i]["battery_J"]);
    CHECK(p["buoys"] == fleet[i]["buoys"]);
    CHECK(flights[i]["geometry"]["type"] == "LineString");
    total += p["energy_J"].get<double>();
  }
  CHECK(total == doctest::Approx(fleet_document()["energy_J"].get<double>()).epsilon(1e-12));
  // It starts where the aircraft launches.
  const buoyplan::api::LatLon alpha_start = buoyplan::api::GeoFrame(kOrigin).to_geo(Vec2(-300, 0));
  // (degrees written to 1e-7, about 1 cm)
  CHECK(std::abs(flights[0]["geometry"]["coordinates"][0][0].get<double>() - alpha_start.lon) <
        1e-7);
  CHECK(flights[0]["properties"]["start_time"] == fleet_document()["start_time"]);
  // The aircraft with nothing to do is where it stays.
  const std::vector<Json> idle = features_of_kind(g, "idle");
  REQUIRE(idle.size() == 1);
  CHECK(idle[0]["properties"]["uav"] == "charlie");
  const buoyplan::api::LatLon charlie = buoyplan::api::GeoFrame(kOrigin).to_geo(Vec2(0, 500));
  CHECK(std::abs(idle[0]["geometry"]["coordinates"][1].get<double>() - charlie.lat) < 1e-7);
}

TEST_CASE("a fleet's GeoJSON has an aircraft whose tour has no trajectory where it stays") {
  Json failed = fleet_document();
  failed["fleet"][1]["plan"]["status"] = "failed";
  failed["fleet"][1]["plan"]["trajectory"] = Json::array();
  const Json g = Json::parse(render_plan(format("geojson"), failed).body);
  const std::vector<Json> idle = features_of_kind(g, "idle");
  REQUIRE(idle.size() == 2);  // bravo, then charlie
  CHECK(idle[0]["properties"]["uav"] == "bravo");
  CHECK(idle[0]["geometry"]["type"] == "Point");  // RFC 7946: no LineString of one position
  CHECK(idle[0]["properties"]["message"] == "its failed tour has nothing to fly");
}

TEST_CASE("a fleet's GeoJSON gives each buoy the aircraft that serves it") {
  const Json g = Json::parse(render_plan(format("geojson"), fleet_document()).body);
  const std::vector<Json> buoys = features_of_kind(g, "buoy");
  REQUIRE(buoys.size() == 2);
  CHECK(buoys[0]["properties"]["id"] == "a1");
  CHECK(buoys[0]["properties"]["uav"] == "alpha");
  CHECK(buoys[1]["properties"]["uav"] == "bravo");
}

TEST_CASE("a fleet's KML has a Folder per aircraft, holding its legs and its buoys") {
  const std::string kml = render_plan(format("kml"), fleet_document()).body;
  const std::string alpha = kml_folder(kml, "alpha"), bravo = kml_folder(kml, "bravo");
  CHECK(alpha.find("<name>a1</name>") != std::string::npos);
  CHECK(alpha.find("<name>b1</name>") == std::string::npos);
  CHECK(alpha.find("<LineString>") != std::string::npos);
  CHECK(bravo.find("<name>b1</name>") != std::string::npos);
  CHECK(kml_folder(kml, "charlie").find("stays at its launch point") != std::string::npos);
}

TEST_CASE("a fleet's SVG draws each aircraft and the buoys it serves in its own colour") {
  const std::string svg = render_plan(format("svg"), fleet_document()).body;
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string uav = fleet_document()["fleet"][i]["uav"];
    const std::size_t track = svg.find("<g class=\"aircraft\" data-uav=\"" + uav + "\">");
    REQUIRE(track != std::string::npos);
    const std::string colour = buoyplan::api::aircraft_colour(i);
    CHECK(svg.find("stroke=\"" + colour + "\"", track) < svg.find("</g>", track));
    const std::string buoy = i == 0 ? "a1" : "b1";
    const std::size_t mark = svg.find("<title>" + buoy + ": ");
    REQUIRE(mark != std::string::npos);
    CHECK(svg.find("fill=\"" + colour + "\"", mark) < svg.find("</g>", mark));
  }
  CHECK(buoyplan::api::aircraft_colour(0) != std::string(buoyplan::api::aircraft_colour(1)));
  // One legend: a row per aircraft, the one with nothing to do saying so.
  const std::size_t charlie = svg.find("class=\"legend-aircraft\" data-uav=\"charlie\"");
  REQUIRE(charlie != std::string::npos);
  CHECK(svg.find(fleet_document()["fleet"][2]["message"].get<std::string>(), charlie) !=
        std::string::npos);
}

TEST_CASE("a bad field of an aircraft's plan is named where it is in the fleet plan") {
  Json bad = fleet_document();
  bad["fleet"][1]["plan"]["buoys"] = "none";
  try {
    render_plan(format("svg"), bad);
    FAIL("rendered");
  } catch (const buoyplan::api::InvalidInput& e) {
    REQUIRE(!e.errors.empty());
    CHECK(e.errors[0].pointer == "/fleet/1/plan/buoys");
  }
}
