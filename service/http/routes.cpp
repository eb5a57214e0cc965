#include "service/http/routes.h"

#include "service/http/handlers/handlers.h"

namespace buoyplan::service {
namespace {

constexpr auto kRead = JobAction::kRead, kChange = JobAction::kChange;
constexpr std::nullopt_t kOpen = std::nullopt;
constexpr auto kNoRanges = AcceptRanges::kNone, kBytes = AcceptRanges::kBytes;

// The rows of one path are adjacent, GET first: Allow lists them in this order.
const std::vector<Route> kRoutes = {
    {"GET", "/v1/jobs", kRead, Body::kNone, kNoRanges, list_jobs},
    {"POST", "/v1/jobs", JobAction::kCreate, Body::kJson, kNoRanges, submit_job},
    {"GET", "/v1/jobs/{id}", kRead, Body::kNone, kNoRanges, get_job},
    {"DELETE", "/v1/jobs/{id}", kChange, Body::kNone, kNoRanges, delete_job},
    {"GET", "/v1/jobs/{id}/result", kRead, Body::kNone, kBytes, get_result},
    {"GET", "/v1/jobs/{id}/result.{format}", kRead, Body::kNone, kBytes, get_result_in_format},
    {"GET", "/v1/jobs/{id}/events", kRead, Body::kNone, kNoRanges, stream_job_events},
    // Read as the job is: its owner (role submit), or a read or admin key.
    {"GET", "/v1/jobs/{id}/scenario", kRead, Body::kNone, kNoRanges, get_job_scenario},
    {"GET", "/v1/jobs/{id}/replans", kRead, Body::kNone, kNoRanges, list_job_replans},
    {"POST", "/v1/jobs/{id}/cancel", kChange, Body::kNone, kNoRanges, cancel_job},
    // A replan acts on the job as a cancel does: its owner (role submit) or an admin.
    {"POST", "/v1/jobs/{id}/replan", kChange, Body::kJson, kNoRanges, replan_job},
    {"POST", "/v1/jobs/{id}/replan.{format}", kChange, Body::kJson, kNoRanges,
     replan_job_in_format},
    {"POST", "/v1/evaluate", JobAction::kEvaluate, Body::kJson, kNoRanges, evaluate},
    {"GET", "/healthz", kOpen, Body::kNone, kNoRanges, get_health},
    {"GET", "/readyz", kOpen, Body::kNone, kNoRanges, get_readiness},
    {"GET", "/metrics", kOpen, Body::kNone, kNoRanges, get_metrics},
    {"GET", "/openapi.yaml", kOpen, Body::kNone, kBytes, get_openapi},
    // The dispatcher page, the API reference and their files (web_assets.h): not in the spec.
    {"GET", "/", kOpen, Body::kNone, kBytes, get_web_asset},
    {"GET", "/docs", kOpen, Body::kNone, kBytes, get_web_asset},
    {"GET", "/ui/{+file}", kOpen, Body::kNone, kBytes, get_web_asset},
};

// One parameter of a template: the text between the braces, and where it ends.
struct Parameter {
  std::string_view name;
  bool rest_of_path;  // {+name}
  std::size_t end;    // just past the '}'
};
Parameter parameter_at(std::string_view path_template, std::size_t open) {
  const std::size_t close = path_template.find('}', open);
  std::string_view name = path_template.substr(open + 1, close - open - 1);
  const bool rest = !name.empty() && name[0] == '+';
  if (rest) name.remove_prefix(1);
  return {name, rest, close + 1};
}

bool segments_not_empty(std::string_view path) {
  return !path.empty() && path.front() != '/' && path.back() != '/' &&
         path.find("//") == std::string_view::npos;
}

bool match_template(std::string_view path_template, std::string_view path, PathParams* params) {
  std::size_t t = 0, p = 0;
  while (t < path_template.size()) {
    if (path_template[t] != '{') {
      if (p >= path.size() || path[p] != path_template[t]) return false;
      ++t, ++p;
      continue;
    }
    const Parameter parameter = parameter_at(path_template, t);
    const std::size_t end =
        parameter.rest_of_path ? path.size() : std::min(path.find('/', p), path.size());
    const std::string_view value = path.substr(p, end - p);
    if (value.empty() || (parameter.rest_of_path && !segments_not_empty(value))) return false;
    params->add(parameter.name, value);
    t = parameter.end;
    p = end;
  }
  return p == path.size();
}

}  // namespace

const std::string& PathParams::operator[](std::string_view name) const {
  static const std::string kNone;
  for (const auto& [n, value] : values_)
    if (n == name) return value;
  return kNone;
}

const std::vector<Route>& routes() { return kRoutes; }

std::optional<PathMatch> match_path(std::string_view path) {
  for (const Route& route : kRoutes) {
    PathMatch match{route.path, {}};
    if (match_template(route.path, path, &match.params)) return match;
  }
  return std::nullopt;
}

const Route* find_route(std::string_view path_template, std::string_view method) {
  if (method == "HEAD") method = "GET";
  for (const Route& route : kRoutes)
    if (route.path == path_template && route.method == method) return &route;
  return nullptr;
}

std::string allowed_methods(std::string_view path_template) {
  std::string out;
  for (const Route& route : kRoutes)
    if (route.path == path_template)
      out += (out.empty() ? "" : ", ") + std::string(route.method) +
             (route.method == std::string_view("GET") ? ", HEAD" : "");
  return out + ", OPTIONS";
}

std::string path_regex(std::string_view path_template) {
  std::string out;
  for (std::size_t t = 0; t < path_template.size();) {
    if (path_template[t] == '{') {
      const Parameter parameter = parameter_at(path_template, t);
      out += parameter.rest_of_path ? "((?:[^/]+/)*[^/]+)" : "([^/]+)";
      t = parameter.end;
      continue;
    }
    if (std::string_view(".^$|()[]*+?\\").find(path_template[t]) != std::string_view::npos)
      out += '\\';
    out += path_template[t++];
  }
  return out;
}

std::vector<std::string> path_parameters(std::string_view path_template) {
  std::vector<std::string> names;
  for (std::size_t open = path_template.find('{'); open != std::string_view::npos;
       open = path_template.find('{', open + 1))
    names.emplace_back(parameter_at(path_template, open).name);
  return names;
}

}  // namespace buoyplan::service
