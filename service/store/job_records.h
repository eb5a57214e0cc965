// The records part of a job store: jobs as values, each change one atomic step on one job.
// Records are copied out and changed by a function applied atomically (WATCH/MULTI on
// Redis); no reference into the store is held across calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "service/jobs/job.h"

namespace buoyplan::service {

struct JobPage {
  std::vector<JobRecord> jobs;        // newest first
  std::optional<std::uint64_t> next;  // pass as `before` for the next page; absent = last page
};

struct StateCounts {
  std::size_t by_state[5] = {0, 0, 0, 0, 0};  // indexed by JobState
  std::size_t total() const;
  std::size_t of(JobState s) const { return by_state[static_cast<int>(s)]; }
};

// The fence: a write of this attempt may change the job (it is running as that attempt).
inline bool runs_as_attempt(const JobRecord& job, int attempt) {
  return job.state == JobState::kRunning && job.attempts == attempt;
}

// What update_attempt() did.
enum class AttemptWrite {
  kWritten,    // the change was applied
  kUnchanged,  // the job runs as this attempt, and change returned false
  kStale,      // refused: the job no longer runs as this attempt (taken again, or ended)
  kNoJob,      // there is no such job
};

class JobRecords {
 public:
  virtual ~JobRecords() = default;

  enum class InsertStatus {
    kInserted,   // job is the new record (sequence and version assigned)
    kKeyExists,  // job.idempotency_key already names a job: that job is returned
    kFull,       // no room: every stored job is queued or running
    kNoBytes,    // the job's bytes do not fit beside the unfinished jobs' (max bytes)
  };
  struct InsertResult {
    InsertStatus status;
    JobRecord job;
  };
  // Adds a job, claiming its Idempotency-Key (when it has one) and, when it is queued,
  // putting it on the queue, in the same step. Room is made as store_policy.h says.
  virtual InsertResult insert(JobRecord job) = 0;

  virtual std::optional<JobRecord> get(const std::string& id) const = 0;
  // The job as changes() shows it: a shared store leaves the scenario and result texts
  // in the store (enough for everything but the result itself, and much cheaper).
  virtual std::optional<JobRecord> get_status(const std::string& id) const = 0;
  virtual std::optional<JobRecord> find_by_idempotency_key(const std::string& key) const = 0;

  // Applies change to the job atomically; change returns false to leave it as it was.
  // It may be called more than once (a shared store retries after a concurrent write).
  // Returns the job as it is afterwards, or nullopt when there is no such job.
  virtual std::optional<JobRecord> update(const std::string& id,
                                          const std::function<bool(JobRecord&)>& change) = 0;
  // update() fenced with an attempt (Lease::attempt): change is applied only while the job
  // is running with attempts == attempt, in the same atomic step. An older attempt's write
  // (its worker lost the lease: the job was taken again, or ended by the re-take as
  // worker_lost or cancelled) is kStale and leaves the job as it was. `after`, when given,
  // gets the job as it is afterwards.
  AttemptWrite update_attempt(const std::string& id, int attempt,
                              const std::function<bool(JobRecord&)>& change,
                              std::optional<JobRecord>* after = nullptr);

  // Forgets a job (and its Idempotency-Key). Returns what was removed.
  virtual std::optional<JobRecord> erase(const std::string& id) = 0;

  // Jobs newest first, optionally of one state, older than sequence `before` when given.
  virtual JobPage list(std::size_t limit, std::optional<std::uint64_t> before,
                       std::optional<JobState> state) const = 0;

  virtual StateCounts counts() const = 0;
};

}  // namespace buoyplan::service
