#include "service/store/job_store.h"

namespace buoyplan::service {

std::size_t StateCounts::total() const {
  std::size_t n = 0;
  for (std::size_t x : by_state) n += x;
  return n;
}

AttemptWrite JobRecords::update_attempt(const std::string& id, int attempt,
                                        const std::function<bool(JobRecord&)>& change,
                                        std::optional<JobRecord>* after) {
  AttemptWrite result = AttemptWrite::kNoJob;
  std::optional<JobRecord> job = update(id, [&](JobRecord& j) {
    // Decided afresh on each call: a shared store may apply the change again (a retry).
    if (!runs_as_attempt(j, attempt)) {
      result = AttemptWrite::kStale;
      return false;
    }
    const bool changed = change(j);
    result = changed ? AttemptWrite::kWritten : AttemptWrite::kUnchanged;
    return changed;
  });
  if (!job) result = AttemptWrite::kNoJob;
  if (after) *after = std::move(job);
  return result;
}

}  // namespace buoyplan::service
