// GET /v1/jobs/{id}/result and /v1/jobs/{id}/result.{format}: a finished job's plan, in any
// format of the registry (formats.h).
#include <httplib.h>

#include <cctype>
#include <cstdio>

#include "api/text.h"
#include "service/http/handlers/handlers.h"
#include "service/http/params.h"
#include "service/http/respond.h"

namespace buoyplan::service {
namespace {

void set_waypoint_headers(httplib::Response& res, const api::WaypointReport& r) {
  res.set_header("X-Waypoint-Tolerance-M", api::shortest_number(r.tolerance_m));
  res.set_header("X-Waypoint-Max-Deviation-M", api::shortest_number(r.max_deviation_m));
  res.set_header("X-Waypoint-Count", std::to_string(r.waypoints));
  res.set_header("X-Waypoint-Min-Spacing-M", api::shortest_number(r.min_spacing_m));
  res.set_header("X-Waypoint-Max-Speed-Departure-Mps",
                 api::shortest_number(r.max_speed_departure_mps));
}

bool etag_matches(const std::string& if_none_match, const std::string& tag) {
  if (if_none_match.empty()) return false;
  if (if_none_match == "*") return true;
  for (std::size_t begin = 0; begin < if_none_match.size();) {
    const std::size_t end = std::min(if_none_match.find(',', begin), if_none_match.size());
    std::string item = if_none_match.substr(begin, end - begin);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.rfind("W/", 0) == 0) item = item.substr(2);  // weak comparison (RFC 9110)
    if (item == tag) return true;
    begin = end + 1;
  }
  return false;
}

// ?uav=ID: one aircraft's flight of a fleet plan.
std::optional<std::string> uav_query(const httplib::Request& req) {
  if (!req.has_param(kUavParameter)) return std::nullopt;
  return req.get_param_value(kUavParameter);
}

// An aircraft's id as a part of a file name: letters, digits, '-' and '_' kept, the rest '_'
// (an id is any string the scenario gave; a quote or a line break would end the header).
std::string file_name_part(const std::string& id) {
  std::string out = id;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return out;
}

// A finished job's result never changes: it has an ETag, is immutable, and If-None-Match
// answers 304.
void send_result(const HandlerContext& context, const httplib::Request& req, const std::string& id,
                 const ResultFormat& format, httplib::Response& res) {
  const api::WaypointOptions waypoints = waypoint_query(req);
  const std::optional<std::string> uav = uav_query(req);
  const JobRecord job = find_job(context, id, JobAction::kRead, true);
  if (!is_terminal(job.state))
    throw ProblemError(ProblemCode::kJobNotFinished,
                       "job " + job.id + " is " + to_string(job.state) +
                           "; wait with GET /v1/jobs/" + job.id + "?wait=30");
  if (!job.result)
    throw ProblemError(ProblemCode::kNoResult,
                       "job " + job.id + " " + to_string(job.state) + " without a plan" +
                           (job.error ? ": " + job.error->message : std::string()));
  RenderedResult rendered = render_result(format, *job.result, waypoints, uav);
  char tag[24];
  std::snprintf(tag, sizeof tag, "\"%016llx\"",
                static_cast<unsigned long long>(fingerprint(rendered.body)));
  res.set_header("ETag", tag);
  res.set_header("Cache-Control", "max-age=31536000, immutable");
  if (rendered.waypoints) set_waypoint_headers(res, *rendered.waypoints);
  if (etag_matches(req.get_header_value("If-None-Match"), tag)) {
    res.status = 304;
    return;
  }
  if (!format.is_plan_document())
    res.set_header("Content-Disposition", "inline; filename=\"" + job.id +
                                              (uav ? "." + file_name_part(*uav) : std::string()) + "." +
                                              format.format().extension + "\"");
  auto body = std::make_shared<const std::string>(std::move(rendered.body));
  send_ranged(req, res, *body, body, rendered.media_type.c_str(), tag);
}

}  // namespace

// The plan document. One media type per operation, so typed clients read a Plan: another
// format asked for by ?format= or Accept is a 303 to its own operation, /result.NAME, with
// the same query.
void get_result(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
                const PathParams& params) {
  std::optional<ResultFormat> format = format_query(req);
  if (!format) format = negotiate(req.get_header_value("Accept"));
  if (!format)
    throw ProblemError(ProblemCode::kNotAcceptable,
                       "Accept offers none of " + offered_media_types());
  res.set_header("Vary", "Accept");
  if (!format->is_plan_document()) {
    std::string query;
    for (const auto& [name, value] : req.params)
      if (name != "format")
        query += (query.empty() ? "?" : "&") + httplib::detail::encode_query_param(name) + "=" +
                 httplib::detail::encode_query_param(value);
    res.set_header("Location", req.path + "." + format->name() + query);
    res.status = 303;
    return;
  }
  send_result(context, req, params["id"], *format, res);
}

// The formats of api/output_formats.h, by name.
void get_result_in_format(HandlerContext& context, const httplib::Request& req,
                          httplib::Response& res, const PathParams& params) {
  send_result(context, req, params["id"], format_in_path(params["format"]), res);
}

}  // namespace buoyplan::service
