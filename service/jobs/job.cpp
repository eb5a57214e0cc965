#include "service/jobs/job.h"

namespace buoyplan::service {

const char* to_string(JobState state) {
  switch (state) {
    case JobState::kQueued: return "queued";
    case JobState::kRunning: return "running";
    case JobState::kSucceeded: return "succeeded";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> job_state_from_string(std::string_view name) {
  for (JobState s : kAllJobStates)
    if (name == to_string(s)) return s;
  return std::nullopt;
}

std::size_t stored_bytes(const JobRecord& j) {
  std::size_t bytes = j.id.size() + j.idempotency_key.size() + j.name.size() +
                      (j.scenario ? j.scenario->size() : 0) + (j.result ? j.result->size() : 0);
  for (const ReplanRecord& r : j.replans)
    bytes += (r.request ? r.request->size() : 0) + (r.plan ? r.plan->size() : 0);
  return bytes;
}

bool same_replans(const std::vector<ReplanRecord>& a, const std::vector<ReplanRecord>& b) {
  return a.size() == b.size() &&
         (a.empty() || (a.front().index == b.front().index && a.back().index == b.back().index));
}

std::uint64_t fingerprint(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace buoyplan::service
