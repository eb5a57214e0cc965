// The registry of a plan's output formats: one entry per format, read by everything that
// offers formats (the CLI's `buoyplan render --format` and its --help, the service's
// GET /v1/jobs/{id}/result with ?format= and Accept, its 406 and 422 answers). Adding a
// format is one renderer in api/ and one entry in output_formats.cpp. No HTTP here.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/waypoint_options.h"

namespace buoyplan::api {

struct Rendering {
  std::string body;
  std::optional<WaypointReport> waypoints;  // formats that decimate the trajectory
};

// Why a plan has nothing to show in any format but the plan document itself: its trajectory
// has no points (a failed or cancelled solve's), so a map, a table, a drawing or a mission
// of it would be empty or false ("flown 15 times", "nan Mbit"). The message, about
// kNoFlightPointer, names the plan's status and message; nullopt when there is a flight
// (or no trajectory array at all: that plan is malformed, and the renderer says where).
inline constexpr const char* kNoFlightPointer = "/trajectory";
std::optional<std::string> nothing_to_fly(const nlohmann::json& plan);

// Thrown by every renderer of the registry but the plan document's for such a plan: a
// result that is not a flight, not bad input (the service answers 422 nothing-to-fly, the
// CLI exits 3). what() is nothing_to_fly's message.
class NothingToFly : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OutputFormat {
  const char* name;        // ?format=, --format
  const char* media_type;  // Content-Type; Accept matches its type/subtype
  const char* extension;   // of a file holding it, without the dot
  bool needs_origin;       // without the plan's "origin" the renderer throws at /origin
  // One flight: a transit, cyclical or tour plan document, or one aircraft's of a fleet
  // (aircraft_plan, fleet_plan.h). Throws InvalidInput naming the field when the plan lacks
  // what the format needs, and NothingToFly (but the plan document's) when it has no
  // trajectory. Only the waypoint formats read the options.
  Rendering (*render)(const nlohmann::json& plan, const WaypointOptions& options);
  // A fleet plan, every aircraft in one document; nullptr for a format that holds one
  // aircraft's flight (a mission to fly, a table of one trajectory).
  std::string (*render_fleet)(const nlohmann::json& plan);
};

// The plan in that format. With `uav`, that aircraft's flight of a fleet plan; without, a
// fleet plan is rendered whole by render_fleet, and any other plan by render. Throws
// AircraftChoice (fleet_plan.h) for a uav the plan has not, and for a fleet plan in a format
// without render_fleet; else as render.
Rendering render_plan(const OutputFormat& format, const nlohmann::json& plan,
                 const WaypointOptions& options = {},
                 const std::optional<std::string>& uav = std::nullopt);

// In the order offered: the first ("json", the plan document itself) is the default and
// answers */*; a wildcard "type/*" picks the first entry of that type.
const std::vector<OutputFormat>& output_formats();

// The entry of that name (case-insensitive); nullptr when there is none.
const OutputFormat* find_output_format(std::string_view name);

// "json, geojson, csv or svg": every name, for messages.
std::string output_format_names();

}  // namespace buoyplan::api
