// A plan document (plan_to_json, plan_json.h) read for the renderers (geojson.h, csv.h,
// svg.h): the numbers they format, nothing computed. A null number (the plan's way of
// writing NaN or infinity) reads as NaN. A document of the wrong shape throws InvalidInput
// naming the field, e.g. /trajectory/3.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/clock_time.h"
#include "api/geo.h"
#include "solver/model.h"

namespace buoyplan::api {

struct PlanPoint {
  double t, x, y, vx, vy, ax, ay;
  double airspeed() const;  // |(vx, vy)|
};

struct PlanBuoy {
  std::string id;
  Vec2 position = Vec2::Zero();
  double data_bits = 0;
  double collected_bits = 0;
};

// One flight leg or lap: points n = 0..N+1 (t from 0 in each leg), and per slot n = 0..N
// the power and the TDMA seconds of every buoy of the plan. A leg that lists its own buoys
// (a tour's) has its schedule's columns matched to the plan's buoys by id, and 0 for the
// others. power_W and tau_s are empty when the plan gives none for the leg.
struct PlanLeg {
  std::string kind;  // a tour leg's "kind"; else "flight", "lap" or "entry"
  int laps = 1;      // flown this many times (a loiter, or a cyclical plan's lap)
  double slot_s = 0;
  double energy_J = 0;    // one flight of the leg (one of its laps); NaN when not given
  double duration_s = 0;  // likewise
  std::vector<PlanPoint> points;
  std::vector<double> power_W;
  std::vector<std::vector<double>> tau_s;  // [slot][buoy of PlanView::buoys]
  std::size_t num_slots() const { return points.empty() ? 0 : points.size() - 1; }
};

// A plan's "risk" (risk_to_json, plan_json.h) as the SVG prints it.
struct PlanRisk {
  double any = 0, any_low = 0, any_high = 0;  // probability.any and its ci95
  double energy_p95_J = 0;
  int samples = 0;
  bool out_of_sample = false;
};

struct PlanView {
  std::string status;
  double energy_J = 0;    // the whole mission
  double duration_s = 0;  // the flight; for a cyclical plan, one lap
  double benchmark_energy_J = 0;
  int laps = 0;              // a cyclical plan's laps; 0 otherwise
  Parameters params;         // the plan's "params" echo; defaults for what it lacks
  Vec2 wind = Vec2::Zero();  // velocity of the air over the sea
  // In flight order. A transit plan is one leg (its "trajectory", "schedule", "power_W");
  // a cyclical plan is its "entry" (when given) and its lap; a tour is its "legs".
  std::vector<PlanLeg> legs;
  std::vector<PlanBuoy> buoys;        // collected_bits[k] belongs to buoys[k]
  std::optional<GeoOrigin> origin;    // the scenario's, echoed by the plan
  std::optional<UtcTime> start_time;  // likewise: the UTC time of the flight's t = 0
  std::optional<PlanRisk> risk;       // a plan of a scenario with wind uncertainty

  // The flight time at which leg i is first flown: the legs before it, each flown laps
  // times (a leg without points takes no time).
  double leg_start_s(std::size_t i) const;
  // The time all its laps take (0 without points).
  double leg_flown_s(std::size_t i) const;
};

PlanView read_plan_view(const nlohmann::json& plan);

// A flight of `buoyplan simulate` (flight_to_json, flight_json.h), for its SVG.
struct FlightView {
  PlanLeg leg;  // kind "flown": the trajectory's points, no schedule; its energy and duration
  Vec2 wind = Vec2::Zero();            // the mean flown in
  std::string wind_source;             // "planned", "given", "drawn"
  std::vector<double> collected_bits;  // per buoy, as its "buoys" list them; NaN when absent
  bool failed = true;                  // any outcome (data short, envelope, battery), or none given
  std::vector<std::string> breaches;   // "below_stall 12 steps"
};

// Throws InvalidInput like read_plan_view.
FlightView read_flight_view(const nlohmann::json& flight);

}  // namespace buoyplan::api
