// A plan as a MAVLink plain-text mission ("QGC WPL 110": Mission Planner, MAVProxy, QGC):
// a home row (sequence 0, frame 0, at sea level), then the items of mission.h, one row
// each, fields separated by tabs. The format has no comment syntax (QGroundControl refuses
// a line that is not an item), so the waypoint report is not in the file: the service
// sends it as response headers and `buoyplan render` prints it to stderr. No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "api/mission.h"

namespace buoyplan::api {

// Throws InvalidInput at /origin without an origin, or naming what else it lacks.
std::string render_mavlink_wpl(const nlohmann::json& plan, const WaypointOptions& options,
                               WaypointReport* report = nullptr);

}  // namespace buoyplan::api
