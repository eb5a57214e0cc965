// api/: the waypoint formats (qgc-plan, mavlink-wpl) read back by a reader of their own,
// written here from the formats' documentation, not from the renderers: the mission is
// flown item by item (DO_JUMP included) and the path it flies is held against the plan.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "api/geo.h"
#include "api/geojson.h"
#include "api/mavlink_wpl.h"
#include "api/qgc_plan.h"
#include "tour_document.h"

using buoyplan::Vec2;
using buoyplan::api::GeoFrame;
using buoyplan::api::Json;
using buoyplan::api::WaypointOptions;

namespace {

constexpr double kDegreeRounding = 0.02;  // m: 1e-7 degree (written) and back
const buoyplan::api::LatLon kOrigin{54.32, 10.14};

Json load_plan(const std::string& name) {
  std::ifstream file(std::string(BUOYPLAN_SOURCE_DIR) + "/docs/results/plans/" + name);
  REQUIRE(file);
  Json plan = Json::parse(file);
  plan["origin"] = {{"lat", kOrigin.lat}, {"lon", kOrigin.lon}};
  return plan;
}

// ---------------------------------------------------------------------------------------
// The reader: an item as MAVLink's MISSION_ITEM has it, from either file.

struct Item {
  int sequence, frame, command;
  double params[7];
};

std::vector<Item> read_qgc_plan(const Json& file) {
  REQUIRE(file.at("fileType") == "Plan");
  std::vector<Item> items;
  for (const Json& j : file.at("mission").at("items")) {
    Item item{
        j.at("doJumpId").get<int>(), j.at("frame").get<int>(), j.at("command").get<int>(), {}};
    REQUIRE(j.at("params").size() == 7);
    for (int i = 0; i < 7; ++i) item.params[i] = j.at("params")[i].get<double>();
    items.push_back(item);
  }
  return items;
}

// QGC WPL 110: a header line, then rows of 12 tab-separated fields; row 0 is home.
std::vector<Item> read_wpl(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  REQUIRE(std::getline(lines, line));
  REQUIRE(line == "QGC WPL 110");
  std::vector<Item> items;
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, '\t');) fields.push_back(field);
    REQUIRE(fields.size() == 12);
    Item item{std::stoi(fields[0]), std::stoi(fields[2]), std::stoi(fields[3]), {}};
    for (int i = 0; i < 7; ++i) item.params[i] = std::stod(fields[4 + i]);
    CHECK(fields[1] == (item.sequence == 0 ? "1" : "0"));  // home is the current item
    CHECK(fields[11] == "1");                              // autocontinue
    items.push_back(item);
  }
  REQUIRE(!items.empty());
  CHECK(items.front().sequence == 0);
  items.erase(items.begin());  // home: not flown
  return items;
}

// The mission as an autopilot flies it.
struct Flight {
  std::vector<Vec2> path;                       // the waypoints in the order flown, local metres
  std::vector<double> segment_speed;            // the airspeed commanded towards path[i + 1]
  std::vector<int> jump_repeats;                // every DO_JUMP's repeat count, in the file's order
  std::vector<std::pair<Vec2, Vec2>> lap_ends;  // each DO_JUMP: where the lap starts, ends
  std::set<std::pair<double, double>> lat_lons;
};

std::size_t index_of(const std::vector<Item>& items, int sequence) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].sequence == sequence) return i;
  FAIL("DO_JUMP to an item that does not exist: ", sequence);
  return 0;
}

// The last waypoint before item i.
Vec2 waypoint_before(const std::vector<Item>& items, std::size_t i, const GeoFrame& frame) {
  while (i-- > 0)
    if (items[i].command == 16) return frame.to_local({items[i].params[4], items[i].params[5]});
  FAIL("no waypoint before item ", i);
  return Vec2::Zero();
}

Flight fly(const std::vector<Item>& items, const GeoFrame& frame, double altitude_m) {
  Flight flight;
  for (std::size_t i = 0; i < items.size(); ++i) {
    CHECK(items[i].sequence == static_cast<int>(i) + 1);  // ids in sequence
    if (items[i].command == 177) {
      flight.jump_repeats.push_back(static_cast<int>(items[i].params[1]));
      const std::size_t target = index_of(items, static_cast<int>(items[i].params[0]));
      CHECK(target < i);
      flight.lap_ends.push_back(
          {waypoint_before(items, target, frame), waypoint_before(items, i, frame)});
    }
  }
  double speed = NAN;
  std::map<std::size_t, int> jumps_done;
  for (std::size_t pc = 0; pc < items.size();) {
    const Item& item = items[pc];
    if (item.command == 16) {
      CHECK(item.frame == 3);
      CHECK(item.params[6] == altitude_m);
      flight.lat_lons.insert({item.params[4], item.params[5]});
      if (!flight.path.empty()) flight.segment_speed.push_back(speed);
      flight.path.push_back(frame.to_local({item.params[4], item.params[5]}));
      ++pc;
    } else if (item.command == 178) {
      CHECK(item.params[0] == 0);  // airspeed
      speed = item.params[1];
      ++pc;
    } else {
      REQUIRE(item.command == 177);  // the only commands written: MAVLink common 16/177/178
      if (jumps_done[pc]++ < static_cast<int>(item.params[1]))
        pc = index_of(items, static_cast<int>(item.params[0]));
      else
        ++pc;
    }
  }
  return flight;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double f =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + f * ab)).norm();
}

struct PlanPoint {
  Vec2 q;
  double airspeed;
};

// The plan's points in the order flown: each leg, a lap as often as it is flown (a tour's
// trajectory is all of its flight already).
std::vector<PlanPoint> flown_points(const Json& plan) {
  std::vector<std::pair<const Json*, int>> legs;
  if (plan.contains("entry")) legs.push_back({&plan["entry"], 1});
  legs.push_back({&plan, plan.value("laps", 1)});
  std::vector<PlanPoint> points;
  for (const auto& [leg, laps] : legs)
    for (int lap = 0; lap < laps; ++lap)
      for (const Json& p : (*leg)["trajectory"])
        points.push_back({Vec2(p["x"].get<double>(), p["y"].get<double>()),
                          std::hypot(p["vx"].get<double>(), p["vy"].get<double>())});
  return points;
}

// Every point of the plan, in order, lies within the tolerance of the segment flown then,
// at an airspeed within `speed_allowance` of the one commanded there (the step, or the
// departure reported for speed ramps); the whole path is flown.
void check_round_trip(const Json& plan, const Flight& flight, const WaypointOptions& o,
                      double speed_allowance) {
  REQUIRE(flight.path.size() >= 2);
  const std::vector<PlanPoint> points = flown_points(plan);
  std::size_t segment = 0, unmatched = 0;
  for (const PlanPoint& p : points) {
    // The nearest of the next segments that fits: waypoints a slot apart lie well within a
    // coarse tolerance of the segment before, which the first fitting one would stay on.
    bool matched = false;
    double nearest = std::numeric_limits<double>::infinity();
    const std::size_t from = segment;
    for (std::size_t k = from; k < from + 3 && k + 1 < flight.path.size(); ++k) {
      const double d = distance_to_segment(p.q, flight.path[k], flight.path[k + 1]);
      if (d <= o.tolerance_m + kDegreeRounding && d < nearest &&
          std::abs(p.airspeed - flight.segment_speed[k]) <= speed_allowance + 1e-9) {
        segment = k;
        nearest = d;
        matched = true;
      }
    }
    if (!matched) {
      const std::size_t k = std::min(segment, flight.path.size() - 2);
      MESSAGE("unmatched point ", p.q.x(), ",", p.q.y(), " airspeed ", p.airspeed, " segment ", k,
              " distance ", distance_to_segment(p.q, flight.path[k], flight.path[k + 1]),
              " commanded ", flight.segment_speed[k]);
    }
    unmatched += !matched;
  }
  CHECK(unmatched == 0);
  CHECK(segment + 2 == flight.path.size());  // the last segment was reached
}

void check_laps(const Json& plan, const Flight& flight) {
  std::vector<int> expected;
  if (plan.contains("legs")) {
    for (const Json& leg : plan["legs"])
      if (leg.value("laps", 1) > 1) expected.push_back(leg["laps"].get<int>() - 1);
  } else if (plan.value("laps", 1) > 1) {
    expected.push_back(plan["laps"].get<int>() - 1);
  }
  CHECK(flight.jump_repeats == expected);
  for (const auto& [start, end] : flight.lap_ends) CHECK((start - end).norm() < kDegreeRounding);
}

// Every waypoint lies on GeoJSON's LineStrings, within twice the tolerance: a bend is a
// slot point, a speed point lies on its segment.
void check_against_geojson(const Json& plan, const Flight& flight, const WaypointOptions& o) {
  const GeoFrame frame(kOrigin);
  std::vector<std::vector<Vec2>> lines;
  const Json g = Json::parse(buoyplan::api::render_geojson(plan));
  for (const Json& f : g["features"])
    if (f["geometry"]["type"] == "LineString") {
      std::vector<Vec2>& line = lines.emplace_back();
      for (const Json& c : f["geometry"]["coordinates"])
        line.push_back(frame.to_local({c[1].get<double>(), c[0].get<double>()}));
    }
  for (const auto& [lat, lon] : flight.lat_lons) {
    const Vec2 p = frame.to_local({lat, lon});
    double nearest = std::numeric_limits<double>::infinity();
    for (const std::vector<Vec2>& line : lines)
      for (std::size_t i = 0; i + 1 < line.size(); ++i)
        nearest = std::min(nearest, distance_to_segment(p, line[i], line[i + 1]));
    CHECK(nearest <= 2 * o.tolerance_m + kDegreeRounding);
  }
}

void check_qgc_structure(const Json& file) {
  for (const char* key :
       {"fileType", "version", "groundStation", "mission", "geoFence", "rallyPoints"})
    CHECK(file.contains(key));
  CHECK(file["version"] == 1);
  const Json& m = file["mission"];
  for (const char* key : {"version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed",
                          "plannedHomePosition", "items"})
    CHECK(m.contains(key));
  CHECK(m["version"] == 2);
  CHECK(m["vehicleType"] == 1);  // MAV_TYPE_FIXED_WING
  CHECK(m["plannedHomePosition"].size() == 3);
  for (const Json& item : m["items"]) {
    CHECK(item["type"] == "SimpleItem");
    CHECK(item["autoContinue"] == true);
    if (item["command"] == 16) CHECK(item["AltitudeMode"] == 1);
  }
  CHECK(file["geoFence"]["version"] == 2);
  CHECK(file["rallyPoints"]["version"] == 2);
}

struct Exported {
  Flight qgc, wpl;
  Json qgc_file;
  buoyplan::api::WaypointReport report;
};

Exported export_both(const Json& plan, const WaypointOptions& options) {
  const GeoFrame frame(kOrigin);
  const double altitude = plan["params"]["altitude_m"].get<double>();
  Exported e;
  e.qgc_file = Json::parse(buoyplan::api::render_qgc_plan(plan, options, &e.report));
  e.qgc = fly(read_qgc_plan(e.qgc_file), frame, altitude);
  e.wpl = fly(read_wpl(buoyplan::api::render_mavlink_wpl(plan, options)), frame, altitude);
  return e;
}

void check_everything(const Json& plan, const WaypointOptions& options) {
  const Exported e = export_both(plan, options);
  check_qgc_structure(e.qgc_file);
  const double speed_allowance = std::max(options.speed_step_mps, e.report.max_speed_departure_mps);
  for (const Flight* flight : {&e.qgc, &e.wpl}) {
    check_round_trip(plan, *flight, options, speed_allowance);
    check_laps(plan, *flight);
    check_against_geojson(plan, *flight, options);
  }
  CHECK(e.qgc.path == e.wpl.path);
  CHECK(e.report.max_deviation_m <= options.tolerance_m);
  const Json& comments = e.qgc_file["buoyplan"];
  CHECK(comments["waypoints"] == e.report.waypoints);
  CHECK(comments["tolerance_m"] == options.tolerance_m);
  CHECK(comments["max_deviation_m"] == e.report.max_deviation_m);
  CHECK(comments["max_speed_departure_mps"] == e.report.max_speed_departure_mps);
}

// A straight leg at constant airspeed from a to b in n slots, in the wind: exact dynamics.
Json straight_leg(const Vec2& a, const Vec2& b, int n, double slot_s, const Vec2& wind) {
  const Vec2 ground = (b - a) / (n * slot_s), air = ground - wind;
  Json trajectory = Json::array(), schedule = Json::array();
  for (int i = 0; i <= n; ++i) {
    const Vec2 q = a + ground * (i * slot_s);
    trajectory.push_back({{"t", i * slot_s},
                          {"x", q.x()},
                          {"y", q.y()},
                          {"vx", air.x()},
                          {"vy", air.y()},
                          {"ax", 0},
                          {"ay", 0}});
    if (i < n) schedule.push_back({0.0});
  }
  return {{"kind", "transit"},
          {"laps", 1},
          {"slot_s", slot_s},
          {"trajectory", std::move(trajectory)},
          {"schedule", std::move(schedule)}};
}

// A tour: a straight transit to the wind circle's start, the circle as a 3-lap loiter, a
// straight transit away; all in the circle's wind.
Json tour_plan() {
  Json plan = load_plan("lap_circle_wind_M15.json");
  const Vec2 wind(plan["wind"]["velocity"][0].get<double>(),
                  plan["wind"]["velocity"][1].get<double>());
  const Json& first = plan["trajectory"][0];
  const Vec2 start(first["x"].get<double>(), first["y"].get<double>());
  Json loiter = {{"kind", "loiter"},
                 {"laps", 3},
                 {"slot_s", plan["slot_s"]},
                 {"trajectory", plan["trajectory"]},
                 {"schedule", plan["schedule"]}};
  plan["legs"] = {straight_leg(Vec2(-1500, -800), start, 60, 0.5, wind), std::move(loiter),
                  straight_leg(start, Vec2(1500, 900), 50, 0.5, wind)};
  plan.erase("laps");
  return buoyplan::testing::joined_tour(plan);
}

}  // namespace

TEST_CASE("mission: a cyclical lap round-trips through .plan and WPL within the tolerance") {
  for (const char* name :
       {"lap_circle_wind_M15.json", "lap_eight_wind_M15.json", "mb_spread_Q0_200M.json"}) {
    CAPTURE(name);
    check_everything(load_plan(name), WaypointOptions{});
  }
}

TEST_CASE("mission: a transit round-trips, at the default and at other tolerances") {
  for (double tolerance : {5.0, 1.0, 20.0}) {
    CAPTURE(tolerance);
    check_everything(load_plan("curve_1400M_nlp.json"), WaypointOptions{tolerance, 1.0});
  }
  check_everything(load_plan("multi_headwind10.json"), WaypointOptions{5.0, 0.5});
}

TEST_CASE("mission: a tour is its legs in order, a loiter's laps by DO_JUMP") {
  const Json plan = tour_plan();
  check_everything(plan, WaypointOptions{});
  const Exported e = export_both(plan, WaypointOptions{});
  CHECK(e.qgc.jump_repeats == std::vector<int>{2});
}

// At a coarse speed step, the waypoints are mostly bends: slot points, a few degrees of turn
// apart, so on this lap's tight circle most slot points but never more than all of them (and
// the start's again at the lap's end); a tolerance below a slot's sagitta needs them all.
TEST_CASE("mission: a lap has a waypoint per slot at most; a finer tolerance needs more") {
  const Json plan = load_plan("lap_circle_wind_M15.json");
  const int slot_points = static_cast<int>(plan["trajectory"].size());
  const int coarse = export_both(plan, WaypointOptions{5.0, 1.0}).report.waypoints;
  CHECK(coarse >= slot_points / 2);
  CHECK(coarse <= slot_points + 1);
  CHECK(export_both(plan, WaypointOptions{0.05, 1.0}).report.waypoints > coarse);
}

TEST_CASE("mission: airspeed commands follow the plan; a smaller step needs more of them") {
  const Json plan = load_plan("lap_eight_wind_M15.json");
  const auto speed_commands = [&](double step) {
    const Json file = Json::parse(buoyplan::api::render_qgc_plan(plan, WaypointOptions{5, step}));
    int n = 0;
    for (const Json& item : file["mission"]["items"]) n += item["command"] == 178;
    return n;
  };
  CHECK(speed_commands(0.25) > speed_commands(1.0));
  CHECK(speed_commands(1.0) >= 2);  // the lap body's own, and at least one change
}

// A straight transit along x that speeds up from v0 at a constant acceleration: exact
// dynamics, in calm air.
Json ramp_plan(double v0, double acceleration, int n, double slot_s) {
  Json plan = load_plan("curve_1400M_nlp.json");
  Json trajectory = Json::array(), schedule = Json::array();
  for (int i = 0; i <= n; ++i) {
    const double t = i * slot_s;
    trajectory.push_back({{"t", t},
                          {"x", v0 * t + 0.5 * acceleration * t * t},
                          {"y", 0},
                          {"vx", v0 + acceleration * t},
                          {"vy", 0},
                          {"ax", i < n ? acceleration : 0},
                          {"ay", 0}});
    if (i < n) schedule.push_back({0.0});
  }
  plan["slot_s"] = slot_s;
  plan["trajectory"] = std::move(trajectory);
  plan["schedule"] = std::move(schedule);
  return plan;
}

// 20 -> 30 m/s at 2 m/s^2 along a straight line: a speed point at every slot, all in line
// (a speed change needs no turn), each commanding the middle of its slot's airspeeds; the
// plan outpaces an autopilot's 1 m/s^2, which the warnings say.
TEST_CASE("mission: on a speed ramp the speed points lie on the straight line, one a slot") {
  const Json plan = ramp_plan(20, 2, 20, 0.5);
  const WaypointOptions options{};
  check_everything(plan, options);
  const Exported e = export_both(plan, options);
  REQUIRE(e.qgc.path.size() == 21);
  for (const Vec2& p : e.qgc.path) CHECK(std::abs(p.y()) < kDegreeRounding);
  for (std::size_t s = 0; s < e.qgc.segment_speed.size(); ++s)
    CHECK(e.qgc.segment_speed[s] == doctest::Approx(20.5 + s).epsilon(1e-9));
  CHECK(e.report.max_speed_departure_mps == doctest::Approx(0.5));
  bool warned = false;
  for (const Json& w : e.qgc_file["buoyplan"]["warnings"])
    warned |= w.get<std::string>().find("the autopilot lags") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("mission: a flight at one airspeed departs from its commanded airspeed by nothing") {
  const Exported e = export_both(ramp_plan(25, 0, 20, 0.5), WaypointOptions{});
  CHECK(e.report.max_speed_departure_mps < 1e-6);
}

TEST_CASE("mission: the shortest spacing reported is the shortest segment, under 1 m too") {
  // A ramp of 0.02 m/s a slot with a 0.01 m/s step: a speed point every 0.2 m.
  const Exported e = export_both(ramp_plan(20, 2, 200, 0.01), WaypointOptions{0.001, 0.01});
  REQUIRE(e.qgc.path.size() >= 4);
  double shortest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 2 < e.qgc.path.size(); ++i)  // every segment but the last
    shortest = std::min(shortest, (e.qgc.path[i + 1] - e.qgc.path[i]).norm());
  CAPTURE(shortest);
  CHECK(shortest < 1.0);
  CHECK(std::abs(e.report.min_spacing_m - shortest) <= 2 * kDegreeRounding);  // as written
}

TEST_CASE("mission: warnings for an unrealistic airframe are in the file, not the items") {
  Json plan = load_plan("lap_circle_wind_M15.json");
  const Json paper = Json::parse(buoyplan::api::render_qgc_plan(plan, WaypointOptions{}));
  CHECK(paper["buoyplan"]["warnings"].size() == 2);  // stall 3 m/s, limit 100 m/s
  plan["params"]["v_stall"] = 12;
  plan["params"]["v_max"] = 30;
  const Json real = Json::parse(buoyplan::api::render_qgc_plan(plan, WaypointOptions{}));
  CHECK(real["buoyplan"]["warnings"].empty());
  CHECK(paper["mission"]["items"] == real["mission"]["items"]);
}

TEST_CASE("mission: a bad option names itself; a plan without points is an input error") {
  std::string field, message;
  CHECK_FALSE(WaypointOptions{0.0, 1.0}.IsValid(&field, &message));
  CHECK(field == "tolerance_m");
  CHECK_FALSE(WaypointOptions{5.0, NAN}.IsValid(&field, &message));
  CHECK(field == "speed_step_mps");
  CHECK(WaypointOptions{}.IsValid(&field, &message));
  Json plan = load_plan("curve_1400M_nlp.json");
  plan["trajectory"] = Json::array();
  CHECK_THROWS_AS(buoyplan::api::render_qgc_plan(plan, WaypointOptions{}),
                  buoyplan::api::InvalidInput);
}

// The files' notes say which buoy the radio serves on the way to each waypoint: a lap of one
// buoy serves it all the time, the first buoy of a plan as much as any other.
TEST_CASE("mission: each waypoint's note names the buoys served on the way to it, the first too") {
  const Json plan = load_plan("lap_circle_wind_M15.json");
  const std::string first = plan.at("buoys").at(0).at("id").get<std::string>();
  const Json file = Json::parse(buoyplan::api::render_qgc_plan(plan, WaypointOptions{}));
  int serving_first = 0, with_tdma = 0;
  for (const Json& n : file.at("buoyplan").at("notes")) {
    const std::string note = n.at("note").get<std::string>();
    if (note.find("TDMA ") != std::string::npos) ++with_tdma;
    if (note.find("TDMA " + first + " ") != std::string::npos) ++serving_first;
  }
  CHECK(with_tdma > 0);
  CHECK(serving_first == with_tdma);  // one buoy: every stretch serves it
}
