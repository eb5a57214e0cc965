#include "service/store/redis/codec.h"

#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;
using redis::to_ms;

WallClock::time_point from_ms(std::int64_t ms) {
  return WallClock::time_point(std::chrono::milliseconds(ms));
}

Json time_or_null(const std::optional<WallClock::time_point>& t) {
  return t ? Json(to_ms(*t)) : Json(nullptr);
}
std::optional<WallClock::time_point> time_from(const Json& j) {
  if (!j.is_number_integer()) return std::nullopt;
  return from_ms(j.get<std::int64_t>());
}

// Stands for a result text a snapshot leaves out (JobStore::changes).
const std::shared_ptr<const std::string> kResultLeftOut = std::make_shared<const std::string>();

Json progress_to_json(const JobProgress& p) {
  Json out = {{"phase", p.phase},
              {"iteration", p.iteration},
              {"best_energy_J", p.best_energy_J ? Json(*p.best_energy_J) : Json(nullptr)},
              {"elapsed_s", p.elapsed_s}};
  if (p.children) out["children"] = {{"done", p.children->done}, {"total", p.children->total}};
  return out;
}

JobProgress progress_from_json(const Json& p) {
  JobProgress progress;
  progress.phase = p.at("phase").get<std::string>();
  progress.iteration = p.at("iteration").get<int>();
  if (p.at("best_energy_J").is_number()) progress.best_energy_J = p["best_energy_J"].get<double>();
  progress.elapsed_s = p.at("elapsed_s").get<double>();
  if (p.contains("children"))
    progress.children = ChildCount{p["children"].at("done").get<int>(),
                                   p["children"].at("total").get<int>()};
  return progress;
}

}  // namespace

std::string record_to_meta(const JobRecord& j) {
  Json out = {{"id", j.id},
              {"sequence", j.sequence},
              {"version", j.version},
              {"state", to_string(j.state)},
              {"created_at", to_ms(j.created_at)},
              {"started_at", time_or_null(j.started_at)},
              {"finished_at", time_or_null(j.finished_at)},
              {"cancel_requested", j.cancel_requested},
              {"cached", j.cached},
              {"attempts", j.attempts},
              {"owner", j.owner},
              {"name", j.name},
              {"parent", j.parent},
              {"idempotency_key", j.idempotency_key},
              {"body_hash", j.body_hash},
              {"scenario_hash", j.scenario_hash},
              {"has_result", static_cast<bool>(j.result)},
              {"plan_status", j.plan_status},
              {"energy_J", j.energy_J ? Json(*j.energy_J) : Json(nullptr)}};
  if (j.progress) out["progress"] = progress_to_json(*j.progress);
  if (j.error) out["error"] = {{"code", j.error->code}, {"message", j.error->message}};
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

JobRecord record_from_meta(const std::string& meta) {
  const Json m = Json::parse(meta);
  JobRecord j;
  j.id = m.at("id").get<std::string>();
  j.sequence = m.at("sequence").get<std::uint64_t>();
  j.version = m.at("version").get<std::uint64_t>();
  j.state = job_state_from_string(m.at("state").get<std::string>()).value_or(JobState::kFailed);
  j.created_at = from_ms(m.at("created_at").get<std::int64_t>());
  j.started_at = time_from(m.at("started_at"));
  j.finished_at = time_from(m.at("finished_at"));
  j.cancel_requested = m.at("cancel_requested").get<bool>();
  j.cached = m.at("cached").get<bool>();
  j.attempts = m.value("attempts", 0);
  j.owner = m.value("owner", "");  // records written before keys had none
  j.name = m.value("name", "");    // records written before names had none
  j.parent = m.value("parent", "");  // records written before fleets had none
  j.idempotency_key = m.at("idempotency_key").get<std::string>();
  j.body_hash = m.at("body_hash").get<std::uint64_t>();
  j.scenario_hash = m.at("scenario_hash").get<std::uint64_t>();
  if (m.value("has_result", false)) j.result = kResultLeftOut;
  j.plan_status = m.at("plan_status").get<std::string>();
  if (m.at("energy_J").is_number()) j.energy_J = m.at("energy_J").get<double>();
  if (m.contains("progress")) j.progress = progress_from_json(m["progress"]);
  if (m.contains("error"))
    j.error = JobError{m["error"].at("code").get<std::string>(),
                       m["error"].at("message").get<std::string>()};
  return j;
}

// Each replan a header line, "INDEX RECEIVED_MS REQUEST_BYTES PLAN_BYTES\n", and its two
// texts as they are: a list of some plan documents is read and written as often as a job
// is replanned, and escaping them as JSON strings would cost more than the replan.
std::string replans_to_text(const std::vector<ReplanRecord>& replans) {
  std::string out;
  for (const ReplanRecord& r : replans) {
    const std::string& request = r.request ? *r.request : std::string();
    const std::string& plan = r.plan ? *r.plan : std::string();
    out += std::to_string(r.index) + ' ' + std::to_string(to_ms(r.received_at)) + ' ' +
           std::to_string(request.size()) + ' ' + std::to_string(plan.size()) + '\n';
    out += request;
    out += plan;
  }
  return out;
}

std::vector<ReplanRecord> replans_from_text(const std::string& text) {
  std::vector<ReplanRecord> replans;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    std::istringstream header(text.substr(at, end == std::string::npos ? 0 : end - at));
    std::uint64_t index = 0;
    std::int64_t received_ms = 0;
    std::size_t request_bytes = 0, plan_bytes = 0;
    if (!(header >> index >> received_ms >> request_bytes >> plan_bytes) ||
        end + 1 + request_bytes + plan_bytes > text.size())
      throw std::runtime_error("redis: a job's replans field is damaged");
    ReplanRecord replan;
    replan.index = index;
    replan.received_at = from_ms(received_ms);
    replan.request = std::make_shared<const std::string>(text, end + 1, request_bytes);
    replan.plan = std::make_shared<const std::string>(text, end + 1 + request_bytes, plan_bytes);
    replans.push_back(std::move(replan));
    at = end + 1 + request_bytes + plan_bytes;
  }
  return replans;
}

namespace redis {

std::int64_t to_ms(WallClock::time_point t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
}

std::optional<JobRecord> decode_job(const Reply& fields) {
  if (fields.elements.empty() || fields[0].nil()) return std::nullopt;
  JobRecord job = record_from_meta(fields[0].str);
  if (fields.elements.size() > 1 && !fields[1].nil())
    job.scenario = std::make_shared<const std::string>(fields[1].str);
  // A read of the meta alone (a list) keeps the meta's word that a result exists.
  if (fields.elements.size() > 2) {
    job.result.reset();
    if (!fields[2].nil()) job.result = std::make_shared<const std::string>(fields[2].str);
  }
  if (fields.elements.size() > 3 && !fields[3].nil())
    job.replans = replans_from_text(fields[3].str);
  return job;
}

}  // namespace redis
}  // namespace buoyplan::service
