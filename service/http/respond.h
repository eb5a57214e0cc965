// What every part of the HTTP layer shares about the request being answered: its context
// (id, start, client), and the ways to answer it (JSON, problem+json, a ranged body).
#pragma once

#include <httplib.h>

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "service/http/auth.h"
#include "service/http/problem.h"
#include "service/store/job_store.h"

namespace buoyplan::service {

// The request being served by this thread: httplib serves a request on one thread from
// the pre-routing handler to the logger.
struct RequestContext {
  bool armed = false;   // has an id: set by pre-routing, or by the error handler
  bool routed = false;  // pre-routing saw it (httplib read its request line and headers)
  std::string id;
  std::chrono::steady_clock::time_point start;
  Client client;  // of its API key (an admin when keys are off)
};
RequestContext& current_request();

void send_json(httplib::Response& res, int status, const nlohmann::json& body);
void send_problem(httplib::Response& res, const ProblemError& problem, const std::string& path);
// 503 store-unavailable with Retry-After, logged.
ProblemError store_problem(const StoreUnavailable& e, int retry_after_s);

// The whole body (200), or the one range the request asks for (206), or 416 with
// Content-Range: bytes */LENGTH (byte_range.h). owner keeps a body that is not static alive
// until it is sent.
void send_ranged(const httplib::Request& req, httplib::Response& res, std::string_view body,
                 std::shared_ptr<const std::string> owner, const char* media_type,
                 const std::string& etag = "");

}  // namespace buoyplan::service
