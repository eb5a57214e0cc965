// Where jobs live, and the queue of jobs waiting for a worker. The interface is what a
// shared store (Redis, for several replicas) offers too: every operation is one atomic step
// on one job or one index, with no reference into the store held across calls, and records
// are values (copied out, changed by a function applied atomically: WATCH/MULTI on Redis).
//
// The store owns TTL and capacity: a finished job is kept result_ttl after it ended, and
// when the store is full the oldest finished job makes room. Queued and running jobs are
// never evicted. It owns the queue too (positions are the store's answer), with leases: a
// worker takes a job, renews its lease while it solves, acknowledges it at the end; a job
// whose lease ran out is taken again by another worker. Every write of one attempt of a
// job (its progress, its end, its lease renewal) is fenced with the attempt's number, the
// job's `attempts` when that attempt started it: a write of an attempt the job has moved
// past is refused inside the store's atomic step, never applied. Waiting for a change of
// a job (long-polls, event streams) is the store's as well: a condition variable in
// memory, a per-job stream of snapshots in Redis (which also lets an event stream resume
// elsewhere).
//
// A shared store that cannot be reached throws StoreUnavailable from any operation.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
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

// The store could not be reached (or answered an error): the request may be retried.
struct StoreUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A job handed to a worker by JobStore::take, held until ack.
struct Lease {
  std::string job_id;
  std::string token;         // the store's handle of the delivery (a stream entry id)
  bool redelivered = false;  // an earlier worker took it and went silent
  // The fencing token: the job's attempts once this delivery started it (the taker sets
  // it, JobManager::start; 0 until then). renew() and update_attempt() check it.
  int attempt = 0;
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

class JobStore {
 public:
  using Deadline = std::chrono::steady_clock::time_point;
  virtual ~JobStore() = default;

  // True when other processes share this store (then jobs outlive this process).
  virtual bool shared() const = 0;
  // "" when the store answers; else why not (readiness).
  virtual std::string check_health() = 0;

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
  // putting it on the queue, in the same step.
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

  // The result cache: a succeeded job remembered under its scenario fingerprint, found
  // again only when the scenario text is identical and the job still exists.
  virtual void remember_result(const JobRecord& succeeded) = 0;
  virtual std::optional<JobRecord> find_result(std::uint64_t scenario_hash,
                                               const std::string& scenario) const = 0;

  // Forgets finished jobs whose TTL has passed; returns their ids.
  virtual std::vector<std::string> expire(WallClock::time_point now) = 0;

  virtual StateCounts counts() const = 0;

  // --- change of one job ---
  // Snapshots of the job newer than after_version, oldest first, waiting until deadline
  // for the first one (empty: none came, or there is no such job). Snapshots carry no
  // scenario; a shared store leaves the result text out too (an empty text stands for
  // it: result_available stays true). A store without history (memory) returns only the
  // latest.
  virtual std::vector<JobRecord> changes(const std::string& id, std::uint64_t after_version,
                                         Deadline deadline) const = 0;

  // --- the queue ---
  // Forgets a queued job that will not run (cancelled); a lease of it may still come.
  virtual void dequeue(const std::string& id) = 0;
  // The next job for this worker, or a job whose worker's lease ran out; waits until
  // deadline for one (nullopt: none).
  virtual std::optional<Lease> take(Deadline deadline) = 0;
  // The worker still runs it: renews the lease and returns true while it is this
  // worker's. false when the lease is lost, for good: its delivery was taken over by
  // another worker, or sat idle for a whole lease (anyone may take it over now), or the
  // job no longer runs as lease.attempt. The worker must then stop and write nothing more.
  virtual bool renew(const Lease& lease) = 0;
  virtual void ack(const Lease& lease) = 0;  // the job has ended: never deliver it again
  virtual std::optional<std::size_t> queue_position(const std::string& id) const = 0;
  virtual std::size_t queue_depth() const = 0;
  // take() returns at once from now on (this process is stopping).
  virtual void close() = 0;
};

}  // namespace buoyplan::service
