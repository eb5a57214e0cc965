// Around every request: its id (X-Request-Id), CORS, OPTIONS, 404/405/501 from the route
// table, the API key and its role, the checks of a body before httplib reads it, the
// problem+json of the errors httplib answers itself, and one log line and one metric.
#pragma once

#include <httplib.h>

#include <memory>
#include <mutex>

#include "service/http/auth.h"
#include "service/http/handlers/handlers.h"

namespace buoyplan::service {

class Middleware {
 public:
  // keys: --api-keys (none: /v1 is open).
  Middleware(HandlerContext& context, ApiKeys keys);

  // Sets the server's pre-routing, error and exception handlers and its logger.
  void install(httplib::Server& server);
  // From the next request on (auth.h, server.h).
  void replace_api_keys(ApiKeys keys);

 private:
  httplib::Server::HandlerResponse before_routing(const httplib::Request& req,
                                                  httplib::Response& res);
  void authenticate(const httplib::Request& req, httplib::Response& res, const Route* route) const;
  void check_body_framing(const httplib::Request& req, const Route* route) const;
  void add_cors(const httplib::Request& req, httplib::Response& res) const;
  httplib::Server::HandlerResponse on_error(const httplib::Request& req,
                                            httplib::Response& res) const;
  void after(const httplib::Request& req, const httplib::Response& res);
  std::shared_ptr<const ApiKeys> current_keys() const;

  HandlerContext& context_;
  const Config& config_;
  // Replaced whole by replace_api_keys (SIGHUP); a request reads one set.
  std::shared_ptr<const ApiKeys> keys_;
  mutable std::mutex keys_mutex_;
};

}  // namespace buoyplan::service
