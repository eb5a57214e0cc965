#include "service/jobs/job_manager.h"

#include <sys/random.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include "service/app/log.h"
#include "service/http/problem.h"

namespace buoyplan::service {
namespace {

// Bytes from the OS's random source (getrandom blocks only before the pool is seeded).
void fill_random(unsigned char* out, std::size_t size) {
  std::size_t filled = 0;
  while (filled < size) {
    const ssize_t n = getrandom(out + filled, size - filled, 0);
    if (n > 0)
      filled += static_cast<std::size_t>(n);
    else if (errno != EINTR)
      throw std::runtime_error("getrandom failed");
  }
}

double seconds_between(WallClock::time_point a, WallClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

ProblemError unavailable(ProblemCode code, std::string detail, int retry_after_s) {
  ProblemError e(code, std::move(detail));
  e.retry_after_s = retry_after_s;
  return e;
}

}  // namespace

JobManager::JobManager(JobStore& store, Metrics& metrics, std::size_t queue_capacity,
                       int retry_after_s, JobLimits limits)
    : store_(store),
      metrics_(metrics),
      queue_capacity_(queue_capacity),
      retry_after_s_(retry_after_s),
      limits_(limits) {
  janitor_ = std::thread([this] { janitor(); });
  keeper_ = std::thread([this] { keep_leases(); });
}

JobManager::~JobManager() {
  {
    std::lock_guard<std::mutex> lock(janitor_mutex_);
    janitor_stop_ = true;
  }
  janitor_cv_.notify_all();
  janitor_.join();
  keeper_.join();
}

// 128 random bits: an id names its job and says nothing of any other (they are the only
// thing between a client and another's job when no API keys are configured).
std::string JobManager::new_id() {
  unsigned char bits[16];
  fill_random(bits, sizeof bits);
  std::string id = "j";
  for (unsigned char b : bits) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02x", b);
    id += hex;
  }
  return id;
}

void JobManager::log_transition(const JobRecord& job, const char* how) const {
  nlohmann::json fields = {{"job_id", job.id}, {"state", to_string(job.state)}};
  if (how && *how) fields["via"] = how;
  if (job.error) {
    fields["error_code"] = job.error->code;
    fields["reason"] = job.error->message;
  }
  if (job.started_at && job.finished_at)
    fields["run_s"] = seconds_between(*job.started_at, *job.finished_at);
  if (!job.plan_status.empty()) fields["plan_status"] = job.plan_status;
  log::info("job", fields);
}

SubmitResult JobManager::submit(const SubmitRequest& request) {
  // A retry with the same key gets the job the first request created.
  if (!request.idempotency_key.empty()) {
    if (auto existing = store_.find_by_idempotency_key(request.idempotency_key)) {
      if (existing->body_hash != request.body_hash)
        throw ProblemError(ProblemCode::kIdempotencyKeyReused,
                           "Idempotency-Key \"" + request.idempotency_key +
                               "\" was first used with a different body, for job " + existing->id);
      return {SubmitKind::kReplayed, *existing};
    }
  }

  if (request.scenario.size() > limits_.max_job_bytes)
    throw ProblemError(ProblemCode::kPayloadTooLarge,
                       "the scenario has " + std::to_string(request.scenario.size()) +
                           " bytes; this server stores at most " +
                           std::to_string(limits_.max_job_bytes) + " per job");
  JobRecord job;
  job.created_at = WallClock::now();
  job.owner = request.owner;
  job.idempotency_key = request.idempotency_key;
  job.body_hash = request.body_hash;
  job.scenario_hash = request.scenario_hash;
  job.scenario = std::make_shared<const std::string>(request.scenario);

  // In memory the queue limit is exact; a shared store's is approximate across replicas,
  // and one replica's submissions should not wait for each other's round trips.
  std::unique_lock<std::mutex> submitting(submit_mutex_, std::defer_lock);
  if (!store_.shared()) submitting.lock();
  if (!accepting()) {
    metrics_.count_rejected("shutting_down");
    throw unavailable(ProblemCode::kShuttingDown,
                      "the server is shutting down and accepts no new jobs", retry_after_s_);
  }
  job.id = new_id();
  const auto cached = store_.find_result(request.scenario_hash, request.scenario);
  if (cached) {
    job.state = JobState::kSucceeded;
    job.cached = true;
    job.started_at = job.finished_at = job.created_at;
    job.result = cached->result;
    job.plan_status = cached->plan_status;
    job.energy_J = cached->energy_J;
  } else if (store_.queue_depth() >= queue_capacity_) {
    metrics_.count_rejected("queue_full");
    throw unavailable(
        ProblemCode::kQueueFull,
        "all " + std::to_string(queue_capacity_) + " queue slots are taken; retry later",
        retry_after_s_);
  }
  JobStore::InsertResult inserted = store_.insert(job);
  if (inserted.status == JobStore::InsertStatus::kKeyExists) {  // a concurrent retry won
    submitting = {};
    if (inserted.job.body_hash != request.body_hash)
      throw ProblemError(ProblemCode::kIdempotencyKeyReused,
                         "Idempotency-Key \"" + request.idempotency_key +
                             "\" was first used with a different body, for job " + inserted.job.id);
    return {SubmitKind::kReplayed, inserted.job};
  }
  if (inserted.status == JobStore::InsertStatus::kNoBytes) {
    metrics_.count_rejected("store_bytes");
    throw unavailable(ProblemCode::kInsufficientStorage,
                      "the job store holds as many bytes of unfinished jobs as it may "
                      "(--max-store-bytes); retry when some have ended",
                      retry_after_s_);
  }
  if (inserted.status == JobStore::InsertStatus::kFull) {
    metrics_.count_rejected("store_full");
    throw unavailable(ProblemCode::kQueueFull, "the job store is full of unfinished jobs",
                      retry_after_s_);
  }
  log_transition(inserted.job, cached ? "cache" : "submit");  // before a worker can log
  submitting = {};
  metrics_.count_submitted(static_cast<bool>(cached));
  if (cached) metrics_.count_finished(JobState::kSucceeded, 0, false);
  return {cached ? SubmitKind::kCached : SubmitKind::kCreated, inserted.job};
}

std::optional<JobRecord> JobManager::get(const std::string& id) const { return store_.get(id); }

std::optional<JobRecord> JobManager::status(const std::string& id) const {
  return store_.get_status(id);
}

std::optional<std::size_t> JobManager::queue_position(const std::string& id) const {
  return store_.queue_position(id);
}

std::vector<JobRecord> JobManager::changes(const std::string& id, std::uint64_t after_version,
                                           SteadyClock::time_point deadline) const {
  return store_.changes(id, after_version, deadline);
}

std::optional<JobRecord> JobManager::wait(const std::string& id, SteadyClock::time_point deadline,
                                          std::optional<std::uint64_t> since_version,
                                          const StillWanted& still_wanted) {
  // In slices, so that close(), a deleted job and a client that hung up are seen soon,
  // whatever the store's way of waiting.
  constexpr auto kSlice = std::chrono::milliseconds(250);
  for (;;) {
    std::optional<JobRecord> job = store_.get_status(id);
    if (!job || is_terminal(job->state) || closed()) return job;
    if (since_version && job->version != *since_version) return job;
    const auto now = SteadyClock::now();
    if (now >= deadline || (still_wanted && !still_wanted())) return job;
    store_.changes(id, job->version, std::min(deadline, now + kSlice));
  }
}

JobRecord JobManager::cancel(const std::string& id) {
  const std::optional<JobRecord> before = store_.get_status(id);
  if (!before) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  if (before->state == JobState::kCancelled) return *before;
  if (is_terminal(before->state))
    throw ProblemError(ProblemCode::kJobFinished,
                       "job " + id + " has already ended " + to_string(before->state));
  // A queued job ends now; a running one is asked to stop: its worker (here, or on another
  // machine through the store) signals the child, which keeps its best plan.
  const std::optional<JobRecord> after = store_.update(id, [](JobRecord& j) {
    if (j.state == JobState::kQueued) {
      j.state = JobState::kCancelled;
      j.cancel_requested = true;
      j.finished_at = WallClock::now();
      j.error = JobError{kJobErrorCancelled, "cancelled by request before it started"};
      return true;
    }
    if (is_terminal(j.state) || j.cancel_requested) return false;
    j.cancel_requested = true;
    return true;
  });
  if (!after) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  if (after->state == JobState::kCancelled && !after->started_at) {
    store_.dequeue(id);
    metrics_.count_finished(JobState::kCancelled, 0, false);
    log_transition(*after, "cancel");
  } else if (after->state == JobState::kRunning) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = running_.find(id); it != running_.end()) {
      int expected = static_cast<int>(StopReason::kNone);  // a lost lease stays lost
      it->second.stop->compare_exchange_strong(expected, static_cast<int>(StopReason::kCancel));
    }
    log::info("job_cancel_requested", {{"job_id", id}});
  }
  return *after;
}

JobRecord JobManager::remove(const std::string& id) {
  const std::optional<JobRecord> job = store_.get_status(id);
  if (!job) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  if (!is_terminal(job->state))
    throw ProblemError(ProblemCode::kJobActive, "job " + id + " is " + to_string(job->state) +
                                                    ": cancel it first, or wait for it to end");
  store_.erase(id);
  log::info("job_deleted", {{"job_id", id}});
  return *job;
}

JobPage JobManager::list(std::size_t limit, std::optional<std::uint64_t> before,
                         std::optional<JobState> state) const {
  return store_.list(limit, before, state);
}

std::optional<JobRecord> JobManager::start(const Lease& lease) {
  const int max_attempts = limits_.max_attempts;
  bool changed = false;
  const auto job = store_.update(lease.job_id, [&](JobRecord& j) {
    changed = false;  // a shared store may apply the change more than once (a retry)
    if (is_terminal(j.state)) return false;
    const auto now = WallClock::now();
    changed = true;
    if (j.state == JobState::kRunning && j.cancel_requested) {
      j.state = JobState::kCancelled;  // asked to stop while its worker was lost
      j.error = JobError{kJobErrorCancelled, "cancelled by request; its worker was lost"};
    } else if (j.attempts >= max_attempts) {
      j.state = JobState::kFailed;
      j.error = JobError{kJobErrorWorkerLost,
                         "the job's worker went silent " + std::to_string(j.attempts) +
                             " times (max_attempts " + std::to_string(max_attempts) + ")"};
    } else {
      j.state = JobState::kRunning;
      j.started_at = now;
      j.progress.reset();
      ++j.attempts;
      return true;
    }
    j.finished_at = now;
    return true;
  });
  if (job && changed && is_terminal(job->state)) {
    metrics_.count_finished(job->state, 0, false);
    log_transition(*job, "lease");
  }
  return changed ? job : std::nullopt;
}

std::optional<Assignment> JobManager::take() {
  // A process that stops takes no more jobs from a shared queue (others will run them).
  while (!closed() && (accepting() || !store_.shared())) {
    const std::optional<Lease> lease =
        store_.take(SteadyClock::now() + std::chrono::milliseconds(1000));
    if (!lease) continue;
    const std::optional<JobRecord> job = start(*lease);
    if (!job || job->state != JobState::kRunning) {  // gone, ended, or lost for good
      store_.ack(*lease);
      continue;
    }
    Lease held = *lease;
    held.attempt = job->attempts;
    auto stop = std::make_shared<std::atomic<int>>(static_cast<int>(StopReason::kNone));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // This process may hold an older attempt of the job still (its lease ran out during
      // a Redis outage, and one of its own slots took the job again): that one is lost.
      if (const auto it = running_.find(job->id); it != running_.end())
        lose_lease(job->id, it->second, "taken again by this process");
      running_[job->id] = Running{stop, held, SteadyClock::now()};
    }
    if (!store_.shared()) {
      // submit() inserts and logs "queued" under this lock; waiting for it keeps the job's
      // log lines in order when a worker takes the job before its submitter has logged.
      std::lock_guard<std::mutex> submitted(submit_mutex_);
    }
    log_transition(*job, lease->redelivered ? "worker, again" : "worker");
    return Assignment{job->id, held.attempt, job->scenario, stop, job->scenario_hash};
  }
  return std::nullopt;
}

void JobManager::lose_lease(const std::string& id, const Running& job, const char* how) {
  if (job.stop->exchange(static_cast<int>(StopReason::kLeaseLost)) ==
      static_cast<int>(StopReason::kLeaseLost))
    return;
  log::warn("lease_lost", {{"job_id", id}, {"attempt", job.lease.attempt}, {"via", how}});
}

std::optional<Lease> JobManager::forget_running(const Assignment& job) {
  std::optional<Lease> lease;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = running_.find(job.id);
        it != running_.end() && it->second.lease.attempt == job.attempt) {
      lease = it->second.lease;
      running_.erase(it);
    }
  }
  idle_cv_.notify_all();
  return lease;
}

namespace {
void log_stale_write(const Assignment& job, const char* what) {
  log::warn("stale_attempt_write_refused",
            {{"job_id", job.id},
             {"attempt", job.attempt},
             {"write", what},
             {"reason", "the job no longer runs as this attempt: its lease was lost"}});
}
}  // namespace

void JobManager::report_progress(const Assignment& job, const JobProgress& progress) {
  const AttemptWrite written = store_.update_attempt(job.id, job.attempt, [&](JobRecord& j) {
    j.progress = progress;
    return true;
  });
  if (written != AttemptWrite::kStale) return;
  log_stale_write(job, "progress");
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = running_.find(job.id);
      it != running_.end() && it->second.lease.attempt == job.attempt)
    lose_lease(job.id, it->second, "refused progress");
}

void JobManager::report_finished(const Assignment& assigned, const Outcome& given) {
  Outcome outcome = given;
  if (outcome.result && outcome.result->size() > limits_.max_job_bytes) {
    outcome.state = JobState::kFailed;
    outcome.error =
        JobError{kJobErrorTooLarge, "the plan has " + std::to_string(outcome.result->size()) +
                                        " bytes; this server stores at most " +
                                        std::to_string(limits_.max_job_bytes) + " per job"};
    outcome.result.reset();
  }
  // The cache learns of a plan before anyone can see its job succeed, so that a client who
  // resubmits the moment it does is answered from it. find_result serves only a succeeded
  // job with the same scenario: an end refused below leaves an entry that finds nothing.
  if (outcome.state == JobState::kSucceeded && outcome.result) {
    JobRecord succeeded;
    succeeded.id = assigned.id;
    succeeded.scenario_hash = assigned.scenario_hash;
    store_.remember_result(succeeded);
  }
  std::optional<JobRecord> job;
  const AttemptWrite written = store_.update_attempt(
      assigned.id, assigned.attempt,
      [&](JobRecord& j) {
        j.state = outcome.state;
        j.error = outcome.error;
        j.finished_at = WallClock::now();
        if (outcome.result) {
          j.result = outcome.result;
          j.plan_status = outcome.plan_status;
          j.energy_J = outcome.energy_J;
        }
        return true;
      },
      &job);
  const std::optional<Lease> lease = forget_running(assigned);
  if (written == AttemptWrite::kStale) {
    // The delivery is the newer attempt's now (the same queue entry): no ack.
    log_stale_write(assigned, "end");
    return;
  }
  if (lease) store_.ack(*lease);
  if (written == AttemptWrite::kNoJob) {
    log::warn("job_end_discarded", {{"job_id", assigned.id},
                                    {"state", to_string(outcome.state)},
                                    {"reason", "the job is gone"}});
    return;
  }
  metrics_.count_finished(outcome.state, outcome.solve_seconds, true);
  log_transition(*job, "");
}

void JobManager::release(const Assignment& job) {
  forget_running(job);
  const bool lost = job.stop->load() == static_cast<int>(StopReason::kLeaseLost);
  log::info("job_released", {{"job_id", job.id},
                             {"attempt", job.attempt},
                             {"reason", lost ? "its lease was lost: another attempt runs it"
                                             : "this worker stopped"}});
}

void JobManager::stop_accepting() {
  std::lock_guard<std::mutex> lock(mutex_);
  accepting_ = false;
}

void JobManager::cancel_queued(const JobError& why) {
  if (store_.shared()) return;
  while (const std::optional<Lease> lease = store_.take(SteadyClock::now())) {
    const auto job = store_.update(lease->job_id, [&](JobRecord& j) {
      if (j.state != JobState::kQueued) return false;
      j.state = JobState::kCancelled;
      j.finished_at = WallClock::now();
      j.error = why;
      return true;
    });
    if (job && job->state == JobState::kCancelled) {
      metrics_.count_finished(JobState::kCancelled, 0, false);
      log_transition(*job, "shutdown");
    }
  }
}

void JobManager::stop_running(StopReason why) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, job] : running_) {
    int expected = static_cast<int>(StopReason::kNone);
    job.stop->compare_exchange_strong(expected, static_cast<int>(why));
  }
}

bool JobManager::wait_idle(SteadyClock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_cv_.wait_until(lock, deadline, [&] { return running_.empty(); });
}

void JobManager::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    accepting_ = false;
  }
  store_.close();
}

bool JobManager::accepting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return accepting_;
}

bool JobManager::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

std::size_t JobManager::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_.size();
}

void JobManager::expire(WallClock::time_point now) {
  const std::vector<std::string> expired = store_.expire(now);
  for (const std::string& id : expired) log::info("job_expired", {{"job_id", id}});
}

void JobManager::janitor() {
  std::unique_lock<std::mutex> lock(janitor_mutex_);
  while (!janitor_stop_) {
    janitor_cv_.wait_for(lock, std::chrono::seconds(1));
    if (janitor_stop_) break;
    lock.unlock();
    try {
      expire(WallClock::now());
    } catch (const StoreUnavailable& e) {
      log::event(log::Level::kDebug, "expire_skipped", {{"reason", e.what()}});
    }
    lock.lock();
  }
}

void JobManager::keep_leases() {
  const auto renew_every = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(limits_.lease_s / 3));
  std::unique_lock<std::mutex> lock(janitor_mutex_);
  while (!janitor_stop_) {
    janitor_cv_.wait_for(lock, std::chrono::milliseconds(200));
    if (janitor_stop_ || !store_.shared()) continue;  // in memory, cancel() sets the flag
    lock.unlock();
    std::map<std::string, Running> mine;
    {
      std::lock_guard<std::mutex> guard(mutex_);
      mine = running_;
    }
    for (auto& [id, job] : mine) {
      try {
        if (SteadyClock::now() - job.renewed >= renew_every) {
          const bool held = store_.renew(job.lease);
          std::lock_guard<std::mutex> guard(mutex_);
          const auto it = running_.find(id);
          if (it == running_.end() || it->second.lease.attempt != job.lease.attempt)
            continue;  // it ended meanwhile
          if (!held) {
            lose_lease(id, job, "renewal");
            continue;
          }
          it->second.renewed = SteadyClock::now();
        }
        const std::optional<JobRecord> now = store_.get_status(id);
        int expected = static_cast<int>(StopReason::kNone);
        if (!now || now->cancel_requested)
          job.stop->compare_exchange_strong(expected, static_cast<int>(StopReason::kCancel));
      } catch (const StoreUnavailable& e) {
        log::warn("lease_not_renewed", {{"job_id", id}, {"reason", e.what()}});
      }
    }
    lock.lock();
  }
}

}  // namespace buoyplan::service
