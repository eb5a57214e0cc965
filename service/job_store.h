// Where jobs live. The interface is what a shared store (Redis, for several replicas) must
// offer too: every operation is one atomic step on one job or one index, with no reference
// into the store held across calls, and records are values (copied out, changed by a
// function applied atomically, e.g. a Lua script or WATCH/MULTI on Redis).
//
// The store owns TTL and capacity: a finished job is kept result_ttl after it ended, and
// when the store is full the oldest finished job makes room. Queued and running jobs are
// never evicted. Change notification (for long-polls and event streams) is not part of the
// store: the JobManager of this process signals its waiters; with a shared store that
// becomes a pub/sub channel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "service/job.h"

namespace buoyplan::service {

struct JobPage {
  std::vector<JobRecord> jobs;      // newest first
  std::optional<std::uint64_t> next;  // pass as `before` for the next page; absent = last page
};

struct StateCounts {
  std::size_t by_state[5] = {0, 0, 0, 0, 0};  // indexed by JobState
  std::size_t total() const;
  std::size_t of(JobState s) const { return by_state[static_cast<int>(s)]; }
};

class JobStore {
 public:
  virtual ~JobStore() = default;

  enum class InsertStatus {
    kInserted,      // job is the new record (sequence and version assigned)
    kKeyExists,     // job.idempotency_key already names a job: that job is returned
    kFull,          // no room: every stored job is queued or running
  };
  struct InsertResult {
    InsertStatus status;
    JobRecord job;
  };
  // Adds a job, claiming its Idempotency-Key (when it has one) in the same step.
  virtual InsertResult insert(JobRecord job) = 0;

  virtual std::optional<JobRecord> get(const std::string& id) const = 0;
  virtual std::optional<JobRecord> find_by_idempotency_key(const std::string& key) const = 0;

  // Applies change to the job atomically; change returns false to leave it as it was.
  // Returns the job as it is afterwards, or nullopt when there is no such job.
  virtual std::optional<JobRecord> update(const std::string& id,
                                          const std::function<bool(JobRecord&)>& change) = 0;

  // Forgets a job (and its Idempotency-Key). Returns what was removed.
  virtual std::optional<JobRecord> erase(const std::string& id) = 0;

  // Jobs newest first, optionally of one state, older than sequence `before` when given.
  virtual JobPage list(std::size_t limit, std::optional<std::uint64_t> before,
                       std::optional<JobState> state) const = 0;

  // The result cache: a succeeded job remembered under its scenario fingerprint, found
  // again only when the scenario text is identical and the job still exists.
  virtual void remember_result(const JobRecord& succeeded) = 0;
  virtual std::optional<JobRecord> find_result(std::uint64_t scenario_hash,
                                               const std::string& scenario) const = 0;

  // Forgets finished jobs whose TTL has passed; returns their ids.
  virtual std::vector<std::string> expire(WallClock::time_point now) = 0;

  virtual StateCounts counts() const = 0;
};

}  // namespace buoyplan::service
