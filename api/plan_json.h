// Solver types -> JSON: the plan document, the evaluator's verdict, progress lines.
// Every non-finite number (NaN, inf) is written as null, so the output is always valid JSON
// and readers see "unknown" rather than a number. No HTTP here.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "api/geo.h"
#include "solver/plan.h"

namespace buoyplan::api {

// The plan document: status, energy, trajectory, schedule, violations, benchmark, solver
// summary, and an echo of the scenario (buoys, wind, mission, effective params), power_W per
// slot, and the scenario's "origin" when it had one (parse_origin, geo.h): GeoJSON needs it.
// parse_trajectory / parse_schedule (scenario_json.h) read it back.
nlohmann::json plan_to_json(const Plan& plan, const Scenario& scenario,
                            const std::optional<GeoOrigin>& origin = std::nullopt);

// energy_J, collected_bits, violations (every field of Violations, worst_scaled, feasible),
// lower_bound_J, duration_s, feasible.
nlohmann::json evaluation_to_json(const Evaluation& evaluation);

// One progress line: phase, iteration, best_energy_J, elapsed_s.
nlohmann::json progress_to_json(const IterationSummary& progress);

// x as a JSON number, or null when x is NaN or infinite.
nlohmann::json number_or_null(double x);

}  // namespace buoyplan::api
