// The rules every job store follows, written once: a backend keeps the data and makes each
// step atomic its own way (a mutex, a Redis transaction); StoreBackend (store_backend.h)
// and the backends' insert() and expire() ask these functions what the step must do.
// Adding a backend adds no rule.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "service/store/job_records.h"

namespace buoyplan::service {

// The settings of every store (make_store, store_registry.h); a backend uses those it has.
struct StoreOptions {
  std::size_t capacity = 10000;                // jobs kept at most
  std::chrono::milliseconds ttl{3600 * 1000};  // how long a finished job is kept
  std::size_t cache_entries = 256;             // results remembered (0 = no cache)
  std::size_t max_bytes = 0;  // stored_bytes() of all jobs at most (finished go first); 0: any
  std::chrono::milliseconds lease{10000};   // a shared store's: a silent worker keeps its job
  std::chrono::milliseconds timeout{2000};  // a shared store's: connect, command, wait for a
                                            // free connection (blocking reads: more)
  std::size_t max_connections = 8;          // a shared store's connections at most
};

// --- records ---
// The job after `change`, or nullopt when change declines. Identity and order are the
// store's: whatever change does, the id and sequence stay and the version goes up by one.
std::optional<JobRecord> apply_change(const JobRecord& before,
                                      const std::function<bool(JobRecord&)>& change);

// Builds one page of list(): offer() the jobs newest first, older than the cursor; it
// keeps those of the state asked for, and says when the page is complete.
class PageBuilder {
 public:
  PageBuilder(std::size_t limit, std::optional<JobState> state) : limit_(limit), state_(state) {}
  // false: the page is complete (stop reading); `job` showed there is a next page.
  bool offer(const JobRecord& job);
  JobPage take() { return std::move(page_); }

 private:
  const std::size_t limit_;
  const std::optional<JobState> state_;
  JobPage page_;
};

// --- caps and eviction ---
// What the store holds now, as insert sees it.
struct StoreUsage {
  std::size_t jobs = 0;
  std::size_t bytes = 0;  // stored_bytes() of every job
};

// Makes room for a new job of `need` bytes: while the store is at capacity, or `need`
// does not fit beside max_bytes, the oldest finished job goes (evict_oldest_finished;
// false when no job has finished). kInserted: there is room now (the caller stores the
// job); else kFull or kNoBytes. usage() is read afresh after every eviction.
JobRecords::InsertStatus make_room(const StoreOptions& options, std::size_t need,
                                   const std::function<StoreUsage()>& usage,
                                   const std::function<bool()>& evict_oldest_finished);

// When a job's keys go: ttl after it finished. Only finished jobs expire.
WallClock::time_point expires_at(const JobRecord& job, std::chrono::milliseconds ttl,
                                 WallClock::time_point now = WallClock::now());
bool has_expired(const JobRecord& job, std::chrono::milliseconds ttl, WallClock::time_point now);

// --- result cache ---
bool caches_results(const StoreOptions& options);
// The remembered job answers `scenario`: it still exists, succeeded with a result, and its
// scenario is the same text (not only the same fingerprint).
bool answers_from_cache(const std::optional<JobRecord>& job, const std::string& scenario);
// How many of the least recently remembered results go, with `remembered` now in the cache.
std::size_t cache_entries_over(const StoreOptions& options, std::size_t remembered);

}  // namespace buoyplan::service
