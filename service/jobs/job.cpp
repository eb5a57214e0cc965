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
  return j.id.size() + j.idempotency_key.size() + (j.scenario ? j.scenario->size() : 0) +
         (j.result ? j.result->size() : 0);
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
