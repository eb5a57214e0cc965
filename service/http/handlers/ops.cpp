// Operations: GET /healthz, /readyz, /metrics, /openapi.yaml, and the embedded page and
// reference (/, /docs, /ui/...).
#include <httplib.h>

#include "service/http/handlers/handlers.h"
#include "service/http/http_limits.h"
#include "service/http/openapi_spec.h"
#include "service/http/respond.h"
#include "service/http/web_assets.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

Gauges gauges(const HandlerContext& context) {
  const JobManager& jobs = context.jobs;
  Gauges g;
  g.jobs = jobs.counts();
  g.queue_depth = jobs.queue_depth();
  g.queue_capacity = jobs.queue_capacity();
  g.workers = static_cast<std::size_t>(context.workers.size());
  g.busy_workers = static_cast<std::size_t>(context.workers.busy());
  g.sse_streams = static_cast<std::size_t>(std::max(0, context.streams.open.load()));
  g.waiters = static_cast<std::size_t>(std::max(0, context.waiters.load()));
  g.shutting_down = !jobs.accepting();
  g.connections_max = static_cast<std::size_t>(context.config.max_connections);
  if (const ConnectionGuard* guard = context.connection_guard) g.connections = guard->counts();
  return g;
}

}  // namespace

void get_health(HandlerContext&, const httplib::Request&, httplib::Response& res,
                const PathParams&) {
  send_json(res, 200, {{"status", "ok"}});
}

// Ready: the store answers, workers available, queue room, not shutting down.
void get_readiness(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                   const PathParams&) {
  JobManager& jobs = context.jobs;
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
  if (context.workers.size() < 1 && !jobs.shared_store()) reasons.push_back("no workers");
  if (depth && *depth >= jobs.queue_capacity()) reasons.push_back("queue full");
  const bool ok = reasons.empty();
  send_json(res, ok ? 200 : 503,
            {{"status", ok ? "ready" : "not_ready"},
             {"reasons", reasons},
             {"workers", context.workers.size()},
             {"busy_workers", context.workers.busy()},
             {"queue_depth", depth ? Json(*depth) : Json(nullptr)},
             {"queue_capacity", jobs.queue_capacity()}});
}

void get_metrics(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                 const PathParams&) {
  res.set_content(context.metrics.render(gauges(context)),
                  "text/plain; version=0.0.4; charset=utf-8");
}

void get_openapi(HandlerContext&, const httplib::Request& req, httplib::Response& res,
                 const PathParams&) {
  send_ranged(req, res, openapi_yaml(), nullptr, "application/yaml");
}

// no-cache: a new binary's page is picked up at once (the browser revalidates; the files are
// small but for the reference's).
void get_web_asset(HandlerContext&, const httplib::Request& req, httplib::Response& res,
                   const PathParams&) {
  const WebAsset asset = find_web_asset(req.path);
  if (!asset.media_type) throw ProblemError(ProblemCode::kNotFound, "no file " + req.path);
  res.set_header("Cache-Control", "no-cache");
  send_ranged(req, res, asset.body, nullptr, asset.media_type);
}

}  // namespace buoyplan::service
