#include "service/http/formats.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/fleet_plan.h"
#include "api/scenario_json.h"
#include "service/http/params.h"
#include "service/http/problem.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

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

// "text/csv; charset=utf-8" -> "text/csv".
std::string essence(std::string_view media_type) {
  return lower(trim(media_type.substr(0, media_type.find(';'))));
}

}  // namespace

const char* to_string(const ResultFormat& format) { return format.name(); }

std::optional<ResultFormat> format_from_name(std::string_view name) {
  if (const api::OutputFormat* format = api::find_output_format(name)) return ResultFormat(*format);
  return std::nullopt;
}

ResultFormat format_in_path(std::string_view name) {
  if (std::optional<ResultFormat> format = format_from_name(name)) return *format;
  throw ProblemError(ProblemCode::kNotFound, "no format " + std::string(name) +
                                                 "; formats: " + api::output_format_names());
}

std::optional<ResultFormat> format_from_media_type(std::string_view type) {
  const std::string wanted = essence(type);
  const std::vector<api::OutputFormat>& formats = api::output_formats();
  if (wanted == "*/*") return ResultFormat(formats.front());
  const bool wildcard = wanted.size() > 2 && wanted.compare(wanted.size() - 2, 2, "/*") == 0;
  for (const api::OutputFormat& format : formats) {
    const std::string offered = essence(format.media_type);
    if (wildcard ? offered.compare(0, wanted.size() - 1, wanted, 0, wanted.size() - 1) == 0
                 : offered == wanted)
      return ResultFormat(format);
  }
  return std::nullopt;
}

std::optional<ResultFormat> negotiate(std::string_view accept) {
  if (trim(accept).empty()) return ResultFormat(api::output_formats().front());
  struct Choice {
    ResultFormat format;
    double q;
  };
  std::vector<Choice> choices;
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
      choices.push_back({*f, q});
  }
  if (choices.empty()) return std::nullopt;
  std::stable_sort(choices.begin(), choices.end(),
                   [](const Choice& a, const Choice& b) { return a.q > b.q; });
  return choices.front().format;
}

std::string offered_media_types() {
  std::string types;
  for (const api::OutputFormat& format : api::output_formats())
    types += (types.empty() ? "" : ", ") + essence(format.media_type);
  return types;
}

RenderedResult render_result(const ResultFormat& format, const std::string& plan,
                             const api::WaypointOptions& options,
                             const std::optional<std::string>& uav) {
  const std::string media_type = format.format().media_type;
  // The worker wrote the plan with the json format's own indentation: it is its rendering.
  if (format.is_plan_document() && !uav) return {plan, media_type, std::nullopt};
  try {
    api::Rendering rendering = api::render_plan(format.format(), Json::parse(plan), options, uav);
    return {std::move(rendering.body), media_type, rendering.waypoints};
  } catch (const api::AircraftChoice& e) {
    throw bad_parameter(kUavParameter, std::string(e.what()) +
                                           (e.uavs.empty() ? std::string()
                                                           : ": add ?" + std::string(kUavParameter) +
                                                                 "=ID (one of " + e.uav_list() + ")"));
  } catch (const api::NothingToFly& e) {
    throw ProblemError(ProblemCode::kNothingToFly,
                       std::string(format.name()) + " of a plan with nothing to fly: " +
                           api::kNoFlightPointer + " " + e.what(),
                       {{api::kNoFlightPointer, "", e.what()}});
  } catch (const api::InvalidInput& e) {
    throw ProblemError(ProblemCode::kFormatNeedsInput,
                       std::string(format.name()) + " needs: " + e.what(), field_errors(e.errors));
  }
}

}  // namespace buoyplan::service
