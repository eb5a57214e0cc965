// The handlers of the routes (routes.cpp names each in its row), and what they share. Each
// reads its typed parameters (params.h), calls the job manager or the evaluator, and
// answers; a ProblemError it throws becomes the request's problem+json (server.cpp).
#pragma once

#include <atomic>

#include <nlohmann/json.hpp>

#include "service/app/config.h"
#include "service/app/metrics.h"
#include "service/app/wiring.h"
#include "service/exec/worker_pool.h"
#include "service/http/events.h"
#include "service/http/routes.h"
#include "service/jobs/admission.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {

class ConnectionGuard;

struct HandlerContext {
  HandlerContext(const Config& c, JobManager& j, WorkerPool& w, Metrics& m)
      : config(c), jobs(j), workers(w), metrics(m) {}

  const Config& config;
  JobManager& jobs;
  WorkerPool& workers;
  Metrics& metrics;
  EventStreams streams{config, jobs};
  std::atomic<int> waiters{0};  // long-polls (GET /v1/jobs/{id}?wait=) now
  std::atomic<int> replans{0};  // POST /v1/jobs/{id}/replan running now
  const AdmissionLimits limits = admission_limits(config);
  // Set when httplib makes its task queue; /metrics reads its counts.
  std::atomic<const ConnectionGuard*> connection_guard{nullptr};
};

// The job with its result text (with_texts), or as its status only; a job of another
// client is not found (404, as if it did not exist).
JobRecord find_job(const HandlerContext& context, const std::string& id, JobAction action,
                   bool with_texts = false);

// handlers/jobs.cpp
void list_jobs(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void submit_job(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_job(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_job_scenario(HandlerContext&, const httplib::Request&, httplib::Response&,
                      const PathParams&);
void list_job_replans(HandlerContext&, const httplib::Request&, httplib::Response&,
                      const PathParams&);
void delete_job(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void cancel_job(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
// handlers/results.cpp
void get_result(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_result_in_format(HandlerContext&, const httplib::Request&, httplib::Response&,
                          const PathParams&);
// handlers/replan.cpp
void replan_job(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void replan_job_in_format(HandlerContext&, const httplib::Request&, httplib::Response&,
                          const PathParams&);
// handlers/events.cpp
void stream_job_events(HandlerContext&, const httplib::Request&, httplib::Response&,
                       const PathParams&);
// handlers/evaluate.cpp
void evaluate(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
// handlers/ops.cpp
void get_health(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_readiness(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_metrics(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_openapi(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);
void get_web_asset(HandlerContext&, const httplib::Request&, httplib::Response&, const PathParams&);

}  // namespace buoyplan::service
