// api/: geography (geo.h) and the plan's other formats (geojson.h, csv.h, svg.h).
#include <doctest/doctest.h>

#include "input_errors.h"
#include "tour_document.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "api/csv.h"
#include "api/flight_json.h"
#include "api/geo.h"
#include "api/geojson.h"
#include "api/kml.h"
#include "api/output_formats.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "api/svg.h"
#include "solver/evaluate.h"

using buoyplan::TransitMission;
using buoyplan::Vec2;
using buoyplan::api::GeoFrame;
using buoyplan::api::InvalidInput;
using buoyplan::api::Json;
using buoyplan::api::LatLon;

namespace {

// A 3-slot plan (4 points) flying east from the origin, two buoys; power and tau distinct.
Json small_plan() {
  return Json::parse(R"({
    "status": "optimal", "energy_J": 1234.5, "duration_s": 1.5, "slot_s": 0.5,
    "trajectory": [
      {"t": 0.0, "x": 0,    "y": 0, "vx": 30, "vy": 0,  "ax": 0, "ay": 0},
      {"t": 0.5, "x": 15,   "y": 0, "vx": 30, "vy": 0,  "ax": 0, "ay": 0},
      {"t": 1.0, "x": 30,   "y": 0, "vx": 30, "vy": 0,  "ax": 0, "ay": 8},
      {"t": 1.5, "x": 1000, "y": 0, "vx": 3,  "vy": 4}],
    "schedule": [[0.5, 0], [0.25, 0.25], [0, 0.5]],
    "power_W": [101, 102, 103],
    "collected_bits": [5e6, 7e6],
    "buoys": [{"id": "a<b&\"c\"", "position": [1000, 0], "data_bits": 5e6},
              {"id": "two, words", "position": [0, 0], "data_bits": 7e6}],
    "wind": {"velocity": [5, 0]},
    "origin": {"lat": 0, "lon": 0}
  })");
}

std::vector<std::string> split(const std::string& text, const std::string& separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find(separator, begin)) != std::string::npos;
       begin = end + separator.size())
    parts.push_back(text.substr(begin, end - begin));
  parts.push_back(text.substr(begin));
  return parts;
}

// "text/csv; charset=utf-8" -> "text/csv".
std::string essence_of(const std::string& media_type) {
  return media_type.substr(0, media_type.find(';'));
}

using buoyplan::testing::contains;
using buoyplan::testing::error_pointers;

// ---------------------------------------------------------------------------------------
// A small XML 1.0 well-formedness check: the prolog, elements nested and closed in order,
// attributes quoted, '<' never in text, '&' only as an entity. Returns "" or the problem.

bool valid_entity(const std::string& s, std::size_t amp) {
  for (const char* entity : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
    if (s.compare(amp, std::string(entity).size(), entity) == 0) return true;
  return false;
}

std::string check_text(const std::string& s, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    if (s[i] == '&' && !valid_entity(s, i)) return "bare & at " + std::to_string(i);
  return "";
}

// Attributes of a start tag body ("name a=\"1\" b=\"2\""): each name="value".
std::string check_attributes(const std::string& s, std::size_t begin, std::size_t end) {
  std::set<std::string> names;
  std::size_t i = s.find_first_of(" \t\n", begin);
  while (i < end) {
    i = s.find_first_not_of(" \t\n", i);
    if (i >= end) break;
    const std::size_t eq = s.find('=', i);
    if (eq >= end || s[eq + 1] != '"') return "attribute without =\" at " + std::to_string(i);
    if (!names.insert(s.substr(i, eq - i)).second)
      return "attribute " + s.substr(i, eq - i) + " twice at " + std::to_string(i);
    const std::size_t close = s.find('"', eq + 2);
    if (close >= end) return "unterminated attribute at " + std::to_string(i);
    if (std::string problem = check_text(s, eq + 2, close); !problem.empty()) return problem;
    i = close + 1;
  }
  return "";
}

std::string tag_name(const std::string& s, std::size_t begin, std::size_t end) {
  return s.substr(begin, s.find_first_of(" \t\n/>", begin) - begin).substr(0, end - begin);
}

std::string xml_problem(const std::string& s) {
  if (s.rfind("<?xml ", 0) != 0) return "no XML declaration";
  std::vector<std::string> open;
  std::size_t i = s.find("?>") + 2;
  bool seen_root = false;
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    if (std::string problem = check_text(s, i, std::min(lt, s.size())); !problem.empty())
      return problem;
    if (lt == std::string::npos) break;
    const std::size_t gt = s.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag at " + std::to_string(lt);
    if (s[lt + 1] == '/') {
      const std::string name = tag_name(s, lt + 2, gt);
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
    } else {
      const bool empty_element = s[gt - 1] == '/';
      if (open.empty() && seen_root) return "second root element";
      seen_root = true;
      if (std::string problem = check_attributes(s, lt + 1, empty_element ? gt - 1 : gt);
          !problem.empty())
        return problem;
      if (!empty_element) open.push_back(tag_name(s, lt + 1, gt));
    }
    i = gt + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> not closed";
  return seen_root ? "" : "no root element";
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Geography.

TEST_CASE("geo: a point 1000 m east of (0, 0) is at lon 0.008983, and maps back") {
  const GeoFrame frame({0.0, 0.0});
  const LatLon p = frame.to_geo(Vec2(1000, 0));
  CHECK(p.lon == doctest::Approx(0.0089832).epsilon(1e-5));
  CHECK(std::abs(p.lat) < 1e-12);
  const Vec2 q = frame.to_local(p);
  CHECK(q.x() == doctest::Approx(1000).epsilon(1e-9));
  CHECK(std::abs(q.y()) < 1e-6);
}

TEST_CASE("geo: to_geo is the exact inverse of to_local, even 100 km out") {
  const GeoFrame frame({54.3, 10.1});
  for (const Vec2& q : {Vec2(100e3, 0), Vec2(-30e3, 70e3), Vec2(0, -100e3)}) {
    const Vec2 back = frame.to_local(frame.to_geo(q));
    CHECK((back - q).norm() < 1e-3);
  }
}

TEST_CASE("geo: a scenario's lat/lon positions become metres in the frame of its origin") {
  const Json scenario = Json::parse(R"({
    "origin": {"lat": 54.0, "lon": 10.0},
    "buoys": [{"id": "east", "position": {"lat": 54.0, "lon": 10.01}, "data_bits": 1e8},
              {"id": "metres", "position": [100, -50], "data_bits": 1e8}],
    "mission": {"type": "transit", "start": {"lat": 53.995, "lon": 9.99}, "end": [600, 0]}
  })");
  const buoyplan::Scenario s = buoyplan::api::parse_scenario(scenario);
  const GeoFrame frame({54.0, 10.0});
  // On WGS84 at 54 degrees north, 0.01 degree of longitude is N cos(54) pi / 18000 = 655.8 m
  // (N = 6392.2 km, the prime vertical radius) and 0.005 degree of latitude M pi / 36000 =
  // 556.5 m (M = 6377.3 km, the meridional radius).
  CHECK(s.buoys[0].position.x() == doctest::Approx(655.8).epsilon(1e-3));
  CHECK(std::abs(s.buoys[0].position.y()) < 0.1);
  CHECK((s.buoys[0].position - frame.to_local({54.0, 10.01})).norm() < 1e-9);
  CHECK(s.buoys[1].position == Vec2(100, -50));
  CHECK((std::get<TransitMission>(s.mission).start - frame.to_local({53.995, 9.99})).norm() < 1e-9);
  CHECK(std::get<TransitMission>(s.mission).start.y() == doctest::Approx(-556.5).epsilon(1e-3));
  CHECK(std::get<TransitMission>(s.mission).end == Vec2(600, 0));
  REQUIRE(buoyplan::api::parse_origin(scenario).has_value());
  CHECK(buoyplan::api::parse_origin(scenario)->lat == 54.0);
  CHECK_FALSE(buoyplan::api::parse_origin(Json::object()).has_value());
}

TEST_CASE("geo: lat/lon errors name their pointers") {
  const Json base = Json::parse(R"({
    "buoys": [{"position": {"lat": 54.0, "lon": 10.0}, "data_bits": 1e8},
              {"position": {"lat": 91, "lon": 10, "alt": 3}, "data_bits": 1e8}],
    "mission": {"type": "transit", "start": {"lat": 54.0}, "end": [600, 0]}
  })");
  SUBCASE("without an origin, each lat/lon position says that origin is needed") {
    try {
      buoyplan::api::parse_scenario(base);
      FAIL("accepted lat/lon without an origin");
    } catch (const InvalidInput& e) {
      bool names_origin = false;
      for (const auto& error : e.errors)
        names_origin = names_origin || (error.pointer == "/buoys/0/position" &&
                                        error.message.find("origin") != std::string::npos);
      CHECK(names_origin);
    }
    const std::vector<std::string> pointers = error_pointers(base);
    CHECK(contains(pointers, "/buoys/1/position/lat"));
    CHECK(contains(pointers, "/buoys/1/position/alt"));
    CHECK(contains(pointers, "/mission/start/lon"));
  }
  SUBCASE("a bad origin is reported once, at the origin") {
    Json j = base;
    j["origin"] = {{"lat", 54}, {"lon", 200}};
    const std::vector<std::string> pointers = error_pointers(j);
    CHECK(contains(pointers, "/origin/lon"));
    CHECK_FALSE(contains(pointers, "/buoys/0/position"));
    CHECK_THROWS_AS(buoyplan::api::parse_origin(j), InvalidInput);
  }
  SUBCASE("with a good origin only the bad positions remain") {
    Json j = base;
    j["origin"] = {{"lat", 54}, {"lon", 10}};
    CHECK(error_pointers(j) == std::vector<std::string>{"/buoys/1/position/alt",
                                                        "/buoys/1/position/lat",
                                                        "/mission/start/lon"});
  }
}

TEST_CASE("geo: plan_to_json echoes the origin and writes power_W per slot") {
  buoyplan::Plan plan;
  plan.trajectory.slot_s = 0.5;
  plan.trajectory.q = {Vec2(0, 0), Vec2(15, 0)};
  plan.trajectory.v = {Vec2(30, 0), Vec2(30, 0)};
  plan.trajectory.a = {Vec2(0, 0)};
  plan.evaluation.power_W = {123.5};
  const buoyplan::Scenario scenario;
  const Json with = buoyplan::api::plan_to_json(plan, scenario, LatLon{54.5, 10.25});
  CHECK(with["origin"] == Json({{"lat", 54.5}, {"lon", 10.25}}));
  CHECK(with["power_W"] == Json::array({123.5}));
  CHECK_FALSE(buoyplan::api::plan_to_json(plan, scenario).contains("origin"));
}

// ---------------------------------------------------------------------------------------
// GeoJSON.

TEST_CASE("render: geojson is lon/lat, a LineString per leg and a Point per buoy") {
  const Json g = Json::parse(buoyplan::api::render_geojson(small_plan()));
  CHECK(g["type"] == "FeatureCollection");
  CHECK_FALSE(g.contains("properties"));  // RFC 7946: a FeatureCollection has none
  REQUIRE(g["features"].size() == 3);
  const Json& track = g["features"][0];
  CHECK(track["geometry"]["type"] == "LineString");
  CHECK(track["properties"]["energy_J"] == 1234.5);
  CHECK(track["properties"]["status"] == "optimal");
  const Json& last = track["geometry"]["coordinates"][3];
  CHECK(last[0].get<double>() == doctest::Approx(0.0089832).epsilon(1e-5));  // lon first
  CHECK(last[1].get<double>() == doctest::Approx(0.0));
  const Json& buoy = g["features"][1];
  CHECK(buoy["geometry"]["type"] == "Point");
  CHECK(buoy["geometry"]["coordinates"] == last);
  CHECK(buoy["properties"]["id"] == "a<b&\"c\"");
  CHECK(buoy["properties"]["data_bits"] == 5e6);
  CHECK(buoy["properties"]["collected_bits"] == 5e6);
}

TEST_CASE("render: geojson of a plan without origin is an input error at /origin") {
  Json plan = small_plan();
  plan.erase("origin");
  try {
    buoyplan::api::render_geojson(plan);
    FAIL("rendered without an origin");
  } catch (const InvalidInput& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/origin");
  }
}

TEST_CASE("render: a plan of the wrong shape is an input error naming the field") {
  Json plan = small_plan();
  plan["trajectory"] = 3;
  CHECK_THROWS_WITH_AS(buoyplan::api::render_csv(plan), doctest::Contains("/trajectory"),
                       InvalidInput);
  CHECK_THROWS_AS(buoyplan::api::render_svg(plan), InvalidInput);
}

// ---------------------------------------------------------------------------------------
// CSV.

TEST_CASE("render: csv has a header and one row per slot, RFC 4180") {
  Json metres_only = small_plan();
  metres_only.erase("origin");
  const std::string csv = buoyplan::api::render_csv(metres_only);
  REQUIRE(csv.size() > 2);
  CHECK(csv.substr(csv.size() - 2) == "\r\n");
  std::vector<std::string> lines = split(csv, "\r\n");
  lines.pop_back();  // after the last CRLF
  REQUIRE(lines.size() == 3 + 1);
  // Fields with a quote or a comma are quoted, their quotes doubled.
  CHECK(lines[0] == "t,x,y,vx,vy,speed,ax,ay,power_W,\"tau_a<b&\"\"c\"\"\",\"tau_two, words\"");
  CHECK(lines[2] == "0.5,15,0,30,0,30,0,0,102,0.25,0.25");
  CHECK(split(lines[3], ",")[8] == "103");
}

TEST_CASE("render: csv of a plan with an origin ends each row with GeoJSON's lat, lon") {
  const std::vector<std::string> lines = split(buoyplan::api::render_csv(small_plan()), "\r\n");
  REQUIRE(lines.size() == 3 + 2);
  CHECK(lines[0].substr(lines[0].size() - 8) == ",lat,lon");
  const Json g = Json::parse(buoyplan::api::render_geojson(small_plan()));
  for (std::size_t n = 0; n < 3; ++n) {
    const std::vector<std::string> fields = split(lines[n + 1], ",");
    const Json& lon_lat = g["features"][0]["geometry"]["coordinates"][n];
    CHECK(std::stod(fields[fields.size() - 2]) == lon_lat[1].get<double>());
    CHECK(std::stod(fields.back()) == lon_lat[0].get<double>());
  }
}

TEST_CASE("render: csv of a tour has a leg column and matches legs' buoys by id") {
  const Json plan = buoyplan::testing::joined_tour(Json::parse(R"({
    "status": "optimal", "energy_J": 10, "duration_s": 2,
    "buoys": [{"id": "near", "position": [0, 0], "data_bits": 1},
              {"id": "far", "position": [9, 0], "data_bits": 1}],
    "collected_bits": [1, 1],
    "legs": [
      {"kind": "transit", "slot_s": 0.5, "buoys": [{"id": "far"}], "schedule": [[0.3]],
       "power_W": [99], "trajectory": [{"t": 0, "x": 0, "y": 0, "vx": 1, "vy": 0},
                                       {"t": 0.5, "x": 1, "y": 0, "vx": 1, "vy": 0}]},
      {"kind": "loiter", "laps": 3, "slot_s": 0.5, "schedule": [[0.1, 0.2]],
       "energy_J": 7, "duration_s": 0.5,
       "trajectory": [{"t": 0, "x": 1, "y": 0, "vx": 1, "vy": 0},
                      {"t": 0.5, "x": 2, "y": 0, "vx": 1, "vy": 0}]}]
  })"));
  const std::vector<std::string> lines = split(buoyplan::api::render_csv(plan), "\r\n");
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "leg,kind,t,x,y,vx,vy,speed,ax,ay,power_W,tau_near,tau_far");
  CHECK(lines[1] == "0,transit,0,0,0,1,0,1,,,99,0,0.3");
  CHECK(lines[2] == "1,loiter,0,1,0,1,0,1,,,,0.1,0.2");
  Json with_origin = plan;
  with_origin["origin"] = {{"lat", 1}, {"lon", 2}};
  const Json g = Json::parse(buoyplan::api::render_geojson(with_origin));
  CHECK(g["features"][1]["properties"]["kind"] == "loiter");
  CHECK(g["features"][1]["properties"]["laps"] == 3);
  // Each leg's own figures, all its laps together, not the plan's.
  CHECK(g["features"][1]["properties"]["energy_J"] == 21.0);
  CHECK(g["features"][1]["properties"]["duration_s"] == 1.5);
  CHECK(g["features"][1]["properties"]["lap_energy_J"] == 7.0);
  CHECK(g["features"][0]["properties"]["energy_J"].is_null());
}

// ---------------------------------------------------------------------------------------
// SVG.

TEST_CASE("render: the xml check finds what it is there to find") {
  CHECK(xml_problem("<?xml version=\"1.0\"?>\n<svg><g></g></svg>\n").empty());
  CHECK_FALSE(xml_problem("<?xml version=\"1.0\"?><svg><g></svg>").empty());
  CHECK_FALSE(xml_problem("<?xml version=\"1.0\"?><svg><text>a<b</text></svg>").empty());
  CHECK_FALSE(xml_problem("<?xml version=\"1.0\"?><svg><text>a & b</text></svg>").empty());
  CHECK_FALSE(xml_problem("<?xml version=\"1.0\"?><svg x=1/>").empty());
  CHECK_FALSE(xml_problem("<?xml version=\"1.0\"?><svg/><svg/>").empty());
  CHECK_FALSE(
      xml_problem("<?xml version=\"1.0\"?><svg><text fill=\"a\" fill=\"b\"/></svg>").empty());
}

TEST_CASE("render: svg is well-formed SVG 1.1 with both panels and escaped ids") {
  const std::string svg = buoyplan::api::render_svg(small_plan());
  CHECK(xml_problem(svg) == "");
  CHECK(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"") != std::string::npos);
  CHECK(svg.find("viewBox=\"0 0 1200 ") != std::string::npos);
  CHECK(svg.find("<script") == std::string::npos);
  CHECK(svg.find("a&lt;b&amp;&quot;c&quot;") != std::string::npos);
  CHECK(svg.find("Energy 1.23 kJ") != std::string::npos);
  CHECK(svg.find("airspeed-gradient") != std::string::npos);
  CHECK(svg.find("TDMA schedule") != std::string::npos);
}

TEST_CASE("render: svg of an empty or partial plan is still well-formed") {
  Json plan = small_plan();
  plan["trajectory"] = Json::array();
  plan["schedule"] = Json::array();
  plan["energy_J"] = nullptr;
  CHECK(xml_problem(buoyplan::api::render_svg(plan)) == "");
}

// What the SVG tests read back of a picture: numbers of attributes, points of polylines.
double attribute(const std::string& svg, std::size_t from, const std::string& name) {
  const std::size_t at = svg.find(" " + name + "=\"", from);
  REQUIRE(at != std::string::npos);
  return std::stod(svg.substr(at + name.size() + 3));
}

std::vector<std::pair<double, double>> points_of(const std::string& svg, std::size_t element) {
  std::vector<std::pair<double, double>> points;
  const std::size_t begin = svg.find("points=\"", element) + 8, end = svg.find('"', begin);
  for (const std::string& pair : split(svg.substr(begin, end - begin), " ")) {
    const std::size_t comma = pair.find(',');
    if (comma != std::string::npos)
      points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A tour: a transit to the far buoy, 3 laps of a 60 m circle around it, a transit on.
Json tour_plan() {
  Json transit_in = Json::array(), loiter = Json::array(), transit_out = Json::array();
  for (int n = 0; n <= 20; ++n)
    transit_in.push_back({{"t", n * 5.0}, {"x", n * 125.0}, {"y", -60}, {"vx", 25}, {"vy", 0}});
  for (int n = 0; n <= 30; ++n) {
    const double phase = 2 * M_PI * n / 30 - M_PI / 2;
    loiter.push_back({{"t", n * 0.5},
                      {"x", 2500 + 60 * std::cos(phase)},
                      {"y", 60 * std::sin(phase)},
                      {"vx", -25 * std::sin(phase)},
                      {"vy", 25 * std::cos(phase)}});
  }
  for (int n = 0; n <= 12; ++n)
    transit_out.push_back(
        {{"t", n * 5.0}, {"x", 2500 + n * 125.0}, {"y", -60}, {"vx", 25}, {"vy", 0}});
  const auto leg = [](const char* kind, int laps, double slot_s, const Json& trajectory) {
    Json schedule = Json::array();
    for (std::size_t n = 0; n + 1 < trajectory.size(); ++n) schedule.push_back({0.1});
    return Json{{"kind", kind},         {"laps", laps},
                {"slot_s", slot_s},     {"trajectory", trajectory},
                {"schedule", schedule}, {"buoys", {{{"id", "far"}}}}};
  };
  Json plan = Json::parse(R"({
    "status": "optimal", "energy_J": 49000, "duration_s": 205, "buoys": [{"id": "far", "position": [2500, 0], "data_bits": 2e9}],
    "collected_bits": [2e9], "wind": {"velocity": [0, -5]}
  })");
  plan["legs"] = {leg("transit", 1, 5, transit_in), leg("loiter", 3, 0.5, loiter),
                  leg("transit", 1, 5, transit_out)};
  return buoyplan::testing::joined_tour(plan);
}

TEST_CASE("render: svg's wind box is above the map, its words clear of its arrow") {
  Json plan = small_plan();
  plan["wind"]["velocity"] = {0, -5};  // blowing south: the arrow points down at the words
  const std::string svg = buoyplan::api::render_svg(plan);
  const std::size_t wind = svg.find("<g id=\"wind\">");
  REQUIRE(wind != std::string::npos);
  const std::size_t map = svg.find("<clipPath id=\"map-clip\">");
  CHECK(attribute(svg, wind, "y") + attribute(svg, wind, "height") <= attribute(svg, map, "y"));
  double arrow_bottom = 0;
  for (const auto& [x, y] : points_of(svg, svg.find("<polygon", wind)))
    arrow_bottom = std::max(arrow_bottom, y);
  const double words_top = attribute(svg, svg.find("<text", wind), "y") - 9;  // 12 px caps
  CHECK(words_top - arrow_bottom >= 8);
}

TEST_CASE("render: svg's wind arrowhead is 12 px wide, square across its shaft, at its tip") {
  Json plan = small_plan();
  plan["wind"]["velocity"] = {3, 4};  // oblique, so that no term of either corner vanishes
  const std::string svg = buoyplan::api::render_svg(plan);
  const auto head = points_of(svg, svg.find("<polygon", svg.find("<g id=\"wind\">")));
  REQUIRE(head.size() == 3);
  const auto [tip_x, tip_y] = head[0];
  const double ux = 0.6, uy = -0.8;  // the wind's direction on screen, y pointing down
  CHECK((head[1].first + head[2].first) / 2 == doctest::Approx(tip_x - 12 * ux).epsilon(1e-3));
  CHECK((head[1].second + head[2].second) / 2 == doctest::Approx(tip_y - 12 * uy).epsilon(1e-3));
  CHECK(std::hypot(head[1].first - head[2].first, head[1].second - head[2].second) ==
        doctest::Approx(12).epsilon(1e-2));
}

TEST_CASE("render: svg's vertical axis titles stand left of their panels, top to bottom") {
  const std::string svg = buoyplan::api::render_svg(small_plan());
  std::vector<std::pair<double, double>> at;  // translate(x,y) of each title
  for (const char* title : {">y north (m)<", ">airspeed (m/s)<", ">share of slot<"}) {
    CAPTURE(title);
    const std::size_t end = svg.rfind(title);  // the map's colour bar has one first
    REQUIRE(end != std::string::npos);
    const std::size_t open = svg.find("translate(", svg.rfind("<text", end)) + 10;
    const std::size_t comma = svg.find(',', open);
    at.emplace_back(std::stod(svg.substr(open, comma - open)), std::stod(svg.substr(comma + 1)));
  }
  for (const auto& [x, y] : at) CHECK(x == doctest::Approx(at[0].first));
  CHECK(at[0].first < 100);
  CHECK(at[0].second < at[1].second);
  CHECK(at[1].second < at[2].second);
}

// A track segment's colour is the colour bar's at its airspeed: on the bar's path from one
// stop to the next, not on a chord that skips a stop.
TEST_CASE("render: svg colours each track segment between two neighbouring colour-bar stops") {
  const std::string svg = buoyplan::api::render_svg(small_plan());
  using Rgb = std::array<double, 3>;
  const auto rgb = [&](std::size_t at) {
    return Rgb{double(std::stoi(svg.substr(at + 1, 2), nullptr, 16)),
               double(std::stoi(svg.substr(at + 3, 2), nullptr, 16)),
               double(std::stoi(svg.substr(at + 5, 2), nullptr, 16))};
  };
  std::vector<Rgb> stops;
  for (std::size_t at = svg.find("stop-color=\""); at != std::string::npos;
       at = svg.find("stop-color=\"", at + 1))
    stops.push_back(rgb(at + 12));
  REQUIRE(stops.size() == 9);
  const auto off_the_bar = [&](const Rgb& c) {  // RGB distance to the nearest bar segment
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
      Rgb d{}, e{};
      double dd = 0, de = 0;
      for (int j = 0; j < 3; ++j) d[j] = stops[i + 1][j] - stops[i][j], e[j] = c[j] - stops[i][j];
      for (int j = 0; j < 3; ++j) dd += d[j] * d[j], de += d[j] * e[j];
      const double w = std::clamp(de / dd, 0.0, 1.0);
      double off = 0;
      for (int j = 0; j < 3; ++j) off += std::pow(e[j] - w * d[j], 2);
      best = std::min(best, std::sqrt(off));
    }
    return best;
  };
  int segments = 0;
  const std::string track = "\" stroke-width=\"3.5\"";
  for (std::size_t at = svg.find(track); at != std::string::npos; at = svg.find(track, at + 1)) {
    ++segments;
    CHECK(off_the_bar(rgb(at - 7)) < 1.5);  // hex rounds each channel by up to 0.5
  }
  CHECK(segments == 3);
}

// Labels sit 19 px below an axis (and 8 px left of one): a longer mark would cross them.
TEST_CASE("render: svg's tick marks are short, clear of their labels") {
  const std::string svg = buoyplan::api::render_svg(small_plan());
  int ticks = 0;
  for (std::size_t at = svg.find("<line "); at != std::string::npos; at = svg.find("<line ", at + 1)) {
    const std::size_t end = svg.find("/>", at);
    if (svg.substr(at, end - at).find("stroke=\"#222222\"") == std::string::npos) continue;
    const double dx = attribute(svg, at, "x2") - attribute(svg, at, "x1");
    const double dy = attribute(svg, at, "y2") - attribute(svg, at, "y1");
    ++ticks;
    CHECK(std::hypot(dx, dy) <= 5);
  }
  CHECK(ticks > 10);
}

// The band's height is the slot's share in per cent: tau / slot_s, not any scaling of it.
TEST_CASE("render: svg's schedule band of a buoy is its share of each slot on the % axis") {
  // small_plan gives the first buoy 0.5, 0.25 and 0 s of its 0.5 s slots: 100, 50 and 0 %.
  const std::string svg = buoyplan::api::render_svg(small_plan());
  const std::size_t panel = svg.find("TDMA schedule");
  REQUIRE(panel != std::string::npos);
  const auto level = [&](const std::string& label) {  // a tick label sits 4 px below its line
    const std::size_t at = svg.find(">" + label + "<", panel);
    REQUIRE(at != std::string::npos);
    return attribute(svg, svg.rfind("<text", at), "y") - 4;
  };
  const double full = level("100 %"), empty = level("0 %");
  const auto band = points_of(svg, svg.find("<polygon", panel));
  REQUIRE(band.size() == 12);  // the top, two points a slot, then the bottom back
  CHECK(band[0].second == doctest::Approx(full).epsilon(1e-3));
  CHECK(band[2].second == doctest::Approx((full + empty) / 2).epsilon(1e-3));
  CHECK(band[4].second == doctest::Approx(empty).epsilon(1e-3));
}

TEST_CASE("render: svg's legend gives a cyclical plan's bits with their unit, per lap and all") {
  Json plan = small_plan();
  plan["laps"] = 15;
  const std::string svg = buoyplan::api::render_svg(plan);
  CHECK(svg.find("5 Mbit per lap \u00d7 15 laps = 75 Mbit, of 5 Mbit") != std::string::npos);
  CHECK(svg.find("time (s), one lap") != std::string::npos);
}

TEST_CASE("render: svg of a tour runs its time axis over every lap, to the flight's end") {
  const std::string svg = buoyplan::api::render_svg(tour_plan());
  // The airspeed line: the two transits once, the loiter three times.
  CHECK(count_of(svg, "stroke=\"#3b528b\"") == 5);
  // Flight: 100 s + 3 x 15 s + 60 s = 205 s, the subtitle's; the last tick is 200 s.
  CHECK(svg.find("flight 205.0 s") != std::string::npos);
  CHECK(svg.find(">200</text>") != std::string::npos);
  CHECK(svg.find("each leg shown once") == std::string::npos);
}

TEST_CASE("render: svg fits a 900 px screen, for a tour and for ten buoys") {
  Json many = small_plan();
  for (int k = 0; k < 10; ++k)
    many["buoys"].push_back({{"id", "buoy number " + std::to_string(k)},
                             {"position", {100 * k, 50}},
                             {"data_bits", 1e8}});
  for (const Json& plan : {tour_plan(), many, small_plan()}) {
    const std::string svg = buoyplan::api::render_svg(plan);
    CHECK(attribute(svg, svg.find("<svg "), "height") <= 900);
  }
}

TEST_CASE("render: svg keeps a buoy's label off a loiter circle around it") {
  const std::string svg = buoyplan::api::render_svg(tour_plan());
  // The label is the second (inked) of the halo pair "far"; its box: 13 px caps, the data
  // line 16 px below, "2000 Mbit" at 11 px about 56 px wide.
  const std::size_t ink = svg.find("fill=\"#222222\">far</text>");
  REQUIRE(ink != std::string::npos);
  const std::size_t text = svg.rfind("<text", ink);
  const double x = attribute(svg, text, "x"), y = attribute(svg, text, "y");
  const std::string anchor = svg.substr(svg.find("text-anchor=\"", text) + 13, 3);
  const double width = 56, left = anchor == "end" ? x - width : anchor == "mid" ? x - width / 2 : x;
  int inside = 0;
  std::size_t sampled = 0;
  for (std::size_t leg = svg.find("stroke-opacity=\"0.25\""); leg != std::string::npos;
       leg = svg.find("stroke-opacity=\"0.25\"", leg + 1)) {  // each leg's track, drawn
    const auto points = points_of(svg, svg.rfind("<polyline", leg));
    sampled += points.size();
    for (std::size_t n = 0; n + 1 < points.size(); ++n)
      for (int i = 0; i <= 20; ++i) {
        const double px = points[n].first + (points[n + 1].first - points[n].first) * i / 20;
        const double py = points[n].second + (points[n + 1].second - points[n].second) * i / 20;
        inside += px >= left && px <= left + width && py >= y - 12 && py <= y + 19;
      }
  }
  CHECK(sampled == 21 + 31 + 13);
  CHECK(inside == 0);
}

TEST_CASE("render: svg with an origin draws a lat/lon graticule, without one none") {
  const std::string with = buoyplan::api::render_svg(small_plan());
  CHECK(with.find("\u00b0N</text>") != std::string::npos);
  CHECK(with.find("\u00b0E</text>") != std::string::npos);
  Json plan = small_plan();
  plan.erase("origin");
  const std::string without = buoyplan::api::render_svg(plan);
  CHECK(without.find("\u00b0N</text>") == std::string::npos);
  CHECK(without.find("latitude and longitude") == std::string::npos);
}

// ---------------------------------------------------------------------------------------
// The registry of formats.

TEST_CASE("render: every format of the registry is found by name and renders the plan") {
  const auto& formats = buoyplan::api::output_formats();
  REQUIRE(!formats.empty());
  CHECK(std::string(formats.front().name) == "json");
  for (const buoyplan::api::OutputFormat& format : formats) {
    CAPTURE(format.name);
    CHECK(buoyplan::api::find_output_format(format.name) == &format);
    CHECK(std::string(format.media_type).find('/') != std::string::npos);
    CHECK(!std::string(format.extension).empty());
    CHECK(!format.render(small_plan(), {}).body.empty());
  }
  CHECK(buoyplan::api::find_output_format("GeoJSON") ==
        buoyplan::api::find_output_format("geojson"));
  CHECK(buoyplan::api::find_output_format("pdf") == nullptr);
}

TEST_CASE("render: a format that needs an origin refuses a plan without one at /origin") {
  Json plan = small_plan();
  plan.erase("origin");
  for (const buoyplan::api::OutputFormat& format : buoyplan::api::output_formats()) {
    CAPTURE(format.name);
    if (!format.needs_origin) {
      CHECK_NOTHROW(format.render(plan, {}));
      continue;
    }
    try {
      format.render(plan, {});
      FAIL("rendered without an origin");
    } catch (const InvalidInput& e) {
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].pointer == "/origin");
    }
  }
}

// Issue 21 item 4: small_fixed_wing in 10 m/s wind ends failed without a trajectory; its
// plan said energy_J 0.0, its GeoJSON was a LineString of no positions (RFC 7946 3.1.4
// forbids it) and its KML "nan Mbit planned" and "flown 15 times".
TEST_CASE("render: a failed plan without a trajectory has null figures and no format but json") {
  buoyplan::Scenario scenario;
  scenario.buoys = {{"b1", Vec2::Zero(), 6e9}};
  scenario.mission = buoyplan::CyclicalMission{15};
  buoyplan::Plan failed;
  failed.status = buoyplan::PlanStatus::kFailed;
  failed.message = "failed (not proven infeasible): no pattern lap collects the data";
  failed.cyclical = buoyplan::CyclicalResult{};
  failed.cyclical->laps = 15;
  Json plan = buoyplan::api::plan_to_json(failed, scenario, buoyplan::api::GeoOrigin{54.32, 10.14});
  REQUIRE(plan["trajectory"].empty());
  for (const char* key : {"energy_J", "duration_s", "lower_bound_J"}) {
    CAPTURE(key);
    CHECK(plan[key].is_null());
    CHECK(plan["lap"][key].is_null());
  }
  CHECK_FALSE(plan.contains("slot_s"));
  for (const buoyplan::api::OutputFormat& format : buoyplan::api::output_formats()) {
    CAPTURE(format.name);
    if (&format == &buoyplan::api::output_formats().front()) {
      CHECK(Json::parse(format.render(plan, {}).body) == plan);  // the record of why
      continue;
    }
    try {
      format.render(plan, {});
      FAIL("rendered a plan with nothing to fly");
    } catch (const buoyplan::api::NothingToFly& e) {
      CHECK(std::string(e.what()) ==
            "has no points: the failed plan has nothing to fly: " + failed.message);
    }
  }
}

TEST_CASE("render: openapi.yaml offers exactly the registry's formats") {
  std::ifstream file(std::string(BUOYPLAN_SOURCE_DIR) + "/openapi.yaml");
  const std::string spec{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  std::string names;
  for (const buoyplan::api::OutputFormat& format : buoyplan::api::output_formats()) {
    names += (names.empty() ? "" : ", ") + std::string(format.name);
    const std::string media_type = essence_of(format.media_type);
    CHECK_MESSAGE(spec.find(media_type + ":") != std::string::npos, media_type);
    // One media type per operation: every format but the plan document has its own path.
    if (&format != &buoyplan::api::output_formats().front())
      CHECK_MESSAGE(spec.find("  /v1/jobs/{id}/result." + std::string(format.name) + ":\n") !=
                        std::string::npos,
                    format.name);
  }
  CHECK(spec.find("enum: [" + names + "]") != std::string::npos);
}

// ---------------------------------------------------------------------------------------
// KML.

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_CASE("render: kml is well-formed KML 2.2: a path per leg at altitude H, buoy Placemarks") {
  Json plan = small_plan();
  plan["laps"] = 4;
  plan["params"] = {{"altitude_m", 120}};
  const std::string kml = buoyplan::api::render_kml(plan);
  CHECK(xml_problem(kml) == "");
  CHECK(kml.find("<kml xmlns=\"http://www.opengis.net/kml/2.2\">") != std::string::npos);
  CHECK(occurrences(kml, "<Placemark>") == 1 + 2);
  CHECK(occurrences(kml, "<LineString>") == 1);
  CHECK(kml.find("<altitudeMode>relativeToGround</altitudeMode>") != std::string::npos);
  CHECK(kml.find("flown 4 times") != std::string::npos);
  CHECK(kml.find("<name>a&lt;b&amp;&quot;c&quot;</name>") != std::string::npos);
  CHECK(kml.find("Warning: params.v_stall 3 m/s") != std::string::npos);
  // lon,lat,alt as GeoJSON places the same points, at the plan's altitude.
  const Json g = Json::parse(buoyplan::api::render_geojson(plan));
  const Json& last = g["features"][0]["geometry"]["coordinates"][3];
  const std::string begin = "<coordinates>", end = "</coordinates>";
  const std::size_t from = kml.find(begin) + begin.size();
  const std::vector<std::string> points =
      split(kml.substr(from, kml.find(end, from) - from - 1), " ");
  REQUIRE(points.size() == 4);
  const std::vector<std::string> lon_lat_alt = split(points[3], ",");
  REQUIRE(lon_lat_alt.size() == 3);
  CHECK(std::stod(lon_lat_alt[0]) == last[0].get<double>());
  CHECK(std::stod(lon_lat_alt[1]) == last[1].get<double>());
  CHECK(lon_lat_alt[2] == "120");
}

TEST_CASE("plan json: a mission of laps totals its lap, with the lap's figures beside") {
  buoyplan::Evaluation lap;
  lap.energy_J = 100;
  lap.duration_s = 30;
  lap.lower_bound_J = 80;
  lap.collected_bits = {5e6};
  const std::vector<buoyplan::Buoy> buoys = {{"b1", buoyplan::Vec2::Zero(), 7.5e7}};
  buoyplan::MissionEvaluation verdict{buoyplan::sum_of_parts(buoys, {{lap, 15}}), lap, {}};
  const Json mission = buoyplan::api::mission_evaluation_to_json(verdict, 15);
  CHECK(mission["energy_J"] == 1500.0);
  CHECK(mission["duration_s"] == 450.0);
  CHECK(mission["lower_bound_J"] == 1200.0);
  CHECK(mission["collected_bits"] == Json::array({7.5e7}));
  CHECK(mission["laps"] == 15);
  CHECK(mission["lap"]["energy_J"] == 100.0);
  CHECK(mission["lap"]["duration_s"] == 30.0);
  CHECK_FALSE(mission.contains("entry"));
  lap.feasible = true;
  verdict.total = buoyplan::sum_of_parts({{"b1", buoyplan::Vec2::Zero(), 5e6}}, {{lap, 1}});
  CHECK(buoyplan::api::mission_evaluation_to_json(verdict, 1) ==
        buoyplan::api::evaluation_to_json(lap));
}

TEST_CASE("plan json: a trajectory with a number that is not finite is written as []") {
  buoyplan::Trajectory t;
  t.slot_s = 0.5;
  t.q = {Vec2(0, 0), Vec2(15, 0)};
  t.v = {Vec2(30, 0), Vec2(30, 0)};
  t.a = {Vec2(0, 0)};
  CHECK(buoyplan::api::trajectory_json(t).size() == 2);
  t.v[1].y() = NAN;
  CHECK(buoyplan::api::trajectory_json(t).empty());
}

// ---------------------------------------------------------------------------------------
// Issue 24: a plan's risk on its SVG, and a flown flight over its plan.

namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Json with_risk(Json plan, bool out_of_sample) {
  plan["risk"] = Json::parse(R"({
    "samples": 1000, "seed": 1,
    "probability": {"any": {"value": 0.482, "ci95": [0.451, 0.513]},
                    "data_shortfall": {"value": 0.48, "ci95": [0.449, 0.511]},
                    "envelope": {"value": 0.01, "ci95": [0.005, 0.018]}, "battery": null},
    "energy_J": {"mean": 9000, "p50": 8990, "p95": 9851, "max": 10400},
    "duration_s": {"mean": 80, "p50": 80, "p95": 84, "max": 90},
    "worst_buoy_fraction": {"p5": 0.97, "min": 0.95}})");
  plan["risk"]["out_of_sample"] = out_of_sample;
  return plan;
}

// small_plan()'s flight flown slower and off its line, short of the first buoy's data.
Json small_flight() {
  return Json::parse(R"({
    "wind": {"mean": [-2, 1], "source": "given"}, "completed": true,
    "energy_J": 1500, "duration_s": 2.0,
    "buoys": [{"id": "a", "data_bits": 5e6, "collected_bits": 4e6, "fraction": 0.8},
              {"id": "b", "data_bits": 7e6, "collected_bits": 7e6, "fraction": 1}],
    "outcome": {"data_shortfall": true, "envelope": false, "battery": false, "worst_fraction": 0.8},
    "breaches": [{"kind": "below_stall", "steps": 2, "worst_excess": 0.5, "time_s": 1, "x": 9, "y": 1}],
    "trajectory": [
      {"t": 0.0, "x": 0,   "y": 0,  "vx": 28, "vy": 0, "ax": 0, "ay": 0},
      {"t": 1.0, "x": 20,  "y": 10, "vx": 25, "vy": 0, "ax": 0, "ay": 0},
      {"t": 2.0, "x": 1000, "y": 0, "vx": 22, "vy": 0, "ax": 0, "ay": 0}]})");
}

}  // namespace

TEST_CASE("render: svg of a plan with risk prints P(any) with its interval and energy p95") {
  const std::string svg = buoyplan::api::render_svg(with_risk(small_plan(), false));
  CHECK(xml_problem(svg) == "");
  CHECK(has(svg, "P(any) 48.2 % [45.1, 51.3]"));
  CHECK(has(svg, "energy p95 9.85 kJ"));
  CHECK(has(svg, "1000 draws"));
  CHECK(has(buoyplan::api::render_svg(with_risk(small_plan(), true)), "1000 fresh draws"));
  CHECK_FALSE(has(buoyplan::api::render_svg(small_plan()), "P(any)"));
}

TEST_CASE("render: a flight's svg draws the flown track over the plan's, energy beside energy") {
  const std::string svg = buoyplan::api::render_flight_svg(small_plan(), small_flight());
  CHECK(xml_problem(svg) == "");
  CHECK(has(svg, "Flown 1.50 kJ (planned 1.23)"));
  CHECK(has(svg, ">failed<"));
  CHECK(has(svg, "(given)"));
  CHECK(has(svg, "below_stall 2 steps"));
  CHECK(has(svg, "class=\"planned\""));
  CHECK(has(svg, "airspeed-gradient"));
  // The flight's bits, not the plan's: 4 of 5 Mbit.
  CHECK(has(svg, "4 Mbit of 5 Mbit"));
  CHECK_FALSE(has(svg, "TDMA schedule"));
  Json met = small_flight();
  met["outcome"]["data_shortfall"] = false;
  CHECK(has(buoyplan::api::render_flight_svg(small_plan(), met), ">met<"));
  Json broken = small_flight();
  broken["trajectory"][1] = 3;
  CHECK_THROWS_AS(buoyplan::api::render_flight_svg(small_plan(), broken), InvalidInput);
}

namespace {

// The numbers of attribute `name` of every element of `svg` whose text holds `marker`.
std::vector<double> attribute_of(const std::string& svg, const std::string& element,
                                 const std::string& marker, const std::string& name) {
  std::vector<double> out;
  for (std::size_t at = svg.find("<" + element); at != std::string::npos;
       at = svg.find("<" + element, at + 1)) {
    const std::string tag = svg.substr(at, svg.find('>', at) - at);
    const std::size_t value = tag.find(" " + name + "=\"");
    if (tag.find(marker) == std::string::npos || value == std::string::npos) continue;
    out.push_back(std::stod(tag.substr(value + name.size() + 3)));
  }
  return out;
}

}  // namespace

TEST_CASE("render: the episodes' svg marks their mean and p95 energy on the histogram") {
  std::vector<buoyplan::Episode> episodes(50);
  std::vector<buoyplan::FlightOutcome> outcomes;
  for (int i = 0; i < 50; ++i) {
    episodes[i].draw = i;
    episodes[i].outcome.energy_J = 100e3 + 2e3 * i;  // 100 to 198 kJ
    outcomes.push_back(episodes[i].outcome);
  }
  const buoyplan::Risk summary = buoyplan::summarise_risk(outcomes, 3, true, false);
  const std::string svg = buoyplan::api::render_episodes_svg(
      buoyplan::api::episodes_to_json(buoyplan::Policy::kOnline, 3, episodes, summary));
  CHECK(svg.find("50 episodes, policy online") != std::string::npos);
  const std::vector<double> bars = attribute_of(svg, "rect", "#3b6ea8", "x");
  const std::vector<double> marks = attribute_of(svg, "line", "stroke-dasharray", "x1");
  REQUIRE(bars.size() == 30);
  REQUIRE(marks.size() == 2);  // the mean, then p95
  // 149 kJ and 196 kJ on a 100-198 kJ axis: a half and 97 % of the way along the bars.
  const double left = bars.front(), right = bars.back();
  CHECK((marks[0] - left) / (right - left) == doctest::Approx(0.5).epsilon(0.05));
  CHECK((marks[1] - left) / (right - left) == doctest::Approx(0.98).epsilon(0.05));
}

