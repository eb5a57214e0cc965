#include "service/jobs/job_json.h"

#include <cmath>

#include "service/app/log.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

Json time_or_null(const std::optional<WallClock::time_point>& t) {
  return t ? Json(log::timestamp(*t)) : Json(nullptr);
}

Json finite_or_null(std::optional<double> x) {
  return x && std::isfinite(*x) ? Json(*x) : Json(nullptr);
}

}  // namespace

Json progress_to_json(const JobProgress& p) {
  Json out = {{"phase", p.phase},
              {"iteration", p.iteration},
              {"best_energy_J", finite_or_null(p.best_energy_J)},
              {"elapsed_s", std::isfinite(p.elapsed_s) ? p.elapsed_s : 0.0}};
  if (p.children) out["children"] = {{"done", p.children->done}, {"total", p.children->total}};
  return out;
}

Json job_to_json(const JobRecord& job, std::optional<std::size_t> queue_position) {
  const std::string self = "/v1/jobs/" + job.id;
  Json out = {
      {"id", job.id},
      {"name", job.name.empty() ? Json(nullptr) : Json(job.name)},
      {"state", to_string(job.state)},
      {"parent", job.parent.empty() ? Json(nullptr) : Json(job.parent)},
      {"created_at", log::timestamp(job.created_at)},
      {"started_at", time_or_null(job.started_at)},
      {"finished_at", time_or_null(job.finished_at)},
      {"progress", job.progress ? progress_to_json(*job.progress) : Json(nullptr)},
      {"error", job.error ? Json{{"code", job.error->code}, {"message", job.error->message}}
                          : Json(nullptr)},
      {"cancel_requested", job.cancel_requested},
      {"cached", job.cached},
      {"attempts", job.attempts},
      {"result_available", static_cast<bool>(job.result)},
      {"plan_status", job.result ? Json(job.plan_status) : Json(nullptr)},
      {"energy_J", job.result ? finite_or_null(job.energy_J) : Json(nullptr)},
      {"links",
       {{"self", self},
        {"result", self + "/result"},
        {"events", self + "/events"},
        {"cancel", self + "/cancel"},
        {"scenario", self + "/scenario"},
        {"replans", self + "/replans"}}},
  };
  out["queue_position"] =
      job.state == JobState::kQueued && queue_position ? Json(*queue_position) : Json(nullptr);
  return out;
}

Json replans_to_json(const std::vector<ReplanRecord>& replans) {
  Json out = Json::array();
  // Both texts were written by this service as JSON: a failure to read them is a bug.
  for (const ReplanRecord& r : replans)
    out.push_back({{"index", r.index},
                   {"received_at", log::timestamp(r.received_at)},
                   {"request", r.request ? Json::parse(*r.request) : Json(nullptr)},
                   {"plan", r.plan ? Json::parse(*r.plan) : Json(nullptr)}});
  return out;
}

Json job_to_json(const JobRecord& job, const JobManager& jobs) {
  return job_to_json(job,
                     job.state == JobState::kQueued ? jobs.queue_position(job.id) : std::nullopt);
}

}  // namespace buoyplan::service
