// A plan as a QGroundControl plan file (JSON; QGC's documented format: fileType "Plan",
// version 1, mission version 2, SimpleItems), the mission of mission.h for a fixed wing
// (vehicleType 1, firmwareType 0 = generic MAVLink). geoFence and rallyPoints are empty.
// QGC reads only the keys it knows: the comments (the waypoint report, the warnings, one
// line per leg, each item's time and TDMA shares) are the top-level "buoyplan" object.
// No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "api/mission.h"

namespace buoyplan::api {

// Throws InvalidInput at /origin without an origin, or naming what else it lacks.
std::string render_qgc_plan(const nlohmann::json& plan, const WaypointOptions& options,
                            WaypointReport* report = nullptr);

}  // namespace buoyplan::api
