#include "api/output_formats.h"

#include <cctype>

#include "api/csv.h"
#include "api/geojson.h"
#include "api/svg.h"

namespace buoyplan::api {

std::string render_plan_json(const nlohmann::json& plan) { return plan.dump(2) + "\n"; }

const std::vector<OutputFormat>& output_formats() {
  static const std::vector<OutputFormat> formats = {
      {"json", "application/json", "json", false, render_plan_json},
      {"geojson", "application/geo+json", "geojson", true, render_geojson},
      {"csv", "text/csv; charset=utf-8", "csv", false, render_csv},
      {"svg", "image/svg+xml", "svg", false, render_svg},
  };
  return formats;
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
