// A plan as a KML 2.2 document (Google Earth): the flight path as one LineString per leg,
// relativeToGround at the plan's altitude H (a lap drawn once, its name giving how often it
// is flown), the buoys as Placemarks with their data, and the plan's status, energy and
// warnings in the document's description. Positions from the plan's origin (geo_output.h);
// with the plan's start_time, each leg has a TimeSpan of its flight (all its laps, UTC).
// No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace buoyplan::api {

// Throws InvalidInput at /origin without an origin, or naming what else it lacks.
std::string render_kml(const nlohmann::json& plan);

// A fleet plan (fleet_plan.h): a Folder per aircraft, named by its uav, with its energy of
// its battery, its legs and the buoys it serves in its own colour (aircraft_colour); buoys no
// aircraft serves in a Folder of their own.
std::string render_fleet_kml(const nlohmann::json& plan);

}  // namespace buoyplan::api
