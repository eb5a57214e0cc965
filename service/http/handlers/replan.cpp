// POST /v1/jobs/{id}/replan and /v1/jobs/{id}/replan.{format}: the rest of a finished
// cyclical job's mission from the aircraft's state and the measured wind (solver/replan.h),
// answered synchronously within the request's deadline, and kept on the job (GET
// /v1/jobs/{id}/replans lists them, from any replica).
//
// It runs here, on the request's HTTP thread, not in a solver process: a replan re-times the
// job's lap and calls no Ipopt, so the rule that Ipopt stays out of the HTTP process holds,
// and a child's start would cost more than the replan itself. --max-replans bounds the cores
// it takes; one more is refused at once rather than answered late.
// Eigen before httplib.h, whose <resolv.h> breaks it (TOOLCHAIN.md).
#include "api/replan_json.h"
#include "api/scenario_json.h"
#include "solver/replan.h"

#include <httplib.h>

#include <chrono>

#include "service/http/formats.h"
#include "service/http/handlers/handlers.h"
#include "service/http/params.h"
#include "service/http/respond.h"
#include "service/app/log.h"
#include "service/jobs/admission.h"

namespace buoyplan::service {
namespace {

// One of --max-replans, held for the replan's length.
class ReplanSlot {
 public:
  explicit ReplanSlot(HandlerContext& context) : context_(context) {
    if (++context_.replans <= context_.config.max_replans) return;
    --context_.replans;
    context_.metrics.count_replan_refused();
    ProblemError busy(ProblemCode::kReplanBusy,
                      "all " + std::to_string(context_.config.max_replans) +
                          " replan slots are taken; retry after a second");
    // A replan lasts about its deadline (100 ms by default): a second is enough.
    busy.retry_after_s = 1;
    throw busy;
  }
  ~ReplanSlot() { --context_.replans; }
  ReplanSlot(const ReplanSlot&) = delete;
  ReplanSlot& operator=(const ReplanSlot&) = delete;

 private:
  HandlerContext& context_;
};

// The job's scenario and plan document, when it has a plan to fly. That it is cyclical is the
// replan's to say (replan_problems: 422 at /mission/type), with the request's other problems.
struct FlownJob {
  Scenario scenario;
  api::Json plan_document;
  FlownPlan plan;
};

FlownJob flown_job(const HandlerContext& context, const std::string& id) {
  const JobRecord job = find_job(context, id, JobAction::kChange, true);
  if (!is_terminal(job.state))
    throw ProblemError(ProblemCode::kJobNotFinished,
                       "job " + job.id + " is " + to_string(job.state) +
                           "; wait with GET /v1/jobs/" + job.id + "?wait=30, then replan");
  if (!job.result || job.state != JobState::kSucceeded)
    throw ProblemError(ProblemCode::kNoResult, "job " + job.id + " " + to_string(job.state) +
                                                   " without a plan to re-plan" +
                                                   (job.error ? ": " + job.error->message
                                                              : std::string()));
  // Both were written by this service: a failure to read them back is a bug (500).
  FlownJob flown{api::parse_scenario(api::Json::parse(*job.scenario)),
                 api::Json::parse(*job.result), {}};
  flown.plan = api::parse_plan(flown.plan_document, flown.scenario.buoys.size());
  if (flown.plan.trajectory.q.empty())
    throw ProblemError(ProblemCode::kNoResult, "job " + job.id + "'s plan is " +
                                                   job.plan_status + ", with no lap to re-plan");
  return flown;
}

api::ReplanInput replan_input(const api::Json& body, const FlownJob& job) {
  try {
    return api::parse_replan_request(body, job.scenario, job.plan_document);
  } catch (const api::InvalidInput& e) {
    throw ProblemError(ProblemCode::kValidationFailed, "the replan request is invalid",
                       field_errors(e.errors));
  }
}

// The answer is the aircraft's, recorded or not: a store that fails here is logged, and
// the replan answered all the same.
void record_replan(HandlerContext& context, const std::string& id, const api::Json& request,
                   std::string plan) {
  try {
    context.jobs.record_replan(
        id, request.dump(-1, ' ', false, api::Json::error_handler_t::replace), std::move(plan));
  } catch (const StoreUnavailable& e) {
    log::warn("replan_not_recorded", {{"job_id", id}, {"reason", e.what()}});
  }
}

void send_replan(HandlerContext& context, const httplib::Request& req, const std::string& id,
                 const ResultFormat& format, httplib::Response& res) {
  // The deadline counts from the request's arrival, not from the handler's start.
  const auto arrival = current_request().start;
  const api::WaypointOptions waypoints = waypoint_query(req);
  ReplanSlot slot(context);
  const FlownJob job = flown_job(context, id);
  const api::Json body = parse_body(req.body);
  const api::ReplanInput input = replan_input(body, job);
  const Deadline deadline =
      arrival + std::chrono::duration_cast<Deadline::duration>(
                    std::chrono::duration<double, std::milli>(input.deadline_ms));
  const Replan rest = replan(job.scenario, job.plan, input.request, deadline);
  const api::Json answer = api::replan_to_json(rest, input, job.plan_document);
  std::string plan = answer.dump(-1, ' ', false, api::Json::error_handler_t::replace);
  RenderedResult rendered = render_result(format, plan, waypoints);
  record_replan(context, id, body, std::move(plan));
  context.metrics.count_replan(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - arrival).count());
  res.set_header("Cache-Control", "no-store");
  res.status = 200;
  res.set_content(std::move(rendered.body), rendered.media_type.c_str());
}

}  // namespace

void replan_job(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
                const PathParams& params) {
  send_replan(context, req, params["id"], ResultFormat(api::output_formats().front()), res);
}

// The formats of api/output_formats.h, by name, as /result.{format} offers them.
void replan_job_in_format(HandlerContext& context, const httplib::Request& req,
                          httplib::Response& res, const PathParams& params) {
  send_replan(context, req, params["id"], format_in_path(params["format"]), res);
}

}  // namespace buoyplan::service
