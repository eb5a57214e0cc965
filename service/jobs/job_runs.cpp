// JobManager's side of the workers: taking a job (one attempt), the attempt's fenced writes
// (progress and its end), letting it go, and keeping this process's leases. The clients' side
// (submit, cancel, wait, list) and the lifecycle are in job_manager.cpp.
#include <cstdio>

#include "service/app/log.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {

std::string JobManager::orphaned_because(const std::string& parent) const {
  if (parent.empty()) return {};
  const std::optional<JobRecord> p = store_.get_status(parent);
  if (!p) return "its fleet job " + parent + " is gone";
  if (is_terminal(p->state)) return "its fleet job " + parent + " has ended " + to_string(p->state);
  if (p->cancel_requested) return "its fleet job " + parent + " is being cancelled";
  return {};
}

std::optional<JobRecord> JobManager::start(const Lease& lease) {
  const int max_attempts = limits_.max_attempts;
  const std::optional<JobRecord> before = store_.get_status(lease.job_id);
  const std::string orphaned = before ? orphaned_because(before->parent) : std::string();
  bool changed = false;
  const auto job = store_.update(lease.job_id, [&](JobRecord& j) {
    changed = false;  // a shared store may apply the change more than once (a retry)
    if (is_terminal(j.state)) return false;
    const auto now = WallClock::now();
    changed = true;
    if (!orphaned.empty()) {
      j.state = JobState::kCancelled;
      j.cancel_requested = true;
      j.error = JobError{kJobErrorCancelled, "cancelled: " + orphaned};
    } else if (j.state == JobState::kRunning && j.cancel_requested) {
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
      running_[job->id] = Running{stop, held, SteadyClock::now(), job->parent};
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
        // A cancel from another replica, or a child its fleet no longer wants.
        const std::optional<JobRecord> now = store_.get_status(id);
        int expected = static_cast<int>(StopReason::kNone);
        if (!now || now->cancel_requested || !orphaned_because(job.parent).empty())
          job.stop->compare_exchange_strong(expected, static_cast<int>(StopReason::kCancel));
      } catch (const StoreUnavailable& e) {
        log::warn("lease_not_renewed", {{"job_id", id}, {"reason", e.what()}});
      }
    }
    lock.lock();
  }
}

}  // namespace buoyplan::service
