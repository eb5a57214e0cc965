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

#include "api/geo.h"
#include "solver/model.h"

namespace buoyplan::api {

struct PlanPoint {
  double t, x, y, vx, vy, ax, ay;
  double airspeed() const;  // |(vx, vy)|
};

// One flight leg or lap: points n = 0..N+1, and per slot n = 0..N the power and the TDMA
// seconds of every buoy (power_W is empty in plans older than it).
struct PlanLeg {
  std::vector<PlanPoint> points;
  std::vector<double> power_W;
  std::vector<std::vector<double>> tau_s;  // [slot][buoy]
  std::size_t num_slots() const { return points.empty() ? 0 : points.size() - 1; }
};

struct PlanBuoy {
  std::string id;
  Vec2 position = Vec2::Zero();
  double data_bits = 0;
  double collected_bits = 0;
};

struct PlanView {
  std::string status;
  double energy_J = 0, duration_s = 0, slot_s = 0, benchmark_energy_J = 0;
  Vec2 wind = Vec2::Zero();  // velocity of the air over the sea
  // A plan carries "trajectory", "schedule" and "power_W" at its top level (one leg), or a
  // "legs" array of objects with those three fields each.
  std::vector<PlanLeg> legs;
  std::vector<PlanBuoy> buoys;       // collected_bits[k] belongs to buoys[k]
  std::optional<GeoOrigin> origin;  // the scenario's, echoed by the plan
};

PlanView read_plan_view(const nlohmann::json& plan);

}  // namespace buoyplan::api
