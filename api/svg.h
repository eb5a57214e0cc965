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

// Throws InvalidInput when the plan document has the wrong shape.
std::string render_svg(const nlohmann::json& plan);

}  // namespace buoyplan::api
