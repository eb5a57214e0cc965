// The online replan's JSON (issue 25): the request body of POST /v1/jobs/{id}/replan and of
// `buoyplan replan SCENARIO PLAN STATE.json`, and its answer, a plan document of the rest.
#pragma once

#include <nlohmann/json.hpp>

#include "solver/replan.h"

namespace buoyplan::api {

// The most a replan may take: its deadline_ms is refused above this.
inline constexpr double kMaxReplanDeadlineMs = 60000;

struct ReplanInput {
  ReplanRequest request;
  double deadline_ms = 100;
};

// The body {state, wind, deadline_ms}, read against the job's scenario and plan document
// (its "origin" turns a {lat, lon} position into the frame, its "start_time" a UTC "time"
// into time_s):
//   state.position [x, y] or {lat, lon}; state.velocity [east, north] (ground); state.time_s
//   or state.time (RFC 3339); state.lap; state.collected_bits, one per buoy;
//   wind {velocity: [east, north]} | {mavlink: "WIND", direction_deg, speed} (ArduPilot: the
//   direction it comes from) | {mavlink: "WIND_COV", wind_x, wind_y, var_horiz} (PX4: north
//   and east of where it blows to; var_horiz the sum of both variances, (m/s)^2);
//   deadline_ms, default 100.
// Throws InputError naming the field's JSON pointer, as the scenario's getters do.
ReplanInput parse_replan_request(const nlohmann::json& body, const Scenario& scenario,
                                 const nlohmann::json& plan_document);

// The answer: plan_to_json of the rest against replan.rest, with the plan document's origin
// and its start_time moved on by state.time_s (the rest's t = 0 is the aircraft's now), and "replan": {from_time_s, lap, laps_left, time_scale, wind,
// deadline_ms, elapsed_ms, deadline_reached}.
nlohmann::json replan_to_json(const Replan& replan, const ReplanInput& input,
                              const nlohmann::json& plan_document);

}  // namespace buoyplan::api
