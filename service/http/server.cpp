// Routes of the HTTP API. This translation unit includes httplib.h and must never include
// an Eigen or solver header (httplib pulls <resolv.h>, which #defines _res).
#include "service/http/server.h"

#include <httplib.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <random>
#include <set>
#include <string_view>

#include "api/text.h"
#include "service/jobs/admission.h"
#include "service/http/auth.h"
#include "service/http/byte_range.h"
#include "service/exec/evaluate_child.h"
#include "service/http/events.h"
#include "service/http/formats.h"
#include "service/http/http_limits.h"
#include "service/jobs/job_json.h"
#include "service/app/log.h"
#include "service/http/openapi_spec.h"
#include "service/http/problem.h"
#include "service/http/web_assets.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;
using httplib::Request;
using httplib::Response;

constexpr std::size_t kDefaultPageSize = 20, kMaxPageSize = 100;
// Retry-After of a 202: a job is worth polling again after about a second.
constexpr const char* kPollAfterSeconds = "1";

// Every route: its template (the metrics label) and the methods it answers (and HEAD
// wherever GET, RFC 9110 9.3.2). Matched by path segments (no std::regex: this runs twice
// per request).
struct Route {
  const char* name;
  std::vector<std::string> methods;
  bool ranged = false;  // answers Range (send_ranged); every other route ignores it
};
const Route kJobs{"/v1/jobs", {"GET", "POST"}};
const Route kJob{"/v1/jobs/{id}", {"GET", "DELETE"}};
const Route kJobResult{"/v1/jobs/{id}/result", {"GET"}, true};
const Route kJobResultFormat{"/v1/jobs/{id}/result.{format}", {"GET"}, true};
const Route kJobEvents{"/v1/jobs/{id}/events", {"GET"}};
const Route kJobCancel{"/v1/jobs/{id}/cancel", {"POST"}};
const Route kEvaluate{"/v1/evaluate", {"POST"}};
const Route kHealth{"/healthz", {"GET"}};
const Route kReady{"/readyz", {"GET"}};
const Route kMetrics{"/metrics", {"GET"}};
const Route kOpenApi{"/openapi.yaml", {"GET"}, true};
// The dispatcher page, the API reference and their files (service/http/web_assets.h).
const Route kPage{"/", {"GET"}, true};
const Route kDocs{"/docs", {"GET"}, true};
const Route kUiFile{"/ui/{file}", {"GET"}, true};

// The route of a path, and the job id in it (when it has one).
const Route* find_route(const std::string& path, std::string* job_id = nullptr) {
  std::vector<std::string_view> parts;
  const std::string_view p(path);
  if (p == "/") return &kPage;
  if (p.empty() || p[0] != '/') return nullptr;
  for (std::size_t begin = 1; begin <= p.size();) {
    const std::size_t end = std::min(p.find('/', begin), p.size());
    parts.push_back(p.substr(begin, end - begin));
    begin = end + 1;
  }
  for (std::string_view part : parts)
    if (part.empty()) return nullptr;
  if (parts.size() == 1) {
    for (const Route* r : {&kHealth, &kReady, &kMetrics, &kOpenApi, &kDocs})
      if (parts[0] == std::string_view(r->name).substr(1)) return r;
    return nullptr;
  }
  if (parts[0] == "ui") return &kUiFile;
  if (parts[0] != "v1") return nullptr;
  if (parts.size() == 2)
    return parts[1] == "jobs" ? &kJobs : parts[1] == "evaluate" ? &kEvaluate : nullptr;
  if (parts[1] != "jobs" || parts.size() > 4) return nullptr;
  if (job_id) *job_id = std::string(parts[2]);
  if (parts.size() == 3) return &kJob;
  if (parts[3] == "result") return &kJobResult;
  if (parts[3].substr(0, 7) == "result.") return &kJobResultFormat;
  if (parts[3] == "events") return &kJobEvents;
  if (parts[3] == "cancel") return &kJobCancel;
  return nullptr;
}
bool route_serves(const Route& r, const std::string& method) {
  const auto has = [&r](const char* m) {
    return std::find(r.methods.begin(), r.methods.end(), m) != r.methods.end();
  };
  return has(method.c_str()) || (method == "HEAD" && has("GET"));
}
std::string allow_header(const Route& r) {
  std::string out;
  for (const std::string& m : r.methods)
    out += (out.empty() ? "" : ", ") + m + (m == "GET" ? ", HEAD" : "");
  return out + ", OPTIONS";
}
// What a request on a route does with jobs (the API key's role must allow it).
JobAction action_of(const Route& route, const std::string& method) {
  if (&route == &kJobs && method == "POST") return JobAction::kCreate;
  if (&route == &kEvaluate) return JobAction::kEvaluate;
  if (method == "DELETE" || &route == &kJobCancel) return JobAction::kChange;
  return JobAction::kRead;
}
// Methods some route serves; any other gets 501 (RFC 9110 15.6.2), not a 400.
bool served_method(const std::string& method) {
  for (const char* m : {"GET", "HEAD", "POST", "DELETE", "OPTIONS"})
    if (method == m) return true;
  return false;
}
// Routes whose request has a body.
bool takes_body(const Request& req) {
  return req.method == "POST" && (req.path == "/v1/jobs" || req.path == "/v1/evaluate");
}

// The request being served by this thread: httplib serves a request on one thread from
// the pre-routing handler to the logger.
struct RequestContext {
  bool armed = false;   // has an id: set by pre-routing, or by the error handler
  bool routed = false;  // pre-routing saw it (httplib read its request line and headers)
  std::string id;
  std::chrono::steady_clock::time_point start;
  Client client;  // of its API key (an admin when keys are off)
};
thread_local RequestContext tl_request;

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

void send_json(Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

void send_problem(Response& res, const ProblemError& problem, const std::string& path) {
  const ProblemInfo& info = problem_info(problem.code);
  res.status = info.status;
  if (problem.retry_after_s > 0)
    res.set_header("Retry-After", std::to_string(problem.retry_after_s));
  res.set_content(problem_json(problem, path, tl_request.id)
                      .dump(-1, ' ', false, Json::error_handler_t::replace),
                  "application/problem+json");
}

ProblemError bad_parameter(const std::string& name, const std::string& message) {
  return ProblemError(ProblemCode::kInvalidParameter, name + " " + message, {{"", name, message}});
}

// ?wait=S: seconds, a number >= 0.
std::optional<double> wait_parameter(const Request& req) {
  if (!req.has_param("wait")) return std::nullopt;
  const std::string text = req.get_param_value("wait");
  char* end = nullptr;
  const double s = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(s) || s < 0)
    throw bad_parameter("wait", "must be a number of seconds >= 0");
  return s;
}

// ?tolerance_m=&speed_step_mps=: what the waypoint formats are asked for.
api::WaypointOptions waypoint_parameters(const Request& req) {
  api::WaypointOptions options;
  for (auto [name, value] : {std::pair{"tolerance_m", &options.tolerance_m},
                             std::pair{"speed_step_mps", &options.speed_step_mps}}) {
    if (!req.has_param(name)) continue;
    const std::string text = req.get_param_value(name);
    char* end = nullptr;
    *value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') *value = std::nan("");
  }
  if (std::string field, message; !options.IsValid(&field, &message))
    throw bad_parameter(field, message);
  return options;
}

void set_waypoint_headers(Response& res, const api::WaypointReport& r) {
  res.set_header("X-Waypoint-Tolerance-M", api::shortest_number(r.tolerance_m));
  res.set_header("X-Waypoint-Max-Deviation-M", api::shortest_number(r.max_deviation_m));
  res.set_header("X-Waypoint-Count", std::to_string(r.waypoints));
  res.set_header("X-Waypoint-Min-Spacing-M", api::shortest_number(r.min_spacing_m));
  res.set_header("X-Waypoint-Max-Speed-Departure-Mps",
                 api::shortest_number(r.max_speed_departure_mps));
}

}  // namespace

struct HttpServer::Impl {
  const Config& config;
  JobManager& jobs;
  WorkerPool& workers;
  Metrics& metrics;
  httplib::Server server;
  EventStreams streams{config, jobs};
  std::atomic<int> waiters{0};
  AdmissionLimits limits{config.max_buoys,
                         config.max_slots,
                         config.max_laps,
                         config.job_time_limit_s,
                         static_cast<double>(config.job_memory_limit_bytes),
                         config.max_string_chars,
                         config.max_json_values};

  // --api-keys: replaced whole by replace_api_keys (SIGHUP); a request reads one set.
  std::shared_ptr<const ApiKeys> keys;
  mutable std::mutex keys_mutex;
  int listen_socket = -1;
  std::atomic<const ConnectionGuard*> connection_guard{nullptr};

  Impl(const Config& c, JobManager& j, WorkerPool& w, Metrics& m, ApiKeys k)
      : config(c),
        jobs(j),
        workers(w),
        metrics(m),
        keys(std::make_shared<const ApiKeys>(std::move(k))) {
    configure();
    add_routes();
  }

  // --- around every request ---------------------------------------------------------

  void configure() {
    const ConnectionLimits connections{config.max_connections, config.header_timeout_s,
                                       config.body_timeout_s, double(config.keep_alive_s),
                                       config.retry_after_s};
    // httplib owns the guard while it listens; /metrics reads it on a connection's
    // thread, which the guard outlives (its shutdown waits for every connection).
    server.new_task_queue = [this, connections] {
      auto* created = new ConnectionGuard(connections);
      connection_guard = created;
      return created;
    };
    server.set_payload_max_length(config.max_body_bytes);
    server.set_read_timeout(10, 0);  // one recv; ConnectionGuard bounds a whole request
    server.set_write_timeout(10, 0);
    server.set_keep_alive_timeout(config.keep_alive_s);
    server.set_keep_alive_max_count(1000);
    server.set_tcp_nodelay(true);
    // httplib's default options add SO_REUSEPORT, which lets a second server share a port that
    // is already served; keep only SO_REUSEADDR (a restart may bind over TIME_WAIT sockets).
    server.set_socket_options([this](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
      listen_socket = sock;  // bind() widens its backlog
    });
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
      log::error("internal_error", {{"request_id", tl_request.id}, {"what", what}});
      send_problem(res, ProblemError(ProblemCode::kInternal, "internal error"), req.path);
    });
    server.set_logger([this](const Request& req, const Response& res) { after(req, res); });
  }

  // Request id, CORS, OPTIONS, 405, and the checks of a body before httplib reads it.
  httplib::Server::HandlerResponse before_routing(const Request& req, Response& res) {
    begin_request(req, res);
    tl_request.routed = true;
    connection::headers_read(req.has_header("Content-Length") &&
                             req.get_header_value("Content-Length") != "0");
    add_cors(req, res);

    const Route* route = find_route(req.path);
    if (req.method == "OPTIONS") {
      res.status = route ? 204 : 404;
      if (route) res.set_header("Allow", allow_header(*route));
      if (route && !res.get_header_value("Access-Control-Allow-Origin").empty()) {
        res.set_header("Access-Control-Allow-Methods", allow_header(*route));
        res.set_header("Access-Control-Allow-Headers",
                       "Content-Type, Accept, Idempotency-Key, Last-Event-ID, X-Request-Id, "
                       "Range, If-Range");
        res.set_header("Access-Control-Max-Age", "600");
      }
      return httplib::Server::HandlerResponse::Handled;
    }
    try {
      if (!route && !served_method(req.method))
        throw ProblemError(ProblemCode::kNotImplemented,
                           req.method + " is served on no route of this server");
      if (route && !route_serves(*route, req.method)) {
        res.set_header("Allow", allow_header(*route));
        throw ProblemError(ProblemCode::kMethodNotAllowed,
                           req.method + " is not allowed on " + route->name +
                               "; allowed: " + allow_header(*route));
      }
      // httplib 0.11.4 answers every HEAD with Accept-Ranges: bytes unless told otherwise.
      if (route && !route->ranged && req.method == "HEAD") res.set_header("Accept-Ranges", "none");
      authenticate(req, res, route);
      check_body_framing(req);
      // A POST with neither Content-Length nor Transfer-Encoding has no body (RFC 9112
      // 6.3), but httplib 0.11.4 would wait for one until its read timeout: a route that
      // takes no body is answered here, before httplib tries to read.
      if (req.method == "POST" && !req.has_header("Content-Length") && route == &kJobCancel) {
        std::string id;
        find_route(req.path, &id);
        cancel_job(id, res);
        return httplib::Server::HandlerResponse::Handled;
      }
    } catch (const StoreUnavailable& e) {
      send_problem(res, store_problem(e), req.path);
      return httplib::Server::HandlerResponse::Handled;
    } catch (const ProblemError& e) {
      send_problem(res, e, req.path);
      // The body was not read: the connection cannot carry another request.
      res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  }

  // An id for the request (the client's X-Request-Id when it is a good one).
  void begin_request(const Request& req, Response& res) const {
    tl_request.armed = true;
    tl_request.start = std::chrono::steady_clock::now();
    tl_request.client = Client{};
    const std::string given = req.get_header_value("X-Request-Id");
    tl_request.id = good_request_id(given) ? given : new_request_id();
    res.set_header("X-Request-Id", tl_request.id);
  }

  // With --api-keys, every /v1 request names its key: 401 without a known one, 403 when
  // its role does not allow the route's action.
  void authenticate(const Request& req, Response& res, const Route* route) const {
    const std::shared_ptr<const ApiKeys> keys_now = current_keys();
    if (!keys_now->enabled() || req.path.rfind("/v1/", 0) != 0) return;
    const std::string token = bearer_token(req.get_header_value("Authorization"));
    const std::optional<Client> client = token.empty() ? std::nullopt : keys_now->find(token);
    if (!client) {
      res.set_header("WWW-Authenticate",
                     token.empty() ? "Bearer realm=\"buoyplan\""
                                   : "Bearer realm=\"buoyplan\", error=\"invalid_token\"");
      throw ProblemError(ProblemCode::kUnauthorized,
                         token.empty() ? "send the API key as Authorization: Bearer KEY"
                                       : "the API key is not known");
    }
    tl_request.client = *client;
    if (route && !role_allows(client->role, action_of(*route, req.method)))
      throw ProblemError(ProblemCode::kForbidden, "the key " + client->name + " has the role " +
                                                      to_string(client->role) + ", which may not " +
                                                      req.method + " " + route->name);
  }

  std::shared_ptr<const ApiKeys> current_keys() const {
    std::lock_guard<std::mutex> lock(keys_mutex);
    return keys;
  }

  // httplib 0.11.4 bounds a body only when it has a Content-Length: every other body is
  // refused here, before it is read.
  void check_body_framing(const Request& req) const {
    const bool chunked = req.has_header("Transfer-Encoding");
    const bool has_length = req.has_header("Content-Length");
    if (chunked || (takes_body(req) && !has_length))
      throw ProblemError(ProblemCode::kLengthRequired,
                         "send the body with a Content-Length header (at most " +
                             std::to_string(config.max_body_bytes) +
                             " bytes); Transfer-Encoding is not accepted");
    if (!has_length) return;
    const std::string length = req.get_header_value("Content-Length");
    for (std::size_t i = 1; i < req.get_header_value_count("Content-Length"); ++i)
      if (req.get_header_value("Content-Length", i) != length)
        throw ProblemError(ProblemCode::kBadRequest, "two different Content-Length headers");
    // Digits only (RFC 9110 8.6): strtoull would read "-1" as 2^64 - 1.
    if (length.empty() || length.find_first_not_of("0123456789") != std::string::npos)
      throw ProblemError(ProblemCode::kBadRequest,
                         "Content-Length must be a number of bytes, not \"" + length + "\"");
    const unsigned long long n = std::strtoull(length.c_str(), nullptr, 10);
    if (n > config.max_body_bytes)
      throw ProblemError(ProblemCode::kPayloadTooLarge, "the body has " + length +
                                                            " bytes; this server accepts at most " +
                                                            std::to_string(config.max_body_bytes));
    if (n == 0 && !takes_body(req)) return;
    const std::string encoding = req.get_header_value("Content-Encoding");
    if (!encoding.empty() && encoding != "identity")
      throw ProblemError(ProblemCode::kUnsupportedMediaType,
                         "Content-Encoding " + encoding + " is not accepted: send plain JSON");
    if (takes_body(req) && !is_json_media_type(req.get_header_value("Content-Type")))
      throw ProblemError(ProblemCode::kUnsupportedMediaType,
                         "Content-Type must be application/json, not \"" +
                             req.get_header_value("Content-Type") + "\"");
  }

  void add_cors(const Request& req, Response& res) const {
    const std::string origin = req.get_header_value("Origin");
    if (origin.empty() || config.cors_origins.empty()) return;
    bool any = false, listed = false;
    for (const std::string& o : config.cors_origins) {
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
  httplib::Server::HandlerResponse on_error(const Request& req, Response& res) const {
    if (!tl_request.armed) begin_request(req, res);
    if (!res.body.empty() || res.status == 204) return httplib::Server::HandlerResponse::Unhandled;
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
                           {"request_id", tl_request.id}}
                          .dump(),
                      "application/problem+json");
      return httplib::Server::HandlerResponse::Handled;
    }
    send_problem(res, ProblemError(code, detail), req.path);
    // A body cut short by a half-close: the client still reads, httplib would not write.
    if (code == ProblemCode::kBadRequest && tl_request.routed && !connection::client_connected())
      answer_half_closed(res);
    return httplib::Server::HandlerResponse::Handled;
  }

  static void answer_half_closed(const Response& res) {
    std::string text = "HTTP/1.1 400 Bad Request\r\nConnection: close\r\n";
    for (const auto& [name, value] : res.headers) text += name + ": " + value + "\r\n";
    text += "Content-Length: " + std::to_string(res.body.size()) + "\r\n\r\n" + res.body;
    connection::send_past_httplib(text);
  }

  // Why httplib could not read a request (its 400). After pre-routing only the body is
  // left: it ended early. Before, the request line or a header failed. httplib skips
  // malformed header lines, so once the request line was accepted, a client still
  // connected sent a header line over its length limit.
  static std::pair<ProblemCode, std::string> unreadable_request(const Request& req) {
    if (tl_request.routed)
      return {ProblemCode::kBadRequest, "the body ended before its Content-Length of " +
                                            req.get_header_value("Content-Length") + " bytes"};
    if (const std::string why = request_line_fault(req); !why.empty())
      return {ProblemCode::kBadRequest, "the request line could not be read: " + why};
    if (connection::client_connected())
      return {ProblemCode::kHeadersTooLarge,
              "a header line is over " + std::to_string(CPPHTTPLIB_HEADER_MAX_LENGTH) + " bytes"};
    return {ProblemCode::kBadRequest, "the headers could not be read"};
  }

  // What httplib 0.11.4's parse_request_line refused, or "" if it accepted the line. It
  // fills method, target and version from the first three words, then checks the method
  // (case-sensitive) and the version, and sets path only after both passed; last it
  // refuses a target of more than two '?'-separated parts (empty parts skipped).
  static std::string request_line_fault(const Request& req) {
    static const std::set<std::string> methods{"GET",     "HEAD",    "POST",  "PUT",   "DELETE",
                                               "CONNECT", "OPTIONS", "TRACE", "PATCH", "PRI"};
    if (req.version.empty()) return "it is not METHOD TARGET VERSION";
    if (!methods.count(req.method))
      return "unknown method \"" + req.method + "\" (methods are upper case)";
    if (req.version != "HTTP/1.1" && req.version != "HTTP/1.0")
      return "version " + req.version + " is not served; this server speaks HTTP/1.1";
    if (req.path.empty()) return "it is not METHOD TARGET VERSION, with a path";
    if (query_parts(req.target) > 2) return "the target has more than one '?'";
    return "";
  }

  static int query_parts(const std::string& target) {
    int parts = 0;
    for (std::size_t begin = 0; begin <= target.size();) {
      const std::size_t end = std::min(target.find('?', begin), target.size());
      if (end > begin) ++parts;
      begin = end + 1;
    }
    return parts;
  }

  // One log line and one metric per request.
  void after(const Request& req, const Response& res) {
    const Route* route = find_route(req.path);
    metrics.count_request(route ? route->name : "unmatched", res.status);
    Json fields = {{"method", req.method}, {"path", req.path}, {"status", res.status}};
    if (tl_request.armed) {
      fields["request_id"] = tl_request.id;
      if (!tl_request.client.name.empty()) fields["client"] = tl_request.client.name;
      fields["ms"] = std::round(std::chrono::duration<double, std::milli>(
                                    std::chrono::steady_clock::now() - tl_request.start)
                                    .count() *
                                1000) /
                     1000;
    }
    tl_request.armed = tl_request.routed = false;
    connection::answered();
    log::info("request", fields);
  }

  ProblemError store_problem(const StoreUnavailable& e) const {
    log::warn("store_unavailable", {{"request_id", tl_request.id}, {"reason", e.what()}});
    ProblemError problem(ProblemCode::kStoreUnavailable,
                         std::string("the job store cannot be reached: ") + e.what());
    problem.retry_after_s = config.retry_after_s;
    return problem;
  }

  // Wraps a handler: a ProblemError (or an unreachable store) becomes its problem+json.
  template <class F>
  httplib::Server::Handler handle(F f) {
    return [this, f](const Request& req, Response& res) {
      connection::body_read();
      try {
        f(req, res);
      } catch (const ProblemError& e) {
        send_problem(res, e, req.path);
      } catch (const StoreUnavailable& e) {
        send_problem(res, store_problem(e), req.path);
      }
    };
  }

  // --- routes -----------------------------------------------------------------------

  void add_routes() {
    const std::string job = "/v1/jobs/([^/]+)";
    server.Post("/v1/jobs", handle([this](const Request& q, Response& r) { submit(q, r); }));
    server.Get("/v1/jobs", handle([this](const Request& q, Response& r) { list(q, r); }));
    server.Get(job, handle([this](const Request& q, Response& r) { get_job(q, r); }));
    server.Delete(job, handle([this](const Request& q, Response& r) { remove(q, r); }));
    server.Get(job + "/result", handle([this](const Request& q, Response& r) { result(q, r); }));
    server.Get(job + "/result\\.([a-z-]+)", handle([this](const Request& q, Response& r) {
                 const std::optional<ResultFormat> format = format_from_name(q.matches[2].str());
                 if (!format)
                   throw ProblemError(ProblemCode::kNotFound,
                                      "no format " + q.matches[2].str() +
                                          "; formats: " + api::output_format_names());
                 send_result(q, *format, r);
               }));
    server.Get(job + "/events", handle([this](const Request& q, Response& r) {
                 find_job(q.matches[1], JobAction::kRead);
                 serve_events(streams, q.matches[1], q.get_header_value("Last-Event-ID"), r);
               }));
    server.Post(job + "/cancel", handle([this](const Request& q, Response& r) { cancel(q, r); }));
    server.Post("/v1/evaluate", handle([this](const Request& q, Response& r) { evaluate(q, r); }));
    server.Get("/healthz", [](const Request&, Response& r) {
      send_json(r, 200, {{"status", "ok"}});
    });
    server.Get("/readyz", handle([this](const Request& q, Response& r) { ready(q, r); }));
    server.Get("/metrics", handle([this](const Request&, Response& r) {
                 r.set_content(metrics.render(gauges()),
                               "text/plain; version=0.0.4; charset=utf-8");
               }));
    server.Get("/openapi.yaml", handle([](const Request& q, Response& r) {
                 send_ranged(q, r, openapi_yaml(), nullptr, "application/yaml");
               }));
    for (const char* pattern : {"/", "/docs", "/ui/.+"})
      server.Get(pattern, handle([](const Request& q, Response& r) { web_asset(q, r); }));
  }

  // GET /, /docs, /ui/NAME: the embedded page and reference. no-cache: a new binary's page is
  // picked up at once (the browser revalidates; the files are small but for the reference's).
  static void web_asset(const Request& req, Response& res) {
    const WebAsset asset = find_web_asset(req.path);
    if (!asset.media_type) throw ProblemError(ProblemCode::kNotFound, "no file " + req.path);
    res.set_header("Cache-Control", "no-cache");
    send_ranged(req, res, asset.body, nullptr, asset.media_type);
  }

  // The whole body (200), or the one range the request asks for (206), or 416 with
  // Content-Range: bytes */LENGTH (byte_range.h). A part goes through a content provider,
  // which httplib neither copies nor compresses (a compressed part would not be the bytes
  // Content-Range names). owner keeps a body that is not static alive until it is sent.
  static void send_ranged(const Request& req, Response& res, std::string_view body,
                          std::shared_ptr<const std::string> owner, const char* media_type,
                          const std::string& etag = "") {
    res.set_header("Accept-Ranges", "bytes");
    const RangeAnswer range = answer_range(
        {req.get_header_value("Range"), req.get_header_value("If-Range"), etag}, body.size());
    if (range.kind == RangeAnswer::kWhole) {
      res.status = 200;
      res.set_content(body.data(), body.size(), media_type);
      return;
    }
    res.set_header("Content-Range", content_range(range, body.size()));
    if (range.kind == RangeAnswer::kUnsatisfiable) {
      res.headers.erase("Cache-Control");  // the error is not the representation
      throw ProblemError(ProblemCode::kRangeNotSatisfiable,
                         "Range " + req.get_header_value("Range") + " starts past the end of the " +
                             std::to_string(body.size()) + " bytes");
    }
    res.status = 206;
    const std::string_view part = body.substr(range.first, range.length);
    res.set_content_provider(
        part.size(), media_type,
        [part, owner](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
          return sink.write(part.data() + offset, length);
        });
  }

  Json job_json(const JobRecord& job) const {
    return job_to_json(job,
                       job.state == JobState::kQueued ? jobs.queue_position(job.id) : std::nullopt);
  }

  // The job with its result text (with_texts), or as its status only; a job of another
  // client is not found.
  JobRecord find_job(const std::string& id, JobAction action, bool with_texts = false) const {
    const std::optional<JobRecord> job = with_texts ? jobs.get(id) : jobs.status(id);
    if (!job || !may_see_job(tl_request.client, action, job->owner))
      throw ProblemError(ProblemCode::kNotFound, "no job " + id);
    return *job;
  }

  // POST /v1/jobs
  void submit(const Request& req, Response& res) {
    std::string key = req.get_header_value("Idempotency-Key");
    if (key.size() >= 2 && key.front() == '"' && key.back() == '"')
      key = key.substr(1, key.size() - 2);
    if (req.has_header("Idempotency-Key")) {
      bool good = !key.empty() && key.size() <= 255;
      for (char c : key) good = good && c > ' ' && c < 127;
      if (!good)
        throw bad_parameter("Idempotency-Key", "must be 1 to 255 visible ASCII characters");
    }
    const Json body = parse_scenario_body(req.body, limits);
    const AdmittedScenario admitted = admit_scenario(body, limits);
    SubmitRequest request;
    request.scenario = admitted.canonical;
    request.scenario_hash = admitted.hash;
    // Each client's keys are its own: another's key neither replays nor blocks its job.
    request.idempotency_key =
        key.empty() || tl_request.client.name.empty() ? key : tl_request.client.name + " " + key;
    request.owner = tl_request.client.name;
    request.body_hash = fingerprint(body.dump(-1, ' ', false, Json::error_handler_t::replace));
    const SubmitResult submitted = jobs.submit(request);
    res.set_header("Location", "/v1/jobs/" + submitted.job.id);
    if (submitted.kind == SubmitKind::kReplayed) res.set_header("Idempotent-Replayed", "true");
    res.set_header("Retry-After", kPollAfterSeconds);
    // A worker may have taken it meanwhile: answer with the job as it is now.
    send_json(res, 202, job_json(jobs.status(submitted.job.id).value_or(submitted.job)));
  }

  // GET /v1/jobs?limit=&cursor=&state=
  void list(const Request& req, Response& res) {
    std::size_t limit = kDefaultPageSize;
    if (req.has_param("limit")) {
      const std::string text = req.get_param_value("limit");
      char* end = nullptr;
      const long n = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || n < 1 || n > static_cast<long>(kMaxPageSize))
        throw bad_parameter("limit",
                            "must be an integer in [1, " + std::to_string(kMaxPageSize) + "]");
      limit = static_cast<std::size_t>(n);
    }
    std::optional<std::uint64_t> before;
    if (req.has_param("cursor")) {
      const std::string text = req.get_param_value("cursor");
      // strtoull takes "-1" and saturates past 2^64 - 1: only digits, in range, are a cursor.
      errno = 0;
      const unsigned long long n = std::strtoull(text.c_str(), nullptr, 10);
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
          errno == ERANGE || n == 0)
        throw bad_parameter("cursor", "must be a next_cursor of an earlier page");
      before = n;
    }
    std::optional<JobState> state;
    if (req.has_param("state")) {
      state = job_state_from_string(req.get_param_value("state"));
      if (!state)
        throw bad_parameter("state", "must be queued, running, succeeded, failed or cancelled");
    }
    const JobPage page = tl_request.client.role == ClientRole::kSubmit
                             ? own_jobs(limit, before, state)
                             : jobs.list(limit, before, state);
    Json items = Json::array();
    for (const JobRecord& job : page.jobs) items.push_back(job_json(job));
    send_json(res, 200,
              {{"jobs", std::move(items)},
               {"next_cursor", page.next ? Json(std::to_string(*page.next)) : Json(nullptr)}});
  }

  // A page of the client's own jobs: pages of every job, filtered, at most kScanPages of
  // them per request (then next points past what was scanned).
  JobPage own_jobs(std::size_t limit, std::optional<std::uint64_t> before,
                   std::optional<JobState> state) const {
    constexpr int kScanPages = 20;
    JobPage out;
    for (int scanned = 0; scanned < kScanPages; ++scanned) {
      const JobPage page = jobs.list(kMaxPageSize, before, state);
      for (const JobRecord& job : page.jobs) {
        if (job.owner != tl_request.client.name) continue;
        out.jobs.push_back(job);
        if (out.jobs.size() == limit) {
          out.next = job.sequence;
          return out;
        }
      }
      if (!page.next) return out;
      before = out.next = page.next;
    }
    return out;
  }

  // GET /v1/jobs/{id}?wait=S: long-polls up to S seconds (at most max_wait) for the end.
  void get_job(const Request& req, Response& res) {
    const std::string id = req.matches[1];
    const std::optional<double> wait = wait_parameter(req);
    JobRecord job = find_job(id, JobAction::kRead);
    if (wait && *wait > 0 && !is_terminal(job.state)) {
      // Each long-poll holds a server thread: beyond max_waiters, answer at once.
      struct Slot {
        std::atomic<int>& count;
        ~Slot() { --count; }
      } slot{waiters};
      if (++waiters <= config.max_waiters) {
        const double seconds = std::min(*wait, config.max_wait_s);
        const auto deadline =
            SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                     std::chrono::duration<double>(seconds));
        const std::optional<JobRecord> waited = wait_while_connected(id, deadline);
        if (!waited) throw ProblemError(ProblemCode::kNotFound, "job " + id + " was deleted");
        job = *waited;
      }
    }
    send_json(res, 200, job_json(job));
  }

  // jobs.wait in slices: a client that hangs up frees its slot within one.
  std::optional<JobRecord> wait_while_connected(const std::string& id,
                                                SteadyClock::time_point deadline) {
    constexpr auto kSlice = std::chrono::milliseconds(250);
    for (;;) {
      std::optional<JobRecord> job = jobs.wait(id, std::min(deadline, SteadyClock::now() + kSlice));
      if (!job || is_terminal(job->state) || SteadyClock::now() >= deadline ||
          !connection::client_connected())
        return job;
    }
  }

  // DELETE /v1/jobs/{id}
  void remove(const Request& req, Response& res) {
    find_job(req.matches[1], JobAction::kChange);
    jobs.remove(req.matches[1]);
    res.status = 204;
  }

  // POST /v1/jobs/{id}/cancel
  void cancel(const Request& req, Response& res) { cancel_job(req.matches[1], res); }
  void cancel_job(const std::string& id, Response& res) {
    find_job(id, JobAction::kChange);
    const JobRecord job = jobs.cancel(id);
    if (!is_terminal(job.state)) res.set_header("Retry-After", kPollAfterSeconds);
    send_json(res, is_terminal(job.state) ? 200 : 202, job_json(job));
  }

  // GET /v1/jobs/{id}/result: the plan document. One media type per operation, so typed
  // clients read a Plan: another format asked for by ?format= or Accept is a 303 to its own
  // operation, /result.NAME, with the same query.
  void result(const Request& req, Response& res) {
    std::optional<ResultFormat> format;
    if (req.has_param("format")) {
      format = format_from_name(req.get_param_value("format"));
      if (!format) throw bad_parameter("format", "must be " + api::output_format_names());
    }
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
    send_result(req, *format, res);
  }

  // GET /v1/jobs/{id}/result.NAME: the formats of api/output_formats.h. A finished job's
  // result never changes: it has an ETag, is immutable, and If-None-Match answers 304.
  void send_result(const Request& req, const ResultFormat& format, Response& res) {
    const api::WaypointOptions waypoints = waypoint_parameters(req);
    const JobRecord job = find_job(req.matches[1], JobAction::kRead, true);
    if (!is_terminal(job.state))
      throw ProblemError(ProblemCode::kJobNotFinished,
                         "job " + job.id + " is " + to_string(job.state) +
                             "; wait with GET /v1/jobs/" + job.id + "?wait=30");
    if (!job.result)
      throw ProblemError(ProblemCode::kNoResult,
                         "job " + job.id + " " + to_string(job.state) + " without a plan" +
                             (job.error ? ": " + job.error->message : std::string()));
    RenderedResult rendered = render_result(format, *job.result, waypoints);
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
      res.set_header("Content-Disposition",
                     "inline; filename=\"" + job.id + "." + format.format().extension + "\"");
    auto body = std::make_shared<const std::string>(std::move(rendered.body));
    send_ranged(req, res, *body, body, rendered.media_type.c_str(), tag);
  }

  static bool etag_matches(const std::string& if_none_match, const std::string& tag) {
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

  // POST /v1/evaluate
  void evaluate(const Request& req, Response& res) {
    EvaluateChild child;
    child.memory_limit_bytes = config.job_memory_limit_bytes;
    send_json(res, 200, evaluate_in_child(req.body, limits, child));
  }

  // GET /readyz: the store answers, workers available, queue room, not shutting down.
  void ready(const Request&, Response& res) {
    Json reasons = Json::array();
    if (!jobs.accepting()) reasons.push_back("shutting down");
    std::optional<std::size_t> depth;
    if (const std::string store = jobs.store_health(); !store.empty()) {
      reasons.push_back("store unavailable: " + store);
    } else {
      try {
        depth = jobs.queue_depth();
      } catch (const StoreUnavailable& e) {
        reasons.push_back(std::string("store unavailable: ") + e.what());
      }
    }
    // Workers of a shared store may be anywhere: only a memory store needs its own.
    if (workers.size() < 1 && !jobs.shared_store()) reasons.push_back("no workers");
    if (depth && *depth >= jobs.queue_capacity()) reasons.push_back("queue full");
    const bool ok = reasons.empty();
    send_json(res, ok ? 200 : 503,
              {{"status", ok ? "ready" : "not_ready"},
               {"reasons", reasons},
               {"workers", workers.size()},
               {"busy_workers", workers.busy()},
               {"queue_depth", depth ? Json(*depth) : Json(nullptr)},
               {"queue_capacity", jobs.queue_capacity()}});
  }

  Gauges gauges() const {
    Gauges g;
    g.jobs = jobs.counts();
    g.queue_depth = jobs.queue_depth();
    g.queue_capacity = jobs.queue_capacity();
    g.workers = static_cast<std::size_t>(workers.size());
    g.busy_workers = static_cast<std::size_t>(workers.busy());
    g.sse_streams = static_cast<std::size_t>(std::max(0, streams.open.load()));
    g.waiters = static_cast<std::size_t>(std::max(0, waiters.load()));
    g.shutting_down = !jobs.accepting();
    g.connections_max = static_cast<std::size_t>(config.max_connections);
    if (const ConnectionGuard* guard = connection_guard) g.connections = guard->counts();
    return g;
  }
};

HttpServer::HttpServer(const Config& config, JobManager& jobs, WorkerPool& workers,
                       Metrics& metrics, ApiKeys keys)
    : impl_(std::make_unique<Impl>(config, jobs, workers, metrics, std::move(keys))) {}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  const Config& c = impl_->config;
  const int port = c.port == 0 ? impl_->server.bind_to_any_port(c.host)
                   : impl_->server.bind_to_port(c.host, c.port) ? c.port
                                                                : -1;
  if (port >= 0 && !set_listen_backlog(impl_->listen_socket, c.listen_backlog)) return -1;
  return port;
}

bool HttpServer::run() { return impl_->server.listen_after_bind(); }

void HttpServer::replace_api_keys(ApiKeys keys) {
  auto replacement = std::make_shared<const ApiKeys>(std::move(keys));
  std::lock_guard<std::mutex> lock(impl_->keys_mutex);
  impl_->keys = std::move(replacement);
}

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace buoyplan::service
