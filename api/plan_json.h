// Solver types -> JSON: the plan document, the evaluator's verdict, progress lines.
// Every non-finite number (NaN, inf) is written as null, so the output is always valid JSON
// and readers see "unknown" rather than a number. No HTTP here.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "api/clock_time.h"
#include "api/geo.h"
#include "solver/plan.h"

namespace buoyplan::api {

// The plan document: status, energy, trajectory, schedule, violations, benchmark, solver
// summary, and an echo of the scenario (buoys, wind, mission, effective params), power_W per
// slot, the scenario's "origin" when it had one (parse_origin, geo.h): GeoJSON needs it, and
// its "start_time" when it had one (parse_start_time, clock_time.h): clock times need it;
// its "risk" when it has one (risk_to_json), and the wind's uncertainty and the battery in
// its "wind" and "params" echo when the scenario gave them.
// parse_trajectory / parse_schedule (scenario_json.h) read it back.
nlohmann::json plan_to_json(const Plan& plan, const Scenario& scenario,
                            const std::optional<GeoOrigin>& origin = std::nullopt,
                            const std::optional<UtcTime>& start_time = std::nullopt);

// energy_J, collected_bits, violations (every field of Violations, worst_scaled, feasible),
// lower_bound_J, duration_s, feasible.
nlohmann::json evaluation_to_json(const Evaluation& evaluation);

// The verdict on a whole mission (evaluate_mission, solve.h): energy_J, collected_bits,
// violations, lower_bound_J, duration_s and feasible are its totals (entry + laps x the
// trajectory); with laps > 1, "laps" and "lap" (the one lap's figures) beside them; with an
// entry leg, "entry" (its own verdict). With one flight it is evaluation_to_json.
// /v1/evaluate and `buoyplan check`.
nlohmann::json mission_evaluation_to_json(const MissionEvaluation& mission, int laps);
// One lap's energy_J, collected_bits, lower_bound_J and duration_s.
nlohmann::json lap_json(const Evaluation& lap);

// A plan's risk as flown (issue 24): samples, seed, out_of_sample, probability {any,
// data_shortfall, envelope, battery (null without a battery)} each {value, ci95: [low,
// high]}, energy_J and duration_s {mean, p50, p95, max}, worst_buoy_fraction {p5, min}.
// The plan document's "risk", and /v1/evaluate's and `buoyplan check`'s.
nlohmann::json risk_to_json(const Risk& risk);

// The scenario's wind uncertainty as its input reads it (std_mps as [east, north], or
// samples), so that a plan's echo parses back the same.
nlohmann::json wind_uncertainty_json(const WindUncertainty& uncertainty);

// x / lower_bound_J - 1 for the energy x of the evaluation; null without a positive bound.
nlohmann::json gap_to_lower_bound(const Evaluation& evaluation);

// One progress line: phase, iteration, best_energy_J, elapsed_s.
nlohmann::json progress_to_json(const IterationSummary& progress);

// x as a JSON number, or null when x is NaN or infinite.
nlohmann::json number_or_null(double x);

// Pieces of the plan document, shared with each mission type's part of it (mission_json.h).
nlohmann::json vec2_json(const Vec2& v);
nlohmann::json numbers_json(const std::vector<double>& xs);
// Points n = 0..N+1 as {t, x, y, vx, vy, ax, ay}; one row of seconds per slot; the buoys.
nlohmann::json trajectory_json(const Trajectory& t);
nlohmann::json schedule_json(const Schedule& s);
nlohmann::json buoys_json(const std::vector<Buoy>& buoys);
// Parameters by the scenario's "params" names (battery_J only when known): it parses back
// the same.
nlohmann::json params_json(const Parameters& p);
// A lap pattern: pattern, loops, radius_m, center (and orientation_deg for an 8-shape).
nlohmann::json shape_json(const LapShape& shape);

}  // namespace buoyplan::api
