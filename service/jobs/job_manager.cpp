#include "service/jobs/job_manager.h"

#include <sys/random.h>

#include <algorithm>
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
  job.name = request.name;
  job.parent = request.parent;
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
  } else if (request.parent.empty() && store_.queue_depth() >= queue_capacity_) {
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
  for (const JobRecord& child : children(id)) {
    if (!is_terminal(child.state)) {
      try {
        cancel(child.id);
      } catch (const ProblemError&) {  // it ended or went meanwhile
      }
    }
    store_.erase(child.id);
  }
  store_.erase(id);
  log::info("job_deleted", {{"job_id", id}});
  return *job;
}

bool JobManager::record_replan(const std::string& id, std::string request, std::string plan) {
  if (limits_.max_replans_kept == 0) return false;
  ReplanRecord replan;
  replan.received_at = WallClock::now();
  replan.request = std::make_shared<const std::string>(std::move(request));
  replan.plan = std::make_shared<const std::string>(std::move(plan));
  return store_
      .update(id,
              [&](JobRecord& job) {
                // Decided afresh on each call: a shared store may apply it again (a retry).
                replan.index = job.replans.empty() ? 0 : job.replans.back().index + 1;
                job.replans.push_back(replan);
                const std::size_t over = job.replans.size() - std::min(job.replans.size(),
                                                                       limits_.max_replans_kept);
                job.replans.erase(job.replans.begin(), job.replans.begin() + over);
                return true;
              })
      .has_value();
}

JobPage JobManager::list(std::size_t limit, std::optional<std::uint64_t> before,
                         std::optional<JobState> state) const {
  return store_.list(limit, before, state);
}

std::vector<JobRecord> JobManager::children(const std::string& parent) const {
  constexpr std::size_t kPage = 100;
  std::vector<JobRecord> found;
  std::optional<std::uint64_t> before;
  do {
    const JobPage page = store_.list(kPage, before, std::nullopt);
    for (const JobRecord& job : page.jobs)
      if (job.parent == parent) found.push_back(job);
    before = page.next;
  } while (before);
  return found;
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

}  // namespace buoyplan::service
