// The HTTP server: httplib configured, the middleware installed, and every row of the route
// table (routes.h) registered. This translation unit includes httplib.h and must never
// include an Eigen or solver header (httplib pulls <resolv.h>, which #defines _res).
#include "service/http/server.h"

#include <httplib.h>

#include <stdexcept>

#include "service/http/handlers/handlers.h"
#include "service/http/http_limits.h"
#include "service/http/httplib_compat.h"
#include "service/http/middleware.h"
#include "service/http/respond.h"
#include "service/http/routes.h"

namespace buoyplan::service {

struct HttpServer::Impl {
  HandlerContext context;
  Middleware middleware;
  httplib::Server server;
  int listen_socket = -1;

  Impl(const Config& c, JobManager& j, WorkerPool& w, Metrics& m, ApiKeys keys)
      : context(c, j, w, m), middleware(context, std::move(keys)) {
    configure();
    middleware.install(server);
    for (const Route& route : routes()) add_route(route);
  }

  void configure() {
    const Config& config = context.config;
    const ConnectionLimits connections = connection_limits(config);
    // httplib owns the guard while it listens; /metrics reads it on a connection's
    // thread, which the guard outlives (its shutdown waits for every connection).
    server.new_task_queue = [this, connections] {
      auto* created = new ConnectionGuard(connections);
      context.connection_guard = created;
      return created;
    };
    server.set_payload_max_length(config.max_body_bytes);
    server.set_read_timeout(10, 0);  // one recv; ConnectionGuard bounds a whole request
    server.set_write_timeout(10, 0);
    server.set_keep_alive_timeout(config.keep_alive_s);
    server.set_keep_alive_max_count(1000);
    server.set_tcp_nodelay(true);
    reuse_address_only(server, &listen_socket);
  }

  // httplib matches the route's regex (made from its template, as the middleware's matcher
  // reads it); a ProblemError (or an unreachable store) the handler throws becomes its
  // problem+json.
  void add_route(const Route& route) {
    httplib::Server::Handler handler = [this, &route, names = path_parameters(route.path)](
                                           const httplib::Request& req, httplib::Response& res) {
      connection::body_read();
      PathParams params;
      for (std::size_t i = 0; i < names.size(); ++i) params.add(names[i], req.matches[i + 1].str());
      try {
        route.handler(context, req, res, params);
      } catch (const ProblemError& e) {
        send_problem(res, e, req.path);
      } catch (const StoreUnavailable& e) {
        send_problem(res, store_problem(e, context.config.retry_after_s), req.path);
      }
    };
    const std::string pattern = path_regex(route.path), method = route.method;
    if (method == "GET")
      server.Get(pattern, std::move(handler));
    else if (method == "POST")
      server.Post(pattern, std::move(handler));
    else if (method == "DELETE")
      server.Delete(pattern, std::move(handler));
    else
      throw std::logic_error("routes.cpp: no registration for the method " + method);
  }
};

HttpServer::HttpServer(const Config& config, JobManager& jobs, WorkerPool& workers,
                       Metrics& metrics, ApiKeys keys)
    : impl_(std::make_unique<Impl>(config, jobs, workers, metrics, std::move(keys))) {}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  const Config& c = impl_->context.config;
  const int port = c.port == 0 ? impl_->server.bind_to_any_port(c.host)
                   : impl_->server.bind_to_port(c.host, c.port) ? c.port
                                                                : -1;
  if (port >= 0 && !set_listen_backlog(impl_->listen_socket, c.listen_backlog)) return -1;
  return port;
}

bool HttpServer::run() { return impl_->server.listen_after_bind(); }

void HttpServer::replace_api_keys(ApiKeys keys) {
  impl_->middleware.replace_api_keys(std::move(keys));
}

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace buoyplan::service
