// A plan as a picture (SVG 1.1, no scripts, generic fonts), drawing what the paper's figures
// draw so that a person can judge a plan at a glance:
// - a title with the energy (kJ), the status, the flight time, the wind and the benchmark;
// - panel 1, the ground track at equal scale in x (east) and y (north), coloured by
//   airspeed with a colour bar; the buoys labelled; start and end marked; a wind arrow and
//   a scale bar;
// - panel 2, airspeed over time, and below it the TDMA schedule: each slot's time shared
//   among the buoys, stacked, one colour per buoy, with a legend.
// Every number drawn is the plan's own (airspeed is |(vx, vy)|). No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace buoyplan::api {

// Throws InvalidInput when the plan document has the wrong shape. A plan with a "risk"
// prints its figures beside its status: P(any) with its 95 % interval, energy p95, draws.
std::string render_svg(const nlohmann::json& plan);

// A fleet plan (fleet_plan.h): one map of every aircraft's track in its own colour
// (aircraft_colour), its launch point labelled with its id, each buoy in the colour of the
// aircraft that serves it (white: none), and one legend, a row per aircraft: its energy as a
// bar of its battery, its flight time and its buoys in visiting order. The title the fleet's
// energy and status; the subtitle the makespan, the wind and the gain over the baseline.
std::string render_fleet_svg(const nlohmann::json& plan);

// One flight of the plan (`buoyplan simulate`, flight_to_json): the flown track coloured by
// airspeed over the planned one (dashed), the flight's airspeed over time, and each buoy's
// data collected of required; the title the flown energy against the plan's, and "met" or
// "failed". Throws InvalidInput when either document has the wrong shape.
std::string render_flight_svg(const nlohmann::json& plan, const nlohmann::json& flight);

// The closed loop's episodes (`buoyplan simulate --episodes`, episodes_to_json): the shares
// of episodes with every buoy's data in, with an envelope breach and with a battery breach
// (95 % intervals as whiskers), and a histogram of the episodes' energy with its mean and p95.
std::string render_episodes_svg(const nlohmann::json& episodes);

}  // namespace buoyplan::api
