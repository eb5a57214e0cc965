// The exports fly what was planned (issue 24): the qgc-plan / mavlink-wpl mission, flown as
// an autopilot flies it (straight segments, corners on arcs, 1 m/s^2 to each commanded
// airspeed, laps by DO_JUMP), reproduces the plan's energy within 1 % and its bits within
// 0.5 % in the planned wind; the plan's own track within 0.1 % (issue 24's goal).
#include <doctest/doctest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/mission.h"
#include "api/mission_path.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "flight_scenarios.h"
#include "solver/flight_sim.h"

using namespace buoyplan;
using buoyplan::testing::flown;
using buoyplan::testing::solved;
using buoyplan::testing::tour;
using buoyplan::testing::transit;

namespace {

// The mission the waypoint formats write for the plan, at the default tolerance and step.
api::Mission exported(const Scenario& s, const Plan& p) {
  nlohmann::json plan = api::plan_to_json(p, s);
  plan["origin"] = {{"lat", 54.5}, {"lon", 10.4}};
  return api::plan_mission(plan, api::WaypointOptions{}, "qgc-plan");
}

double total(const std::vector<double>& bits) {
  double sum = 0;
  for (double b : bits) sum += b;
  return sum;
}

void check_flies_as_planned(const FlightResult& flight, const Evaluation& planned,
                            const std::vector<Buoy>& buoys, double energy_close,
                            double bits_close) {
  CHECK(flight.completed);
  CHECK(flight.energy_J == doctest::Approx(planned.energy_J).epsilon(energy_close));
  CHECK(total(flight.collected_bits) ==
        doctest::Approx(total(planned.collected_bits)).epsilon(bits_close));
  // No buoy short of its planned bits by more than that (a buoy the plan serves beyond its
  // data may get more).
  for (std::size_t k = 0; k < buoys.size(); ++k) {
    CAPTURE(buoys[k].id);
    CHECK(flight.collected_bits[k] >= (1 - bits_close) * planned.collected_bits[k]);
  }
}

void check_exports_fly_as_planned(const Scenario& s) {
  const Plan& p = solved(s);
  REQUIRE(p.status == PlanStatus::kOptimal);
  const Evaluation planned = evaluate_mission(s, flown(p)).total;
  const WindField wind = constant_wind(s.wind);

  const FlightResult track = fly(track_path(flown(p), s.wind), s.buoys, wind, s.params);
  check_flies_as_planned(track, planned, s.buoys, 1e-3, 1e-3);
  CHECK(track.breaches.empty());

  const api::Mission mission = exported(s, p);
  const FlightResult flight = fly(api::mission_path(mission), s.buoys, wind, s.params);
  INFO("waypoints ", mission.report.waypoints, ": energy ",
       100 * (flight.energy_J / planned.energy_J - 1), " %, bits ",
       100 * (total(flight.collected_bits) / total(planned.collected_bits) - 1), " %");
  check_flies_as_planned(flight, planned, s.buoys, 0.01, 0.005);
}

// A scenario of examples/.
Scenario example(const std::string& name) {
  return api::parse_scenario(nlohmann::json::parse(
      std::ifstream(std::string(BUOYPLAN_SOURCE_DIR) + "/examples/" + name + ".json")));
}

}  // namespace

TEST_CASE("a transit's waypoint mission flies its plan's energy and bits") {
  check_exports_fly_as_planned(transit());
}

// The 8-shape: 6 Gbit, 15 laps in a 10 m/s wind. Its turns tighten into the wind and
// widen across it, and a third of each turn glides (|P| = 0), where any departure of the
// induced power costs: each corner's one radius must follow the plan's curvature, so the
// bends are a few degrees apart (15 degrees apart: +1.5 % energy, up to 5.95 m/s^2 against
// a_max 5).
TEST_CASE("a cyclical plan's waypoint mission, laps by DO_JUMP, flies its plan's energy and bits") {
  static const Scenario s = example("cyclical_6G_wind10_M15_eight");
  check_exports_fly_as_planned(s);
}

// A transit that glides for most of its way, where any departure from the plan's airspeed
// or turn costs: its airspeed commands change at the bends, which stay at the plan's slot
// points (moved out to where two segments' lines 3 degrees apart meet, they slid metres
// along the track: +1.2 % energy).
TEST_CASE("an example transit's waypoint mission flies its plan's energy and bits") {
  static const Scenario s = example("chain_headwind_600M");
  check_exports_fly_as_planned(s);
}

TEST_CASE("a tour's waypoint mission, leg by leg, flies its plan's energy and bits") {
  check_exports_fly_as_planned(tour());
}
