#include "service/formats.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/scenario_json.h"
#include "service/problem.h"

// ---------------------------------------------------------------------------------------
// THE WIRING OF THE RENDERERS. Each output format is rendered by one function of api/:
//   std::string buoyplan::api::render_geojson(const nlohmann::json& plan);  api/geojson.h
//   std::string buoyplan::api::render_csv(const nlohmann::json& plan);      api/csv.h
//   std::string buoyplan::api::render_svg(const nlohmann::json& plan);      api/svg.h
// A format is offered as soon as its header is in api/ (api/*.cpp are built by a glob);
// until then GET /result answers 406 for it. Nothing else in the service knows about them.
#if __has_include("api/geojson.h")
#include "api/geojson.h"
#define BUOYPLAN_HAS_GEOJSON 1
#else
#define BUOYPLAN_HAS_GEOJSON 0
#endif
#if __has_include("api/csv.h")
#include "api/csv.h"
#define BUOYPLAN_HAS_CSV 1
#else
#define BUOYPLAN_HAS_CSV 0
#endif
#if __has_include("api/svg.h")
#include "api/svg.h"
#define BUOYPLAN_HAS_SVG 1
#else
#define BUOYPLAN_HAS_SVG 0
#endif

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

std::string renderer_output(ResultFormat format, const Json& plan) {
  switch (format) {
#if BUOYPLAN_HAS_GEOJSON
    case ResultFormat::kGeoJson: return api::render_geojson(plan);
#endif
#if BUOYPLAN_HAS_CSV
    case ResultFormat::kCsv: return api::render_csv(plan);
#endif
#if BUOYPLAN_HAS_SVG
    case ResultFormat::kSvg: return api::render_svg(plan);
#endif
    default: break;
  }
  (void)plan;
  return {};
}
// ---------------------------------------------------------------------------------------

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  return std::string(s.substr(begin, s.find_last_not_of(" \t") - begin + 1));
}

}  // namespace

const char* to_string(ResultFormat format) {
  switch (format) {
    case ResultFormat::kJson: return "json";
    case ResultFormat::kGeoJson: return "geojson";
    case ResultFormat::kCsv: return "csv";
    case ResultFormat::kSvg: return "svg";
  }
  return "json";
}

const char* media_type(ResultFormat format) {
  switch (format) {
    case ResultFormat::kJson: return "application/json";
    case ResultFormat::kGeoJson: return "application/geo+json";
    case ResultFormat::kCsv: return "text/csv; charset=utf-8";
    case ResultFormat::kSvg: return "image/svg+xml";
  }
  return "application/json";
}

std::optional<ResultFormat> format_from_name(std::string_view name) {
  for (ResultFormat f :
       {ResultFormat::kJson, ResultFormat::kGeoJson, ResultFormat::kCsv, ResultFormat::kSvg})
    if (lower(name) == to_string(f)) return f;
  return std::nullopt;
}

std::optional<ResultFormat> format_from_media_type(std::string_view type) {
  const std::string t = lower(trim(type));
  if (t == "application/json" || t == "application/*" || t == "*/*")
    return ResultFormat::kJson;
  if (t == "application/geo+json") return ResultFormat::kGeoJson;
  if (t == "text/csv" || t == "text/*") return ResultFormat::kCsv;
  if (t == "image/svg+xml" || t == "image/*") return ResultFormat::kSvg;
  return std::nullopt;
}

std::optional<ResultFormat> negotiate(std::string_view accept) {
  if (trim(accept).empty()) return ResultFormat::kJson;
  struct Choice {
    ResultFormat format;
    double q;
    std::size_t order;
  };
  std::vector<Choice> choices;
  std::size_t order = 0;
  std::size_t begin = 0;
  while (begin <= accept.size()) {
    const std::size_t end = std::min(accept.find(',', begin), accept.size());
    const std::string_view item = accept.substr(begin, end - begin);
    begin = end + 1;
    const std::size_t semicolon = item.find(';');
    double q = 1.0;
    if (semicolon != std::string_view::npos) {
      const std::string params = lower(item.substr(semicolon + 1));
      if (const auto at = params.find("q="); at != std::string::npos)
        q = std::atof(params.c_str() + at + 2);
    }
    if (const auto f = format_from_media_type(item.substr(0, semicolon)); f && q > 0)
      choices.push_back({*f, q, order++});
  }
  if (choices.empty()) return std::nullopt;
  std::stable_sort(choices.begin(), choices.end(),
                   [](const Choice& a, const Choice& b) { return a.q > b.q; });
  return choices.front().format;
}

bool format_available(ResultFormat format) {
  switch (format) {
    case ResultFormat::kJson: return true;
    case ResultFormat::kGeoJson: return BUOYPLAN_HAS_GEOJSON;
    case ResultFormat::kCsv: return BUOYPLAN_HAS_CSV;
    case ResultFormat::kSvg: return BUOYPLAN_HAS_SVG;
  }
  return false;
}

std::optional<RenderedResult> render_result(ResultFormat format, const std::string& plan) {
  if (format == ResultFormat::kJson) return RenderedResult{plan, media_type(format)};
  if (!format_available(format)) return std::nullopt;
  try {
    return RenderedResult{renderer_output(format, Json::parse(plan)), media_type(format)};
  } catch (const api::InvalidInput& e) {
    std::vector<FieldError> errors;
    for (const api::InputError& x : e.errors) errors.push_back({x.pointer, "", x.message});
    throw ProblemError(ProblemCode::kFormatNeedsInput,
                       std::string(to_string(format)) + " needs: " + e.what(), std::move(errors));
  }
}

}  // namespace buoyplan::service
