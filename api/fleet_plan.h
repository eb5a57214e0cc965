// A fleet plan document (api/fleet_json.cpp: its "fleet", one entry per aircraft, each with
// its tour plan document or null) read for the output formats: one aircraft's flight picked
// out as a tour plan document of its own, or every aircraft's read at once for the formats
// that hold a fleet (geojson.h, kml.h, svg.h). No HTTP here.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/plan_view.h"

namespace buoyplan::api {

// True for a plan with a "fleet" array: a fleet mission's plan.
bool is_fleet_plan(const nlohmann::json& plan);

// The aircraft asked for is not one of the plan's: an id the fleet has not, an aircraft
// asked of a plan that is no fleet's, or none asked where the format holds one aircraft's
// flight. uavs lists the ones there are (empty when the plan is no fleet's), so that the
// caller can say how to ask (the service ?uav=ID, the CLI --uav ID).
class AircraftChoice : public std::invalid_argument {
 public:
  AircraftChoice(const std::string& message, std::vector<std::string> uavs);
  std::vector<std::string> uavs;
  std::string uav_list() const;  // "alpha, bravo"
};

// Every aircraft's id, in the fleet's order.
std::vector<std::string> fleet_uavs(const nlohmann::json& plan);

// That aircraft's tour plan document, with the fleet's origin and start_time (every aircraft
// launches at the fleet's t = 0), rendered by any format as a tour is. Throws AircraftChoice
// for an id the fleet has not (or a plan that is no fleet's), and NothingToFly (output_formats.h)
// for an aircraft with nothing to do.
nlohmann::json aircraft_plan(const nlohmann::json& plan, const std::string& uav);

// One aircraft of a fleet plan, as its entry states it.
struct FleetFlight {
  std::string uav;
  std::vector<std::string> buoys;  // in visiting order
  double battery_J = 0, energy_J = 0, duration_s = 0;
  bool within_battery = true;
  std::optional<PlanView> plan;  // its tour (with the fleet's origin); none: nothing to fly
  std::string message;           // why it has nothing to fly
  std::optional<Vec2> start;     // its launch point, from the plan's echo of the mission
};

struct FleetView {
  // The fleet document's own figures: status, energy_J (the fleet's), duration_s (the
  // makespan), wind, params, origin, start_time, and every buoy with the bits collected
  // from it by whichever aircraft serves it. It has no legs: the aircraft fly them.
  PlanView totals;
  std::string objective;
  double baseline_energy_J = 0;  // NaN when the baseline did not fit the batteries
  std::vector<FleetFlight> aircraft;

  // The index of the aircraft whose buoys hold `buoy`; npos when none serves it.
  std::size_t served_by(const std::string& buoy) const;
};

// The colour aircraft i is drawn in ("#4e79a7"), the same in every format that draws a fleet
// (Tableau 10: told apart in colour-blind vision too; repeats past ten aircraft).
const char* aircraft_colour(std::size_t i);

// Throws InvalidInput naming the field (an aircraft's plan's at /fleet/1/plan/...).
FleetView read_fleet_view(const nlohmann::json& plan);

}  // namespace buoyplan::api
