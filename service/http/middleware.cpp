#include "service/http/middleware.h"

#include <atomic>
#include <cmath>
#include <random>
#include <string_view>

#include "service/app/log.h"
#include "service/http/http_limits.h"
#include "service/http/httplib_compat.h"
#include "service/http/params.h"
#include "service/http/respond.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;
using httplib::Request;
using httplib::Response;
using HandlerResponse = httplib::Server::HandlerResponse;

std::string new_request_id() {
  static std::atomic<std::uint64_t> counter{0};
  static const std::uint64_t salt = [] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }();
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "r%06llx%06llx",
                static_cast<unsigned long long>((salt >> 40) & 0xffffff),
                static_cast<unsigned long long>(++counter & 0xffffff));
  return buffer;
}

// A client's X-Request-Id is kept, byte for byte, when it is a short token (RFC 9110 5.6.2).
bool good_request_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        std::string_view("!#$%&'*+-.^_`|~").find(c) == std::string_view::npos)
      return false;
  return true;
}

// An id for the request (the client's X-Request-Id when it is a good one).
void begin_request(const Request& req, Response& res) {
  RequestContext& request = current_request();
  request.armed = true;
  request.start = std::chrono::steady_clock::now();
  request.client = Client{};
  const std::string given = req.get_header_value("X-Request-Id");
  request.id = good_request_id(given) ? given : new_request_id();
  res.set_header("X-Request-Id", request.id);
}

std::string media_type_of(const std::string& content_type) {
  std::string t = content_type.substr(0, content_type.find(';'));
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t;
}
bool is_json_media_type(const std::string& content_type) {
  const std::string t = media_type_of(content_type);
  return t == "application/json" || (t.rfind("application/", 0) == 0 && t.size() > 5 &&
                                     t.compare(t.size() - 5, 5, "+json") == 0);
}

// Methods some route serves; any other gets 501 (RFC 9110 15.6.2), not a 400.
bool served_method(const std::string& method) {
  if (method == "OPTIONS") return true;
  for (const Route& route : routes())
    if (route.method == method || (method == "HEAD" && route.method == std::string("GET")))
      return true;
  return false;
}

// Why httplib could not read a request (its 400). After pre-routing only the body is
// left: it ended early. Before, the request line or a header failed. httplib skips
// malformed header lines, so once the request line was accepted, a client still
// connected sent a header line over its length limit.
std::pair<ProblemCode, std::string> unreadable_request(const Request& req) {
  if (current_request().routed)
    return {ProblemCode::kBadRequest, "the body ended before its Content-Length of " +
                                          req.get_header_value("Content-Length") + " bytes"};
  if (const std::string why = request_line_fault(req); !why.empty())
    return {ProblemCode::kBadRequest, "the request line could not be read: " + why};
  if (connection::client_connected())
    return {ProblemCode::kHeadersTooLarge,
            "a header line is over " + std::to_string(CPPHTTPLIB_HEADER_MAX_LENGTH) + " bytes"};
  return {ProblemCode::kBadRequest, "the headers could not be read"};
}

}  // namespace

Middleware::Middleware(HandlerContext& context, ApiKeys keys)
    : context_(context),
      config_(context.config),
      keys_(std::make_shared<const ApiKeys>(std::move(keys))) {}

void Middleware::install(httplib::Server& server) {
  server.set_pre_routing_handler(
      [this](const Request& req, Response& res) { return before_routing(req, res); });
  server.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const Request& req, Response& res) { return on_error(req, res); }));
  server.set_exception_handler([](const Request& req, Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    log::error("internal_error", {{"request_id", current_request().id}, {"what", what}});
    send_problem(res, ProblemError(ProblemCode::kInternal, "internal error"), req.path);
  });
  server.set_logger([this](const Request& req, const Response& res) { after(req, res); });
}

void Middleware::replace_api_keys(ApiKeys keys) {
  auto replacement = std::make_shared<const ApiKeys>(std::move(keys));
  std::lock_guard<std::mutex> lock(keys_mutex_);
  keys_ = std::move(replacement);
}

std::shared_ptr<const ApiKeys> Middleware::current_keys() const {
  std::lock_guard<std::mutex> lock(keys_mutex_);
  return keys_;
}

// Request id, CORS, OPTIONS, 405, and the checks of a body before httplib reads it.
HandlerResponse Middleware::before_routing(const Request& req, Response& res) {
  begin_request(req, res);
  current_request().routed = true;
  connection::headers_read(req.has_header("Content-Length") &&
                           req.get_header_value("Content-Length") != "0");
  add_cors(req, res);

  const std::optional<PathMatch> path = match_path(req.path);
  if (req.method == "OPTIONS") {
    res.status = path ? 204 : 404;
    if (!path) return HandlerResponse::Handled;
    const std::string allowed = allowed_methods(path->path_template);
    res.set_header("Allow", allowed);
    if (!res.get_header_value("Access-Control-Allow-Origin").empty()) {
      res.set_header("Access-Control-Allow-Methods", allowed);
      res.set_header("Access-Control-Allow-Headers",
                     "Content-Type, Accept, Idempotency-Key, Last-Event-ID, X-Request-Id, "
                     "Range, If-Range");
      res.set_header("Access-Control-Max-Age", "600");
    }
    return HandlerResponse::Handled;
  }
  const Route* route = path ? find_route(path->path_template, req.method) : nullptr;
  try {
    if (!path && !served_method(req.method))
      throw ProblemError(ProblemCode::kNotImplemented,
                         req.method + " is served on no route of this server");
    if (path && !route) {
      const std::string allowed = allowed_methods(path->path_template);
      res.set_header("Allow", allowed);
      throw ProblemError(ProblemCode::kMethodNotAllowed, req.method + " is not allowed on " +
                                                             std::string(path->path_template) +
                                                             "; allowed: " + allowed);
    }
    // httplib 0.11.4 answers every HEAD with Accept-Ranges: bytes unless told otherwise.
    if (route && route->ranges == AcceptRanges::kNone && req.method == "HEAD")
      res.set_header("Accept-Ranges", "none");
    authenticate(req, res, route);
    check_body_framing(req, route);
    // A POST with neither Content-Length nor Transfer-Encoding has no body (RFC 9112
    // 6.3), but httplib 0.11.4 would wait for one until its read timeout: a route that
    // takes no body is answered here, before httplib tries to read.
    if (route && req.method == "POST" && route->body == Body::kNone &&
        !req.has_header("Content-Length")) {
      route->handler(context_, req, res, path->params);
      return HandlerResponse::Handled;
    }
  } catch (const StoreUnavailable& e) {
    send_problem(res, store_problem(e, config_.retry_after_s), req.path);
    return HandlerResponse::Handled;
  } catch (const ProblemError& e) {
    send_problem(res, e, req.path);
    // The body was not read: the connection cannot carry another request.
    res.set_header("Connection", "close");
    return HandlerResponse::Handled;
  }
  return HandlerResponse::Unhandled;
}

// With --api-keys, a route with an action names its key: 401 without a known one, 403 when
// its role does not allow the action. A /v1 path that no route serves needs a key too (a
// client without one learns nothing of the routes).
void Middleware::authenticate(const Request& req, Response& res, const Route* route) const {
  const std::shared_ptr<const ApiKeys> keys = current_keys();
  const bool keyed = route ? route->action.has_value() : req.path.rfind("/v1/", 0) == 0;
  if (!keys->enabled() || !keyed) return;
  const std::string token = bearer_token(req.get_header_value("Authorization"));
  const std::optional<Client> client = token.empty() ? std::nullopt : keys->find(token);
  if (!client) {
    res.set_header("WWW-Authenticate", token.empty()
                                           ? "Bearer realm=\"buoyplan\""
                                           : "Bearer realm=\"buoyplan\", error=\"invalid_token\"");
    throw ProblemError(ProblemCode::kUnauthorized,
                       token.empty() ? "send the API key as Authorization: Bearer KEY"
                                     : "the API key is not known");
  }
  current_request().client = *client;
  if (route && !role_allows(client->role, *route->action))
    throw ProblemError(ProblemCode::kForbidden, "the key " + client->name + " has the role " +
                                                    to_string(client->role) + ", which may not " +
                                                    req.method + " " + route->path);
}

// httplib 0.11.4 bounds a body only when it has a Content-Length: every other body is
// refused here, before it is read.
void Middleware::check_body_framing(const Request& req, const Route* route) const {
  const bool takes_body = route && route->body == Body::kJson;
  const bool chunked = req.has_header("Transfer-Encoding");
  const bool has_length = req.has_header("Content-Length");
  if (chunked || (takes_body && !has_length))
    throw ProblemError(ProblemCode::kLengthRequired,
                       "send the body with a Content-Length header (at most " +
                           std::to_string(config_.max_body_bytes) +
                           " bytes); Transfer-Encoding is not accepted");
  if (!has_length) return;
  const std::string length = req.get_header_value("Content-Length");
  for (std::size_t i = 1; i < req.get_header_value_count("Content-Length"); ++i)
    if (req.get_header_value("Content-Length", i) != length)
      throw ProblemError(ProblemCode::kBadRequest, "two different Content-Length headers");
  // Digits only (RFC 9110 8.6); more than 64 bits of them is over any limit.
  if (length.empty() || length.find_first_not_of("0123456789") != std::string::npos)
    throw ProblemError(ProblemCode::kBadRequest,
                       "Content-Length must be a number of bytes, not \"" + length + "\"");
  const std::uint64_t n = parse_digits(length).value_or(UINT64_MAX);
  if (n > config_.max_body_bytes)
    throw ProblemError(ProblemCode::kPayloadTooLarge, "the body has " + length +
                                                          " bytes; this server accepts at most " +
                                                          std::to_string(config_.max_body_bytes));
  if (n == 0 && !takes_body) return;
  const std::string encoding = req.get_header_value("Content-Encoding");
  if (!encoding.empty() && encoding != "identity")
    throw ProblemError(ProblemCode::kUnsupportedMediaType,
                       "Content-Encoding " + encoding + " is not accepted: send plain JSON");
  if (takes_body && !is_json_media_type(req.get_header_value("Content-Type")))
    throw ProblemError(ProblemCode::kUnsupportedMediaType,
                       "Content-Type must be application/json, not \"" +
                           req.get_header_value("Content-Type") + "\"");
}

void Middleware::add_cors(const Request& req, Response& res) const {
  const std::string origin = req.get_header_value("Origin");
  if (origin.empty() || config_.cors_origins.empty()) return;
  bool any = false, listed = false;
  for (const std::string& o : config_.cors_origins) {
    any = any || o == "*";
    listed = listed || o == origin;
  }
  if (!any && !listed) return;
  res.set_header("Access-Control-Allow-Origin", listed ? origin : "*");
  if (listed) res.set_header("Vary", "Origin");
  res.set_header("Access-Control-Expose-Headers",
                 "Location, Retry-After, X-Request-Id, Idempotent-Replayed, ETag, "
                 "X-Waypoint-Tolerance-M, X-Waypoint-Max-Deviation-M, X-Waypoint-Count, "
                 "Content-Range, Accept-Ranges");
}

// Fills in a problem for errors httplib answers itself (no route, bad request, 413). A
// request it rejected before pre-routing gets an id of its own here.
HandlerResponse Middleware::on_error(const Request& req, Response& res) const {
  if (!current_request().armed) begin_request(req, res);
  if (!res.body.empty() || res.status == 204) return HandlerResponse::Unhandled;
  ProblemCode code = ProblemCode::kInternal;
  std::string detail;
  switch (res.status) {
    case 404:
      code = ProblemCode::kNotFound;
      detail = "no route " + req.path;
      break;
    case 400: std::tie(code, detail) = unreadable_request(req); break;
    case 414:
      code = ProblemCode::kUriTooLong;
      detail = "the request line is too long";
      break;
    case 413:
      code = ProblemCode::kPayloadTooLarge;
      detail = "the body is too large";
      break;
    case 405: code = ProblemCode::kMethodNotAllowed; break;
    default: break;
  }
  if (code == ProblemCode::kInternal && res.status != 500) {
    // A status httplib chose that the table lacks: keep it, say what it is.
    res.set_content(Json{{"type", "about:blank"},
                         {"title", "HTTP error"},
                         {"status", res.status},
                         {"request_id", current_request().id}}
                        .dump(),
                    "application/problem+json");
    return HandlerResponse::Handled;
  }
  send_problem(res, ProblemError(code, detail), req.path);
  // A body cut short by a half-close: the client still reads, httplib would not write.
  if (code == ProblemCode::kBadRequest && current_request().routed &&
      !connection::client_connected())
    answer_past_httplib(res);
  return HandlerResponse::Handled;
}

// One log line and one metric per request.
void Middleware::after(const Request& req, const Response& res) {
  const std::optional<PathMatch> path = match_path(req.path);
  context_.metrics.count_request(path ? std::string(path->path_template) : "unmatched", res.status);
  RequestContext& request = current_request();
  Json fields = {{"method", req.method}, {"path", req.path}, {"status", res.status}};
  if (request.armed) {
    fields["request_id"] = request.id;
    if (!request.client.name.empty()) fields["client"] = request.client.name;
    fields["ms"] = std::round(std::chrono::duration<double, std::milli>(
                                  std::chrono::steady_clock::now() - request.start)
                                  .count() *
                              1000) /
                   1000;
  }
  request.armed = request.routed = false;
  connection::answered();
  log::info("request", fields);
}

}  // namespace buoyplan::service
