// POST, GET /v1/jobs; GET, DELETE /v1/jobs/{id}; POST /v1/jobs/{id}/cancel; GET
// /v1/jobs/{id}/scenario and /v1/jobs/{id}/replans.
#include <httplib.h>

#include "service/http/handlers/handlers.h"
#include "service/http/http_limits.h"
#include "service/http/params.h"
#include "service/http/respond.h"
#include "service/jobs/job_json.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

// Retry-After of a 202: a job is worth polling again after about a second.
constexpr const char* kPollAfterSeconds = "1";

// The Idempotency-Key header (quotes around it dropped), checked; "" when none is sent.
std::string idempotency_key(const httplib::Request& req) {
  std::string key = req.get_header_value("Idempotency-Key");
  if (key.size() >= 2 && key.front() == '"' && key.back() == '"')
    key = key.substr(1, key.size() - 2);
  if (req.has_header("Idempotency-Key")) {
    bool good = !key.empty() && key.size() <= 255;
    for (char c : key) good = good && c > ' ' && c < 127;
    if (!good) throw bad_parameter("Idempotency-Key", "must be 1 to 255 visible ASCII characters");
  }
  return key;
}

// A page of the jobs a client may list (a submitter its own), of one parent when asked:
// pages of every job, filtered, at most kScanPages of them per request (then next points
// past what was scanned).
JobPage filtered_jobs(const JobManager& jobs, const JobListQuery& query, bool own_only) {
  constexpr int kScanPages = 20;
  const std::string& owner = current_request().client.name;
  std::optional<std::uint64_t> before = query.before;
  JobPage out;
  for (int scanned = 0; scanned < kScanPages; ++scanned) {
    const JobPage page = jobs.list(JobListQuery::kMaxLimit, before, query.state);
    for (const JobRecord& job : page.jobs) {
      if ((own_only && job.owner != owner) || (!query.parent.empty() && job.parent != query.parent))
        continue;
      out.jobs.push_back(job);
      if (out.jobs.size() == query.limit) {
        out.next = job.sequence;
        return out;
      }
    }
    if (!page.next) return out;
    before = out.next = page.next;
  }
  return out;
}

}  // namespace

JobRecord find_job(const HandlerContext& context, const std::string& id, JobAction action,
                   bool with_texts) {
  const std::optional<JobRecord> job = with_texts ? context.jobs.get(id) : context.jobs.status(id);
  if (!job || !may_see_job(current_request().client, action, job->owner))
    throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  return *job;
}

void submit_job(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
                const PathParams&) {
  const std::string key = idempotency_key(req);
  // A query parameter, not a field: the canonical scenario (the result cache's key) stays
  // the same whatever the job is called.
  const std::string name = job_name_query(req, context.config.max_job_name_bytes);
  const Json body = parse_scenario_body(req.body, context.limits);
  const AdmittedScenario admitted = admit_scenario(body, context.limits);
  const std::string& client = current_request().client.name;
  SubmitRequest request;
  request.scenario = admitted.canonical;
  request.scenario_hash = admitted.hash;
  // Each client's keys are its own: another's key neither replays nor blocks its job.
  request.idempotency_key = key.empty() || client.empty() ? key : client + " " + key;
  request.owner = client;
  request.name = name;
  // The name is part of what a replay must repeat (a named body hashes with its name).
  const std::string body_text = body.dump(-1, ' ', false, Json::error_handler_t::replace);
  request.body_hash = fingerprint(name.empty() ? body_text : name + '\n' + body_text);
  const SubmitResult submitted = context.jobs.submit(request);
  res.set_header("Location", "/v1/jobs/" + submitted.job.id);
  if (submitted.kind == SubmitKind::kReplayed) res.set_header("Idempotent-Replayed", "true");
  res.set_header("Retry-After", kPollAfterSeconds);
  // A worker may have taken it meanwhile: answer with the job as it is now.
  send_json(
      res, 202,
      job_to_json(context.jobs.status(submitted.job.id).value_or(submitted.job), context.jobs));
}

void list_jobs(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
               const PathParams&) {
  const JobListQuery query = job_list_query(req);
  const bool own_only = current_request().client.role == ClientRole::kSubmit;
  const JobPage page = own_only || !query.parent.empty()
                           ? filtered_jobs(context.jobs, query, own_only)
                           : context.jobs.list(query.limit, query.before, query.state);
  Json items = Json::array();
  for (const JobRecord& job : page.jobs) items.push_back(job_to_json(job, context.jobs));
  send_json(res, 200,
            {{"jobs", std::move(items)},
             {"next_cursor", page.next ? Json(std::to_string(*page.next)) : Json(nullptr)}});
}

// ?wait=S long-polls up to S seconds (at most max_wait) for the end.
void get_job(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
             const PathParams& params) {
  const std::string& id = params["id"];
  const std::optional<double> wait = wait_query(req);
  JobRecord job = find_job(context, id, JobAction::kRead);
  if (wait && *wait > 0 && !is_terminal(job.state)) {
    // Each long-poll holds a server thread: beyond max_waiters, answer at once.
    struct Slot {
      std::atomic<int>& count;
      ~Slot() { --count; }
    } slot{context.waiters};
    if (++context.waiters <= context.config.max_waiters) {
      const double seconds = std::min(*wait, context.config.max_wait_s);
      const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                     std::chrono::duration<double>(seconds));
      // A client that hangs up frees its slot within one slice of the wait.
      const std::optional<JobRecord> waited =
          context.jobs.wait(id, deadline, std::nullopt, connection::client_connected);
      if (!waited) throw ProblemError(ProblemCode::kNotFound, "job " + id + " was deleted");
      job = *waited;
    }
  }
  send_json(res, 200, job_to_json(job, context.jobs));
}

void get_job_scenario(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                      const PathParams& params) {
  const JobRecord job = find_job(context, params["id"], JobAction::kRead, true);
  if (!job.scenario)
    throw ProblemError(ProblemCode::kNotFound, "job " + job.id + " has no scenario");
  res.status = 200;
  res.set_content(*job.scenario, "application/json");
}

void list_job_replans(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                      const PathParams& params) {
  const JobRecord job = find_job(context, params["id"], JobAction::kRead, true);
  send_json(res, 200, {{"replans", replans_to_json(job.replans)}});
}

void delete_job(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                const PathParams& params) {
  find_job(context, params["id"], JobAction::kChange);
  context.jobs.remove(params["id"]);
  res.status = 204;
}

void cancel_job(HandlerContext& context, const httplib::Request&, httplib::Response& res,
                const PathParams& params) {
  find_job(context, params["id"], JobAction::kChange);
  const JobRecord job = context.jobs.cancel(params["id"]);
  if (!is_terminal(job.state)) res.set_header("Retry-After", kPollAfterSeconds);
  send_json(res, is_terminal(job.state) ? 200 : 202, job_to_json(job, context.jobs));
}

}  // namespace buoyplan::service
