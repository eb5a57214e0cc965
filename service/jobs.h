// JobManager: the life of a job. Submission (Idempotency-Key, result cache, a bounded
// queue), the hand-over to workers, progress, the end, cancel, delete, listing, and waiting
// for a change (long-polls and event streams) on condition variables. Jobs themselves live
// in a JobStore; the queue and the waiting are this process's.
//
//   queued ──take──▶ running ──report_finished──▶ succeeded | failed | cancelled
//     └───────────cancel / shutdown───────────────▶ cancelled
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "service/job.h"
#include "service/job_store.h"
#include "service/metrics.h"

namespace buoyplan::service {

using SteadyClock = std::chrono::steady_clock;

struct SubmitRequest {
  std::string scenario;              // canonical scenario JSON, as the worker gets it
  std::uint64_t scenario_hash = 0;   // fingerprint(scenario)
  std::string idempotency_key;       // "" = none
  std::uint64_t body_hash = 0;       // fingerprint of the request body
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

// Why a worker should stop its child.
enum class StopReason : int { kNone = 0, kCancel = 1, kShutdown = 2 };

// A job handed to a worker.
struct Assignment {
  std::string id;
  std::shared_ptr<const std::string> scenario;
  std::shared_ptr<std::atomic<int>> stop;  // a StopReason, set by cancel or shutdown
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
  JobManager(JobStore& store, Metrics& metrics, std::size_t queue_capacity, int retry_after_s);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Throws ProblemError: shutting-down, queue-full (both with Retry-After),
  // idempotency-key-reused.
  SubmitResult submit(const SubmitRequest& request);

  std::optional<JobRecord> get(const std::string& id) const;
  // 0 = next to run; nullopt when the job is not queued.
  std::optional<std::size_t> queue_position(const std::string& id) const;

  // Blocks until the job is terminal (or, when since_version is given, differs from that
  // version), the deadline passes, or the manager closes. nullopt when there is no such job.
  std::optional<JobRecord> wait(const std::string& id, SteadyClock::time_point deadline,
                                std::optional<std::uint64_t> since_version = std::nullopt);

  // A queued job ends cancelled at once; a running one is asked to stop (its worker gets
  // SIGTERM) and ends cancelled shortly. A cancelled job is returned as it is. Throws
  // ProblemError not-found, job-finished.
  JobRecord cancel(const std::string& id);
  // Forgets a finished job. Throws ProblemError not-found, job-active.
  JobRecord remove(const std::string& id);

  JobPage list(std::size_t limit, std::optional<std::uint64_t> before,
               std::optional<JobState> state) const;

  // --- workers ---
  // Blocks until a job is queued (it is then running) or the manager closes (nullopt).
  std::optional<Assignment> take();
  void report_progress(const std::string& id, const JobProgress& progress);
  void report_finished(const std::string& id, const Outcome& outcome);

  // --- lifecycle ---
  void stop_accepting();                      // submit answers shutting-down from now on
  void cancel_queued(const JobError& why);    // every queued job ends cancelled
  void stop_running(StopReason why);          // every running job's worker is told to stop
  // Blocks until no job runs or the deadline passes; true when none runs.
  bool wait_idle(SteadyClock::time_point deadline);
  void close();                               // take() and wait() return at once from now on

  bool accepting() const;
  bool closed() const;
  std::size_t queue_depth() const;
  std::size_t queue_capacity() const { return queue_capacity_; }
  std::size_t running() const;
  StateCounts counts() const { return store_.counts(); }
  int retry_after_s() const { return retry_after_s_; }

  // Forgets expired jobs now (the janitor thread does this every second).
  void expire(WallClock::time_point now);

 private:
  std::string new_id();
  void notify_changed();
  void log_transition(const JobRecord& job, const char* how) const;
  void janitor();

  JobStore& store_;
  Metrics& metrics_;
  const std::size_t queue_capacity_;
  const int retry_after_s_;

  mutable std::mutex mutex_;  // before the store's mutex, never after
  std::condition_variable queue_cv_;    // workers: a job was queued, or closed
  std::condition_variable changed_cv_;  // waiters: some job changed, or closed
  std::condition_variable idle_cv_;     // shutdown: a running job ended
  std::deque<std::string> queue_;
  std::map<std::string, std::shared_ptr<std::atomic<int>>> running_;
  bool accepting_ = true;
  bool closed_ = false;
  std::uint64_t id_counter_ = 0;
  std::uint64_t id_salt_ = 0;

  std::mutex janitor_mutex_;
  std::condition_variable janitor_cv_;
  bool janitor_stop_ = false;
  std::thread janitor_;
};

}  // namespace buoyplan::service
