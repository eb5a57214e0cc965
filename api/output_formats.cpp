#include "api/output_formats.h"

#include <cctype>

#include "api/csv.h"
#include "api/fleet_plan.h"
#include "api/geojson.h"
#include "api/kml.h"
#include "api/mavlink_wpl.h"
#include "api/qgc_plan.h"
#include "api/svg.h"

namespace buoyplan::api {

std::optional<std::string> nothing_to_fly(const nlohmann::json& plan) {
  if (!plan.is_object()) return std::nullopt;
  const auto trajectory = plan.find("trajectory");
  if (trajectory == plan.end() || !trajectory->is_array() || !trajectory->empty())
    return std::nullopt;
  const auto text = [&](const char* key) {
    const auto it = plan.find(key);
    return it != plan.end() && it->is_string() ? it->get<std::string>() : std::string("?");
  };
  return "has no points: the " + text("status") + " plan has nothing to fly: " + text("message");
}

namespace {

void require_flight(const nlohmann::json& plan) {
  if (std::optional<std::string> why = nothing_to_fly(plan)) throw NothingToFly(*why);
}

// A format that reads no options and reports no waypoints.
template <std::string (*render)(const nlohmann::json&)>
Rendering text_only(const nlohmann::json& plan, const WaypointOptions&) {
  require_flight(plan);
  return {render(plan), std::nullopt};
}

template <std::string (*render)(const nlohmann::json&, const WaypointOptions&, WaypointReport*)>
Rendering with_waypoints(const nlohmann::json& plan, const WaypointOptions& options) {
  require_flight(plan);
  WaypointReport report;
  std::string body = render(plan, options, &report);
  return {std::move(body), report};
}

// The plan document itself, indented as the CLI and the workers write it: it says why a
// plan has nothing to fly, so it renders one too.
Rendering plan_document(const nlohmann::json& plan, const WaypointOptions&) {
  return {plan.dump(2) + "\n", std::nullopt};
}

std::string fleet_document(const nlohmann::json& plan) { return plan.dump(2) + "\n"; }

}  // namespace

const std::vector<OutputFormat>& output_formats() {
  static const std::vector<OutputFormat> formats = {
      {"json", "application/json", "json", false, plan_document, fleet_document},
      {"geojson", "application/geo+json", "geojson", true, text_only<render_geojson>,
       render_fleet_geojson},
      {"csv", "text/csv; charset=utf-8", "csv", false, text_only<render_csv>, nullptr},
      {"svg", "image/svg+xml", "svg", false, text_only<render_svg>, render_fleet_svg},
      {"qgc-plan", "application/vnd.qgroundcontrol.plan+json", "plan", true,
       with_waypoints<render_qgc_plan>, nullptr},
      {"mavlink-wpl", "text/plain; charset=utf-8", "waypoints", true,
       with_waypoints<render_mavlink_wpl>, nullptr},
      {"kml", "application/vnd.google-earth.kml+xml", "kml", true, text_only<render_kml>,
       render_fleet_kml},
  };
  return formats;
}

Rendering render_plan(const OutputFormat& format, const nlohmann::json& plan,
                 const WaypointOptions& options, const std::optional<std::string>& uav) {
  if (uav) return format.render(aircraft_plan(plan, *uav), options);
  if (!is_fleet_plan(plan)) return format.render(plan, options);
  if (!format.render_fleet)
    throw AircraftChoice(std::string(format.name) + " holds one aircraft's flight",
                         fleet_uavs(plan));
  return {format.render_fleet(plan), std::nullopt};
}

const OutputFormat* find_output_format(std::string_view name) {
  const auto same = [name](const char* candidate) {
    const std::string_view c(candidate);
    if (c.size() != name.size()) return false;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(name[i])) != c[i]) return false;
    return true;
  };
  for (const OutputFormat& format : output_formats())
    if (same(format.name)) return &format;
  return nullptr;
}

std::string output_format_names() {
  const std::vector<OutputFormat>& formats = output_formats();
  std::string names;
  for (std::size_t i = 0; i < formats.size(); ++i) {
    if (i > 0) names += i + 1 == formats.size() ? " or " : ", ";
    names += formats[i].name;
  }
  return names;
}

}  // namespace buoyplan::api
