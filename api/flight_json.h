// One flight of the flown simulator (solver/flight_sim.h) as JSON: what `buoyplan simulate`
// prints, and what its SVG (svg.h, render_flight_svg) draws. No HTTP here.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/flight_sim.h"
#include "solver/risk.h"

namespace buoyplan::api {

// wind {mean, source}, completed, energy_J, duration_s, buoys [{id, data_bits,
// collected_bits, fraction}], outcome {data_shortfall, envelope, battery, worst_fraction}
// (judge_flight's), breaches [{kind, steps, worst_excess, time_s, x, y}] and the flown
// trajectory as a plan's points {t, x, y, vx, vy, ax, ay}. `wind_source` says where the
// mean came from: "planned", "given" or "drawn".
nlohmann::json flight_to_json(const FlightResult& flight, const FlightOutcome& outcome,
                              const std::vector<Buoy>& buoys, const Vec2& mean_wind,
                              const std::string& wind_source);

}  // namespace buoyplan::api
