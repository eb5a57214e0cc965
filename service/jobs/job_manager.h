// JobManager: the life of a job. Submission (Idempotency-Key, result cache, a bounded
// queue), the hand-over to workers, progress, the end, cancel, delete, listing, and waiting
// for a change (long-polls and event streams). Jobs, the queue and change notification live
// in a JobStore (memory, or Redis shared by replicas); what is this process's is the set of
// jobs its own workers run, their stop flags and leases.
//
//   queued ──take──▶ running ──report_finished──▶ succeeded | failed | cancelled
//     │                 └──lease ran out──▶ taken again (attempts + 1), or failed worker_lost
//     └───────────cancel / shutdown───────────────▶ cancelled
//
// Each take of a job is one attempt, numbered by the job's `attempts` (the fencing token):
// the worker's progress and end are written only while the job still runs as its attempt
// (JobStore::update_attempt), and a worker whose lease is lost is told to stop at once
// (StopReason::kLeaseLost) and writes nothing more. So the attempt that holds the lease
// is the one whose progress, end and plan the job shows.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "service/jobs/job.h"
#include "service/store/job_store.h"
#include "service/app/metrics.h"

namespace buoyplan::service {

using SteadyClock = std::chrono::steady_clock;

// The queue's leases and the per-job size cap.
struct JobLimits {
  double lease_s = 10;                  // a worker silent this long loses its job to another
  int max_attempts = 3;                 // takes of one job; then it fails worker_lost
  std::size_t max_job_bytes = 4 << 20;  // scenario (413 at submit) and result (job fails)
  std::size_t max_replans_kept = 10;    // a job's latest replans kept (the oldest go)
};

struct SubmitRequest {
  std::string scenario;             // canonical scenario JSON, as the worker gets it
  std::uint64_t scenario_hash = 0;  // fingerprint(scenario)
  std::string idempotency_key;      // "" = none
  std::uint64_t body_hash = 0;      // fingerprint of the request body
  std::string owner;                // the API key's name ("" = keys off)
  std::string name;                 // the client's name of the job ("" = none)
  // The fleet job whose tour this is ("" = none). A child is admitted beyond the queue's
  // capacity: its parent already holds a place in it, and refusing the child would leave
  // the parent waiting for nothing.
  std::string parent;
};

enum class SubmitKind {
  kCreated,   // a new job, queued
  kCached,    // a new job, born succeeded from an identical earlier scenario's result
  kReplayed,  // the job this Idempotency-Key already created
};
struct SubmitResult {
  SubmitKind kind;
  JobRecord job;
};

// A job handed to a worker: one attempt of it.
struct Assignment {
  std::string id;
  int attempt = 0;  // the job's attempts when this worker took it (its writes' fence)
  std::shared_ptr<const std::string> scenario;
  std::shared_ptr<std::atomic<int>> stop;  // a StopReason, set by cancel, shutdown, lease loss
  std::uint64_t scenario_hash = 0;         // the result cache's key of its plan
};

// What a worker reports when its child is done.
struct Outcome {
  JobState state = JobState::kFailed;  // terminal
  std::optional<JobError> error;
  std::shared_ptr<const std::string> result;  // the plan document, when the child wrote one
  std::string plan_status;
  std::optional<double> energy_J;
  double solve_seconds = 0;  // wall clock of the child process
};

class JobManager {
 public:
  JobManager(JobStore& store, Metrics& metrics, std::size_t queue_capacity, int retry_after_s,
             JobLimits limits = {});
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Throws ProblemError: shutting-down, queue-full (both with Retry-After),
  // idempotency-key-reused, payload-too-large. Every method may throw StoreUnavailable.
  SubmitResult submit(const SubmitRequest& request);

  std::optional<JobRecord> get(const std::string& id) const;
  // The job without its texts (JobStore::get_status): for everything but the result.
  std::optional<JobRecord> status(const std::string& id) const;
  // 0 = next to run; nullopt when the job is not queued.
  std::optional<std::size_t> queue_position(const std::string& id) const;

  // Whether a waiter still wants its answer (its client is still connected): asked once a
  // slice of a wait. Empty: always.
  using StillWanted = std::function<bool()>;

  // Blocks until the job is terminal (or, when since_version is given, differs from that
  // version), the deadline passes, the manager closes, or still_wanted() is false. nullopt
  // when there is no such job. The one polling loop of every wait (?wait=, event streams).
  std::optional<JobRecord> wait(const std::string& id, SteadyClock::time_point deadline,
                                std::optional<std::uint64_t> since_version = std::nullopt,
                                const StillWanted& still_wanted = {});

  // A queued job ends cancelled at once; a running one is asked to stop (its worker gets
  // SIGTERM; a fleet job's coordinator cancels its children) and ends cancelled shortly. A
  // cancelled job is returned as it is. Throws ProblemError not-found, job-finished.
  JobRecord cancel(const std::string& id);
  // Forgets a finished job, and its children (a fleet job's: the unfinished ones are
  // cancelled first). Throws ProblemError not-found, job-active.
  JobRecord remove(const std::string& id);

  // Keeps a replan's request and answer on the job, its oldest beyond max_replans_kept
  // dropped, in one atomic step of the store (any replica lists them). false: the job is
  // gone, or max_replans_kept is 0.
  bool record_replan(const std::string& id, std::string request, std::string plan);

  JobPage list(std::size_t limit, std::optional<std::uint64_t> before,
               std::optional<JobState> state) const;
  // Every job whose parent is `parent`, newest first (a scan of the whole store).
  std::vector<JobRecord> children(const std::string& parent) const;

  // --- workers ---
  // Blocks until a job is queued (it is then running) or the manager closes (nullopt).
  // A job whose lease ran out is taken again, or ends failed worker_lost after
  // max_attempts. A child whose parent is gone, has ended or is being cancelled ends
  // cancelled instead (its fleet's coordinator was lost and nobody waits for it).
  std::optional<Assignment> take();
  // Both are fenced with the assignment's attempt: an attempt whose lease is lost (the job
  // was taken again) writes nothing; its write is refused, logged, and its stop set.
  void report_progress(const Assignment& job, const JobProgress& progress);
  void report_finished(const Assignment& job, const Outcome& outcome);
  // This process stops running the job without ending it: with a shared store its lease
  // runs out and another worker runs it again (a worker shutting down, or one whose lease
  // was lost: then another attempt runs it already).
  void release(const Assignment& job);

  // --- lifecycle ---
  void stop_accepting();  // submit answers shutting-down from now on
  // Every queued job ends cancelled; not with a shared store (other workers run them).
  void cancel_queued(const JobError& why);
  void stop_running(StopReason why);  // every running job's worker is told to stop
  // Blocks until no job runs or the deadline passes; true when none runs.
  bool wait_idle(SteadyClock::time_point deadline);
  void close();  // take() and wait() return at once from now on

  bool accepting() const;
  bool closed() const;
  bool shared_store() const { return store_.shared(); }
  std::string store_health() { return store_.check_health(); }
  // Snapshots of the job newer than after_version (JobStore::changes).
  std::vector<JobRecord> changes(const std::string& id, std::uint64_t after_version,
                                 SteadyClock::time_point deadline) const;
  std::size_t queue_depth() const { return store_.queue_depth(); }
  std::size_t queue_capacity() const { return queue_capacity_; }
  std::size_t running() const;
  StateCounts counts() const { return store_.counts(); }
  int retry_after_s() const { return retry_after_s_; }

  // Forgets expired jobs now (the janitor thread does this every second).
  void expire(WallClock::time_point now);

 private:
  std::string new_id();
  // A job this process's workers run.
  struct Running {
    std::shared_ptr<std::atomic<int>> stop;
    Lease lease;
    SteadyClock::time_point renewed;
    std::string parent;  // JobRecord::parent
  };
  // Why a child's parent no longer wants it ("" = it does; no parent: it is wanted).
  std::string orphaned_because(const std::string& parent) const;
  // What take() makes of a delivered job: it runs now, or it ended (lost, or already over).
  std::optional<JobRecord> start(const Lease& lease);
  // Tells the worker of this attempt to stop at once (its lease is lost); logs it once.
  void lose_lease(const std::string& id, const Running& job, const char* how);
  // Forgets this process's Running entry of the attempt (not a newer attempt's); its lease.
  std::optional<Lease> forget_running(const Assignment& job);
  void log_transition(const JobRecord& job, const char* how) const;
  void janitor();
  void keep_leases();  // renews leases, and passes a cancel from another replica on

  JobStore& store_;
  Metrics& metrics_;
  const std::size_t queue_capacity_;
  const int retry_after_s_;
  const JobLimits limits_;

  mutable std::mutex mutex_;         // before the store's mutex, never after
  std::mutex submit_mutex_;          // a memory store's queue limit is exact
  std::condition_variable idle_cv_;  // shutdown: a running job ended
  std::map<std::string, Running> running_;
  bool accepting_ = true;
  bool closed_ = false;

  std::mutex janitor_mutex_;
  std::condition_variable janitor_cv_;
  bool janitor_stop_ = false;
  std::thread janitor_;
  std::thread keeper_;
};

}  // namespace buoyplan::service
