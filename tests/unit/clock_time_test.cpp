// A scenario's start_time (api/clock_time.h): checked, echoed by the plan, and turned into
// clock times by the renderers (csv, geojson, kml, svg).
#include <doctest/doctest.h>

#include "input_errors.h"
#include "tour_document.h"

#include <string>
#include <vector>

#include "api/clock_time.h"
#include "api/csv.h"
#include "api/geojson.h"
#include "api/kml.h"
#include "api/plan_json.h"
#include "api/svg.h"

using buoyplan::api::Json;
using buoyplan::api::UtcTime;
using buoyplan::testing::contains;
using buoyplan::testing::error_pointers;

namespace {

std::optional<UtcTime> read(const Json& value) {
  buoyplan::api::JsonReader r;
  const Json document = {{"start_time", value}};
  const auto t = buoyplan::api::read_utc_time(
      r, buoyplan::api::member({&document, buoyplan::api::Pointer()}, "start_time"));
  CHECK(r.ok() == t.has_value());
  return t;
}

Json transit_scenario() {
  return Json::parse(R"({
    "buoys": [{"id": "b1", "position": [0, 0], "data_bits": 1e8}],
    "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}
  })");
}

// A transit leg of 10 s (2 slots), a loiter of 4 s flown 3 times, a last leg of 10 s; each
// slot `stretch` times as long.
Json tour_plan(const char* start_time, double stretch = 1) {
  const auto leg = [stretch](const char* kind, int laps, double slot, double x0) {
    const double slot_s = slot * stretch;
    Json trajectory = Json::array(), schedule = Json::array();
    for (int n = 0; n <= 2; ++n)
      trajectory.push_back(
          {{"t", n * slot_s}, {"x", x0 + 100.0 * n}, {"y", 0}, {"vx", 20}, {"vy", 0}});
    for (int n = 0; n < 2; ++n) schedule.push_back({0.1});
    return Json{{"kind", kind},         {"laps", laps},
                {"slot_s", slot_s},     {"trajectory", trajectory},
                {"schedule", schedule}, {"buoys", {{{"id", "far"}}}}};
  };
  Json plan = Json::parse(R"({
    "status": "optimal", "energy_J": 1000, "slot_s": 0, "trajectory": [],
    "schedule": [], "buoys": [{"id": "far", "position": [300, 0], "data_bits": 1e6}],
    "collected_bits": [1e6], "wind": {"velocity": [0, 0]}, "origin": {"lat": 54.5, "lon": 10.4}
  })");
  plan["legs"] = {leg("transit", 1, 5, 0), leg("loiter", 3, 2, 200), leg("transit", 1, 5, 400)};
  plan["duration_s"] = 32 * stretch;
  if (start_time) plan["start_time"] = start_time;
  return buoyplan::testing::joined_tour(plan);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find("\r\n", begin)) != std::string::npos; begin = end + 2)
    lines.push_back(text.substr(begin, end - begin));
  return lines;
}

std::string last_field(const std::string& line) { return line.substr(line.rfind(',') + 1); }

}  // namespace

TEST_CASE("start_time: RFC 3339 in UTC, a real date and time, to the millisecond") {
  CHECK(read("2026-12-21T09:30:00Z")->unix_s == 1797845400.0);
  CHECK(read("1970-01-01T00:00:00Z")->unix_s == 0.0);
  CHECK(read("1969-12-31T23:59:59Z")->unix_s == -1.0);
  CHECK(read("2024-02-29T23:59:59.25z")->unix_s == 1709251199.25);  // leap day, lower case
  for (const char* bad : {"2026-02-29T00:00:00Z", "2026-12-21T24:00:00Z", "2026-12-21T09:60:00Z",
                          "2026-12-21T09:30:60Z", "2026-13-01T00:00:00Z", "2026-12-21 09:30:00Z",
                          "2026-12-21T09:30:00", "2026-12-21T09:30:00+01:00", "09:30:00Z", ""}) {
    CAPTURE(bad);
    CHECK_FALSE(read(bad));
  }
  CHECK_FALSE(read(1797845400));
  CHECK(buoyplan::api::rfc3339({1797845400.0}) == "2026-12-21T09:30:00.000Z");
  CHECK(buoyplan::api::rfc3339({1709251199.9996}) == "2024-03-01T00:00:00.000Z");
  CHECK(buoyplan::api::rfc3339({-0.5}) == "1969-12-31T23:59:59.500Z");
  CHECK(buoyplan::api::clock_of_day({1797845400.0 + 3600 * 14 + 61.6}) == "23:31:02");
}

TEST_CASE("start_time: a bad one is named at /start_time, a good one is echoed by the plan") {
  Json scenario = transit_scenario();
  CHECK(error_pointers(scenario).empty());
  scenario["start_time"] = "2026-12-21T09:30:00Z";
  CHECK(error_pointers(scenario).empty());
  CHECK(buoyplan::api::parse_start_time(scenario)->unix_s == 1797845400.0);
  scenario["start_time"] = "21.12.2026 09:30";
  CHECK(error_pointers(scenario) == std::vector<std::string>{"/start_time"});
  CHECK_THROWS_AS(buoyplan::api::parse_start_time(scenario), buoyplan::api::InvalidInput);

  const buoyplan::Plan plan;
  const buoyplan::Scenario solved;
  CHECK(buoyplan::api::plan_to_json(plan, solved, std::nullopt, UtcTime{1797845400.5})
            .at("start_time") == "2026-12-21T09:30:00.500Z");
  CHECK_FALSE(buoyplan::api::plan_to_json(plan, solved).contains("start_time"));
}

TEST_CASE("start_time: a mission that would end after year 9999 is refused at /start_time") {
  Json scenario = transit_scenario();
  scenario["start_time"] = "9999-12-31T23:59:30Z";
  CHECK(error_pointers(scenario).empty());  // its end is known only once it is planned
  scenario["mission"]["duration_s"] = 29;
  CHECK(error_pointers(scenario).empty());  // ends 23:59:59, the last second RFC 3339 writes
  scenario["mission"]["duration_s"] = 30;
  CHECK(error_pointers(scenario) == std::vector<std::string>{"/start_time"});

  // The plan of 32 s: every format with clock times checks its end.
  using Render = std::string (*)(const Json&);
  for (const Render render :
       {Render{buoyplan::api::render_csv}, Render{buoyplan::api::render_geojson},
        Render{buoyplan::api::render_kml}, Render{buoyplan::api::render_svg}}) {
    CHECK_NOTHROW(render(tour_plan("9999-12-31T23:59:27Z")));  // ends 23:59:59
    try {
      render(tour_plan("9999-12-31T23:59:28Z"));
      FAIL("a plan ending in the year 10000 was rendered");
    } catch (const buoyplan::api::InvalidInput& e) {
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].pointer == "/start_time");
      CHECK(e.errors[0].message.find("10000-01-01T00:00:00.000Z") != std::string::npos);
    }
  }
}

TEST_CASE("start_time: csv's time_utc is each point's clock time, legs one after another") {
  const std::vector<std::string> lines =
      lines_of(buoyplan::api::render_csv(tour_plan("2026-12-21T09:30:00Z")));
  REQUIRE(lines.size() == 1 + 3 * 2);
  CHECK(last_field(lines[0]) == "time_utc");
  CHECK(last_field(lines[1]) == "2026-12-21T09:30:00.000Z");
  CHECK(last_field(lines[2]) == "2026-12-21T09:30:05.000Z");
  CHECK(last_field(lines[3]) == "2026-12-21T09:30:10.000Z");  // the loiter, after 10 s
  CHECK(last_field(lines[4]) == "2026-12-21T09:30:12.000Z");
  CHECK(last_field(lines[5]) == "2026-12-21T09:30:22.000Z");  // after 3 laps of 4 s
  const std::string without = buoyplan::api::render_csv(tour_plan(nullptr));
  CHECK(without.find("time_utc") == std::string::npos);
}

TEST_CASE("start_time: geojson legs and kml placemarks carry when each leg is flown") {
  const Json geojson =
      Json::parse(buoyplan::api::render_geojson(tour_plan("2026-12-21T09:30:00Z")));
  const Json& loiter = geojson["features"][1]["properties"];
  CHECK(loiter["kind"] == "loiter");
  CHECK(loiter["start_time"] == "2026-12-21T09:30:10.000Z");
  CHECK(loiter["end_time"] == "2026-12-21T09:30:22.000Z");
  CHECK_FALSE(geojson["features"][3]["properties"].contains("start_time"));  // a buoy
  CHECK_FALSE(
      Json::parse(buoyplan::api::render_geojson(tour_plan(nullptr)))["features"][1]["properties"]
          .contains("start_time"));

  const std::string kml = buoyplan::api::render_kml(tour_plan("2026-12-21T09:30:00Z"));
  CHECK(kml.find("<TimeSpan><begin>2026-12-21T09:30:10.000Z</begin>"
                 "<end>2026-12-21T09:30:22.000Z</end></TimeSpan><styleUrl>#path</styleUrl>") !=
        std::string::npos);
  CHECK(buoyplan::api::render_kml(tour_plan(nullptr)).find("TimeSpan") == std::string::npos);
}

TEST_CASE("start_time: the svg's time axis gives clock times at whole clock steps") {
  const std::string with = buoyplan::api::render_svg(tour_plan("2026-12-21T09:29:58Z"));
  CHECK(with.find("UTC time of day (2026-12-21T09:29:58.000Z at the start)") != std::string::npos);
  // 32 s of flight from 09:29:58: 5 s steps on the clock, not from the start.
  for (const char* label : {">09:30:00</text>", ">09:30:05</text>", ">09:30:25</text>"}) {
    CAPTURE(label);
    CHECK(with.find(label) != std::string::npos);
  }
  CHECK(with.find(">09:29:58</text>") == std::string::npos);
  const std::string without = buoyplan::api::render_svg(tour_plan(nullptr));
  CHECK(without.find("time (s)") != std::string::npos);
  CHECK(without.find("UTC") == std::string::npos);
}

TEST_CASE("start_time: a flight of 13 hours gets its clock ticks every 2 hours") {
  // 32 x 1500 s = 13.3 h from 09:29:58: at most about 10 steps, so 2 h, the clock's next.
  const std::string svg = buoyplan::api::render_svg(tour_plan("2026-12-21T09:29:58Z", 1500));
  for (const char* label : {">10:00:00</text>", ">12:00:00</text>", ">22:00:00</text>"}) {
    CAPTURE(label);
    CHECK(svg.find(label) != std::string::npos);
  }
  CHECK(svg.find(">11:00:00</text>") == std::string::npos);
}
