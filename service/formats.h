// The representations of a job's result (GET /v1/jobs/{id}/result): the plan document as
// JSON, or GeoJSON, CSV or SVG made from it by the renderers of api/. No HTTP here.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace buoyplan::service {

enum class ResultFormat { kJson, kGeoJson, kCsv, kSvg };

const char* to_string(ResultFormat format);
const char* media_type(ResultFormat format);
std::optional<ResultFormat> format_from_name(std::string_view name);        // ?format=
std::optional<ResultFormat> format_from_media_type(std::string_view type);  // Accept

// The format an Accept header asks for, best quality first; json for a missing header or
// */*; nullopt when nothing acceptable is offered.
std::optional<ResultFormat> negotiate(std::string_view accept);

// True when this build has a renderer for the format.
bool format_available(ResultFormat format);

struct RenderedResult {
  std::string body;
  std::string media_type;
};
// Renders the plan document (JSON text). nullopt when the format is not available in this
// build (answered 406). Throws ProblemError format-needs-input when the plan lacks what
// the format needs (GeoJSON without an origin: pointer /origin).
std::optional<RenderedResult> render_result(ResultFormat format, const std::string& plan);

}  // namespace buoyplan::service
