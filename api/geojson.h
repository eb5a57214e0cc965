// A plan as GeoJSON (RFC 7946): a FeatureCollection in WGS84 longitude/latitude, mapped back
// from the local frame at the plan's "origin" (geo.h). A LineString per leg or lap (points
// n = 0..N+1) with its kind ("flight", "entry", "lap", "transit", "loiter"), its index leg and
// laps, the plan's status, its own energy_J and duration_s, and, when the plan has a
// start_time, the UTC start_time and end_time of the leg's flight (all its laps, RFC 3339);
// a Point per buoy (kind "buoy") with id, data_bits and collected_bits. No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace buoyplan::api {

// Throws InvalidInput at "/origin" when the plan has no origin (its scenario gave positions
// in metres only), and when the plan document has the wrong shape.
std::string render_geojson(const nlohmann::json& plan);

// A fleet plan (fleet_plan.h): a Feature per aircraft, kind "flight" (a LineString of its
// whole ground track, each loiter's lap once) or "idle" (a Point where it stays, with its
// message), with uav, buoys (visiting order), energy_J, battery_J, battery_used,
// within_battery, duration_s, its plan's status and, with a start_time, its start_time and
// end_time; and a Point per buoy as above, with the uav that serves it (null: none).
std::string render_fleet_geojson(const nlohmann::json& plan);

}  // namespace buoyplan::api
