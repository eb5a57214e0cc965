// Typed query parameters: each route's query is read into a struct, and checked, before its
// handler runs (a bad value is a 400 invalid-parameter naming it). The number parsing of the
// HTTP layer is here, once: the query, Content-Length, Last-Event-ID (over
// solver/number_text.h, every layer's reading of a number).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "api/waypoint_options.h"
#include "service/http/formats.h"
#include "service/http/httplib_fwd.h"
#include "service/http/problem.h"
#include "service/jobs/job.h"

namespace buoyplan::service {

// Digits only, as a count that fits 64 bits, or nullopt: "-1", "+1" and " 1" are not counts.
std::optional<std::uint64_t> parse_digits(const std::string& text);

// 400 invalid-parameter: "NAME MESSAGE", with the field named.
ProblemError bad_parameter(const std::string& name, const std::string& message);

// GET /v1/jobs?limit=&cursor=&state=
struct JobListQuery {
  static constexpr std::size_t kDefaultLimit = 20, kMaxLimit = 100;
  std::size_t limit = kDefaultLimit;
  std::optional<std::uint64_t> before;  // ?cursor=: a next_cursor of an earlier page
  std::optional<JobState> state;
  std::string parent;  // ?parent=ID: a fleet job's children only ("" = every job)
};
JobListQuery job_list_query(const httplib::Request& req);

// ?name= of POST /v1/jobs: "" when none is given; else 1 to max_bytes bytes of UTF-8 without
// control characters (it is shown in lists and logs as it is).
std::string job_name_query(const httplib::Request& req, std::size_t max_bytes);

// ?wait=S: seconds, a number >= 0.
std::optional<double> wait_query(const httplib::Request& req);

// ?tolerance_m=&speed_step_mps=: what the waypoint formats are asked for.
api::WaypointOptions waypoint_query(const httplib::Request& req);

// ?format=NAME of GET /v1/jobs/{id}/result (nullopt: none given).
std::optional<ResultFormat> format_query(const httplib::Request& req);

}  // namespace buoyplan::service
