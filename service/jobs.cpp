#include "service/jobs.h"

#include <cstdio>
#include <random>

#include "service/log.h"
#include "service/problem.h"

namespace buoyplan::service {
namespace {

// A bijection on 64 bits (splitmix64's finaliser): distinct counters give distinct ids.
std::uint64_t mix(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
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
                       int retry_after_s)
    : store_(store), metrics_(metrics), queue_capacity_(queue_capacity),
      retry_after_s_(retry_after_s) {
  std::random_device rd;
  id_salt_ = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  janitor_ = std::thread([this] { janitor(); });
}

JobManager::~JobManager() {
  {
    std::lock_guard<std::mutex> lock(janitor_mutex_);
    janitor_stop_ = true;
  }
  janitor_cv_.notify_all();
  janitor_.join();
}

std::string JobManager::new_id() {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "j%016llx",
                static_cast<unsigned long long>(mix(id_salt_ + ++id_counter_)));
  return buffer;
}

void JobManager::notify_changed() {
  { std::lock_guard<std::mutex> lock(mutex_); }  // orders the change before the wake-up
  changed_cv_.notify_all();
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
                               "\" was first used with a different body, for job " +
                               existing->id);
      return {SubmitKind::kReplayed, *existing};
    }
  }

  JobRecord job;
  job.created_at = WallClock::now();
  job.idempotency_key = request.idempotency_key;
  job.body_hash = request.body_hash;
  job.scenario_hash = request.scenario_hash;
  job.scenario = std::make_shared<const std::string>(request.scenario);

  std::unique_lock<std::mutex> lock(mutex_);
  if (!accepting_) {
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
  } else if (queue_.size() >= queue_capacity_) {
    metrics_.count_rejected("queue_full");
    throw unavailable(ProblemCode::kQueueFull,
                      "all " + std::to_string(queue_capacity_) +
                          " queue slots are taken; retry later",
                      retry_after_s_);
  }
  JobStore::InsertResult inserted = store_.insert(job);
  if (inserted.status == JobStore::InsertStatus::kKeyExists) {  // a concurrent retry won
    lock.unlock();
    if (inserted.job.body_hash != request.body_hash)
      throw ProblemError(ProblemCode::kIdempotencyKeyReused,
                         "Idempotency-Key \"" + request.idempotency_key +
                             "\" was first used with a different body, for job " +
                             inserted.job.id);
    return {SubmitKind::kReplayed, inserted.job};
  }
  if (inserted.status == JobStore::InsertStatus::kFull) {
    metrics_.count_rejected("store_full");
    throw unavailable(ProblemCode::kQueueFull, "the job store is full of unfinished jobs",
                      retry_after_s_);
  }
  log_transition(inserted.job, cached ? "cache" : "submit");  // before a worker can log
  if (!cached) {
    queue_.push_back(inserted.job.id);
    queue_cv_.notify_one();
  }
  lock.unlock();
  metrics_.count_submitted(static_cast<bool>(cached));
  if (cached) metrics_.count_finished(JobState::kSucceeded, 0, false);
  notify_changed();
  return {cached ? SubmitKind::kCached : SubmitKind::kCreated, inserted.job};
}

std::optional<JobRecord> JobManager::get(const std::string& id) const { return store_.get(id); }

std::optional<std::size_t> JobManager::queue_position(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < queue_.size(); ++i)
    if (queue_[i] == id) return i;
  return std::nullopt;
}

std::optional<JobRecord> JobManager::wait(const std::string& id,
                                          SteadyClock::time_point deadline,
                                          std::optional<std::uint64_t> since_version) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    std::optional<JobRecord> job = store_.get(id);
    if (!job || is_terminal(job->state) || closed_) return job;
    if (since_version && job->version != *since_version) return job;
    if (changed_cv_.wait_until(lock, deadline) == std::cv_status::timeout) return store_.get(id);
  }
}

JobRecord JobManager::cancel(const std::string& id) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::optional<JobRecord> before = store_.get(id);
  if (!before) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  if (before->state == JobState::kCancelled) return *before;
  if (is_terminal(before->state))
    throw ProblemError(ProblemCode::kJobFinished,
                       "job " + id + " has already ended " + to_string(before->state));
  std::optional<JobRecord> after;
  if (before->state == JobState::kQueued) {
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (*it == id) {
        queue_.erase(it);
        break;
      }
    after = store_.update(id, [](JobRecord& j) {
      j.state = JobState::kCancelled;
      j.cancel_requested = true;
      j.finished_at = WallClock::now();
      j.error = JobError{kJobErrorCancelled, "cancelled by request before it started"};
      return true;
    });
  } else {
    if (const auto it = running_.find(id); it != running_.end())
      it->second->store(static_cast<int>(StopReason::kCancel));
    after = store_.update(id, [](JobRecord& j) {
      if (j.cancel_requested) return false;
      j.cancel_requested = true;
      return true;
    });
  }
  lock.unlock();
  if (after && after->state == JobState::kCancelled) {
    metrics_.count_finished(JobState::kCancelled, 0, false);
    log_transition(*after, "cancel");
  } else if (after) {
    log::info("job_cancel_requested", {{"job_id", id}});
  }
  notify_changed();
  if (!after) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  return *after;
}

JobRecord JobManager::remove(const std::string& id) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::optional<JobRecord> job = store_.get(id);
  if (!job) throw ProblemError(ProblemCode::kNotFound, "no job " + id);
  if (!is_terminal(job->state))
    throw ProblemError(ProblemCode::kJobActive, "job " + id + " is " + to_string(job->state) +
                                                    ": cancel it first, or wait for it to end");
  store_.erase(id);
  lock.unlock();
  log::info("job_deleted", {{"job_id", id}});
  notify_changed();
  return *job;
}

JobPage JobManager::list(std::size_t limit, std::optional<std::uint64_t> before,
                         std::optional<JobState> state) const {
  return store_.list(limit, before, state);
}

std::optional<Assignment> JobManager::take() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    queue_cv_.wait(lock, [&] { return closed_ || !queue_.empty(); });
    if (closed_) return std::nullopt;
    const std::string id = queue_.front();
    queue_.pop_front();
    const auto job = store_.update(id, [](JobRecord& j) {
      if (j.state != JobState::kQueued) return false;
      j.state = JobState::kRunning;
      j.started_at = WallClock::now();
      return true;
    });
    if (!job || job->state != JobState::kRunning) continue;  // gone meanwhile
    auto stop = std::make_shared<std::atomic<int>>(static_cast<int>(StopReason::kNone));
    running_.emplace(id, stop);
    lock.unlock();
    log_transition(*job, "worker");
    notify_changed();
    return Assignment{id, job->scenario, stop};
  }
}

void JobManager::report_progress(const std::string& id, const JobProgress& progress) {
  store_.update(id, [&](JobRecord& j) {
    if (j.state != JobState::kRunning) return false;
    j.progress = progress;
    return true;
  });
  notify_changed();
}

void JobManager::report_finished(const std::string& id, const Outcome& outcome) {
  const auto job = store_.update(id, [&](JobRecord& j) {
    j.state = outcome.state;
    j.error = outcome.error;
    j.finished_at = WallClock::now();
    if (outcome.result) {
      j.result = outcome.result;
      j.plan_status = outcome.plan_status;
      j.energy_J = outcome.energy_J;
    }
    return true;
  });
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(id);
  }
  idle_cv_.notify_all();
  metrics_.count_finished(outcome.state, outcome.solve_seconds, true);
  if (job) {
    if (job->state == JobState::kSucceeded && job->result) store_.remember_result(*job);
    log_transition(*job, "");
  }
  notify_changed();
}

void JobManager::stop_accepting() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    accepting_ = false;
  }
  notify_changed();
}

void JobManager::cancel_queued(const JobError& why) {
  std::deque<std::string> queued;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued.swap(queue_);
  }
  for (const std::string& id : queued) {
    const auto job = store_.update(id, [&](JobRecord& j) {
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
  notify_changed();
}

void JobManager::stop_running(StopReason why) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, stop] : running_) {
    int expected = static_cast<int>(StopReason::kNone);
    stop->compare_exchange_strong(expected, static_cast<int>(why));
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
  queue_cv_.notify_all();
  changed_cv_.notify_all();
}

bool JobManager::accepting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return accepting_;
}

bool JobManager::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

std::size_t JobManager::queue_depth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

std::size_t JobManager::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_.size();
}

void JobManager::expire(WallClock::time_point now) {
  const std::vector<std::string> expired = store_.expire(now);
  for (const std::string& id : expired) log::info("job_expired", {{"job_id", id}});
  if (!expired.empty()) notify_changed();
}

void JobManager::janitor() {
  std::unique_lock<std::mutex> lock(janitor_mutex_);
  while (!janitor_stop_) {
    janitor_cv_.wait_for(lock, std::chrono::seconds(1));
    if (janitor_stop_) break;
    lock.unlock();
    expire(WallClock::now());
    lock.lock();
  }
}

}  // namespace buoyplan::service
