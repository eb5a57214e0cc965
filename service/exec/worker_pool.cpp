#include "service/exec/worker_pool.h"

#include <signal.h>

#include <chrono>
#include <cstring>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "service/app/log.h"
#include "service/exec/child_protocol.h"
#include "service/exec/plan_outcome.h"
#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

using Clock = std::chrono::steady_clock;

std::string signal_text(int sig) {
  const char* name = strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
}

JobError error(const char* code, std::string message) { return JobError{code, std::move(message)}; }

// Another attempt runs the job now: this one writes nothing more (kLeaseLost stays).
bool lease_lost(const Assignment& job) {
  return job.stop->load() == static_cast<int>(StopReason::kLeaseLost);
}

std::string last_words(const std::string& tail) {
  return tail.empty() ? std::string() : ": " + tail;
}

}  // namespace

Outcome interpret_child_exit(const ChildExit& exit, StopReason why, const std::string& tail,
                             double job_time_limit_s, std::size_t memory_limit_bytes) {
  Outcome o;
  o.solve_seconds = exit.wall_s;
  if (!exit.spawned) {
    o.error = error(kJobErrorInternal, "could not start a worker process: " + exit.spawn_error);
    return o;
  }
  if (exit.signaled) {
    if (why != StopReason::kNone) {
      o = stopped_outcome(why, job_time_limit_s);
      o.solve_seconds = exit.wall_s;
      if (exit.killed) o.error->message += " (the worker was killed after the grace period)";
      return o;
    }
    o.error = error(kJobErrorWorkerCrashed,
                    "the worker process died of " + signal_text(exit.signal) + last_words(tail));
    return o;
  }
  if (exit.exit_code == kExitOk || exit.exit_code == kExitInfeasible) {
    const std::optional<ParsedPlan> plan =
        exit.output_truncated ? std::nullopt : parse_plan_output(exit.output);
    if (!plan) {
      o.error = error(kJobErrorInternal, exit.output_truncated
                                             ? "the worker's plan exceeded the output limit"
                                             : "the worker wrote no valid plan" + last_words(tail));
      return o;
    }
    o = plan_outcome(*plan, exit.exit_code == kExitOk, why, job_time_limit_s);
    o.solve_seconds = exit.wall_s;
    return o;
  }
  if (exit.exit_code == kExitOutOfMemory) {
    o.error = error(
        kJobErrorMemoryLimit,
        "the solve ran out of memory" +
            (memory_limit_bytes > 0 ? " (this server's limit of a job is " +
                                          number_text(memory_limit_bytes / 1048576.0) + " MiB)"
                                    : std::string()));
    return o;
  }
  if (exit.exit_code == kExitBadInput) {
    o.error = error(kJobErrorInvalidInput, "the worker rejected the scenario" + last_words(tail));
    return o;
  }
  o.error = error(kJobErrorInternal, "the worker exited with code " +
                                         std::to_string(exit.exit_code) + last_words(tail));
  return o;
}

WorkerPool::WorkerPool(JobManager& jobs, WorkerOptions options)
    : jobs_(jobs),
      options_(std::move(options)),
      fleets_(jobs, options_.fleet_coordinators, options_.job_time_limit_s) {}

WorkerPool::~WorkerPool() { join(); }

void WorkerPool::start() {
  for (int i = 0; i < options_.count; ++i) threads_.emplace_back([this] { loop(); });
}

void WorkerPool::join() {
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  fleets_.join();
}

void WorkerPool::loop() {
  for (;;) {
    std::optional<Assignment> job;
    try {
      job = jobs_.take();
    } catch (const StoreUnavailable& e) {  // Redis is down: try again, it comes back
      log::warn("worker_waiting_for_store", {{"reason", e.what()}});
      std::this_thread::sleep_for(std::chrono::seconds(1));
      continue;
    }
    if (!job) return;
    if (fleets_.take(*job)) continue;
    ++busy_;
    run(*job);
    --busy_;
  }
}

void finish_job(JobManager& jobs, const Assignment& job, const Outcome& outcome) {
  for (int attempt = 0;; ++attempt) {
    try {
      jobs.report_finished(job, outcome);
      return;
    } catch (const StoreUnavailable& e) {
      if (attempt % 10 == 0)
        log::warn("job_end_waiting_for_store", {{"job_id", job.id}, {"reason", e.what()}});
      if (jobs.closed()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      if (lease_lost(job)) {
        jobs.release(job);
        return;
      }
    }
  }
}

void WorkerPool::progress(const Assignment& job, const JobProgress& progress) {
  try {
    jobs_.report_progress(job, progress);
  } catch (const StoreUnavailable&) {
    // Progress is a hint: the next line replaces it.
  }
}

void WorkerPool::run(const Assignment& job) {
  ChildSpec spec;
  spec.path = options_.executable;
  spec.argv = solve_child_argv();
  spec.input = *job.scenario;
  spec.kill_grace_s = options_.kill_grace_s;
  spec.memory_limit_bytes = options_.memory_limit_bytes;

  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options_.job_time_limit_s));
  const auto interval = std::chrono::duration<double>(options_.progress_interval_s);
  StopReason why = StopReason::kNone;
  pid_t child = -1;
  std::string tail;  // stderr that is not progress: the child's last words
  std::optional<JobProgress> pending;
  Clock::time_point last_report{};
  bool killed = false;  // the child, for a lost lease

  ChildHooks hooks;
  hooks.started = [&](pid_t pid) {
    child = pid;
    log::event(log::Level::kDebug, "worker_started", {{"job_id", job.id}, {"pid", pid}});
  };
  hooks.stderr_line = [&](std::string_view line) {
    if (std::optional<JobProgress> p = parse_progress_line(line)) {
      pending = std::move(p);
    } else if (!line.empty()) {
      tail += (tail.empty() ? "" : " | ") + std::string(line);
      if (tail.size() > 2048) tail.erase(0, tail.size() - 2048);
    }
  };
  hooks.should_stop = [&] {
    // A lost lease kills the child at once: its plan would be refused, and the attempt
    // that holds the job now is solving it already (no SIGTERM and grace for a best plan).
    if (lease_lost(job)) {
      if (!killed && child > 0) {
        kill(child, stop_signal(StopReason::kLeaseLost));
        killed = true;
        log::warn("worker_stopping", {{"job_id", job.id},
                                      {"attempt", job.attempt},
                                      {"pid", child},
                                      {"reason", to_string(StopReason::kLeaseLost)}});
      }
      return true;
    }
    // Progress is passed on here, at most every interval, not on every line.
    if (pending && Clock::now() - last_report >= interval) {
      progress(job, *pending);
      pending.reset();
      last_report = Clock::now();
    }
    if (why == StopReason::kNone) {
      const auto asked = static_cast<StopReason>(job.stop->load());
      if (asked == StopReason::kCancel || asked == StopReason::kShutdown)
        why = asked;
      else if (Clock::now() >= deadline)
        why = StopReason::kTimeLimit;
      if (why != StopReason::kNone)
        log::info("worker_stopping", {{"job_id", job.id}, {"reason", to_string(why)}});
    }
    return why != StopReason::kNone;
  };

  const ChildExit exit = run_child(spec, hooks);
  if (lease_lost(job)) {  // also when lost while the child was ending: nothing is written
    jobs_.release(job);
    return;
  }
  if (pending) progress(job, *pending);
  if (exit.signaled && why == StopReason::kNone)
    log::warn("worker_crashed", {{"job_id", job.id}, {"pid", exit.pid}, {"signal", exit.signal}});
  if (why == StopReason::kShutdown && jobs_.shared_store()) {
    jobs_.release(job);  // another worker runs it again; nothing is lost
    return;
  }
  finish_job(jobs_, job, interpret_child_exit(exit, why, tail, options_.job_time_limit_s,
                                   options_.memory_limit_bytes));
}

}  // namespace buoyplan::service
