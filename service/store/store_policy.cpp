#include "service/store/store_policy.h"

#include <utility>

namespace buoyplan::service {

std::optional<JobRecord> apply_change(const JobRecord& before,
                                      const std::function<bool(JobRecord&)>& change) {
  JobRecord next = before;
  if (!change(next)) return std::nullopt;
  next.id = before.id;
  next.sequence = before.sequence;
  next.version = before.version + 1;
  return next;
}

bool PageBuilder::offer(const JobRecord& job) {
  if (state_ && job.state != *state_) return true;
  if (page_.jobs.size() >= limit_) {
    if (!page_.jobs.empty()) page_.next = page_.jobs.back().sequence;
    return false;
  }
  page_.jobs.push_back(job);
  return true;
}

JobRecords::InsertStatus make_room(const StoreOptions& options, std::size_t need,
                                   const std::function<StoreUsage()>& usage,
                                   const std::function<bool()>& evict_oldest_finished) {
  for (;;) {
    const StoreUsage now = usage();
    const bool full = now.jobs >= options.capacity;
    const bool no_bytes = options.max_bytes > 0 && now.bytes + need > options.max_bytes;
    if (!full && !no_bytes) return JobRecords::InsertStatus::kInserted;
    if (!evict_oldest_finished())
      return full ? JobRecords::InsertStatus::kFull : JobRecords::InsertStatus::kNoBytes;
  }
}

WallClock::time_point expires_at(const JobRecord& job, std::chrono::milliseconds ttl,
                                 WallClock::time_point now) {
  return job.finished_at.value_or(now) + ttl;
}

bool has_expired(const JobRecord& job, std::chrono::milliseconds ttl, WallClock::time_point now) {
  return is_terminal(job.state) && job.finished_at && expires_at(job, ttl, now) <= now;
}

bool caches_results(const StoreOptions& options) { return options.cache_entries > 0; }

bool answers_from_cache(const std::optional<JobRecord>& job, const std::string& scenario) {
  return job && job->state == JobState::kSucceeded && job->result && job->scenario &&
         *job->scenario == scenario;
}

std::size_t cache_entries_over(const StoreOptions& options, std::size_t remembered) {
  return remembered > options.cache_entries ? remembered - options.cache_entries : 0;
}

}  // namespace buoyplan::service
