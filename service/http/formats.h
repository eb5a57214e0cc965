// The representations of a job's result (GET /v1/jobs/{id}/result): the formats of the
// registry (api/output_formats.h), chosen by name (?format=) or by Accept. No HTTP here.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "api/output_formats.h"

namespace buoyplan::service {

// One entry of the registry.
class ResultFormat {
 public:
  explicit ResultFormat(const api::OutputFormat& format) : format_(&format) {}
  const api::OutputFormat& format() const { return *format_; }
  const char* name() const { return format_->name; }
  // True for the plan document itself (the default), which is stored already rendered.
  bool is_plan_document() const { return format_ == &api::output_formats().front(); }

  // Names of the formats the service has always offered, for code that means one of them.
  static constexpr std::string_view kJson = "json", kGeoJson = "geojson", kCsv = "csv",
                                    kSvg = "svg";
  friend bool operator==(const ResultFormat& a, const ResultFormat& b) {
    return a.format_ == b.format_;
  }
  friend bool operator==(const ResultFormat& a, std::string_view name) { return name == a.name(); }

 private:
  const api::OutputFormat* format_;
};

const char* to_string(const ResultFormat& format);
std::optional<ResultFormat> format_from_name(std::string_view name);        // ?format=
// The format a path names (/result.{format}, /replan.{format}); else throws the 404 that
// lists the formats.
ResultFormat format_in_path(std::string_view name);
std::optional<ResultFormat> format_from_media_type(std::string_view type);  // Accept

// The format an Accept header asks for, best quality first; the registry's first (json) for
// a missing header or */*; nullopt when nothing acceptable is offered.
std::optional<ResultFormat> negotiate(std::string_view accept);

// "application/json, application/geo+json, ...": what Accept may ask for, for the 406.
std::string offered_media_types();

struct RenderedResult {
  std::string body;
  std::string media_type;
  std::optional<api::WaypointReport> waypoints;  // of qgc-plan and mavlink-wpl
};
// ?uav=ID: one aircraft of a fleet plan.
inline constexpr const char* kUavParameter = "uav";

// Renders the plan document (JSON text), with `uav` that aircraft's flight of a fleet plan.
// Throws ProblemError format-needs-input when the plan lacks what the format needs (e.g.
// GeoJSON without an origin: pointer /origin), nothing-to-fly (pointer /trajectory) for any
// format but json of a plan without a trajectory (or of an aircraft with nothing to do), and
// invalid-parameter uav for an aircraft the plan has not, or a fleet plan in a format that
// holds one aircraft's flight (the message lists the fleet's aircraft).
RenderedResult render_result(const ResultFormat& format, const std::string& plan,
                             const api::WaypointOptions& options = {},
                             const std::optional<std::string>& uav = std::nullopt);

}  // namespace buoyplan::service
