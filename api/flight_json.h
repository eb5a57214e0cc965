// One flight of the flown simulator (solver/flight_sim.h) as JSON: what `buoyplan simulate`
// prints, and what its SVG (svg.h, render_flight_svg) draws. No HTTP here.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/closed_loop.h"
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

// The closed loop's episodes (`buoyplan simulate --episodes`): policy, seed, episodes
// [{draw, mean_wind, replans, energy_J, duration_s, worst_fraction, data_in, envelope,
// battery, breaches (as flight_to_json's, times from the mission's start)}] and summary: risk_to_json of the episodes (probabilities with their 95 %
// intervals, spreads), with the share of episodes that brought every buoy's data in.
nlohmann::json episodes_to_json(Policy policy, std::uint64_t seed,
                                const std::vector<Episode>& episodes, const Risk& summary);

}  // namespace buoyplan::api
