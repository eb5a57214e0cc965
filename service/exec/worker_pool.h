// The worker pool: a thread per slot, each taking jobs from the JobManager and running every
// one in a child process of this binary (the solve child of child_protocol.h): Debian's
// Ipopt/MUMPS must never run two solves in one process, a crash then fails only its job,
// and cancel is a signal. The HTTP threads never solve. A fleet job is handed to a fleet
// coordinator (fleet_coordinator.h), and its slot takes the next job at once.
#pragma once

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "service/exec/child_process.h"
#include "service/exec/fleet_coordinator.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {

struct WorkerOptions {
  int count = 1;
  std::string executable = "/proc/self/exe";  // the binary of this very process
  double job_time_limit_s = 600;              // then SIGTERM (the job fails: time_limit)
  double kill_grace_s = 2;                    // then SIGKILL
  double progress_interval_s = 0.1;           // progress is passed on at most this often
  std::size_t memory_limit_bytes = std::size_t{2} << 30;  // each child's RLIMIT_AS; 0 = none
  int fleet_coordinators = 8;  // fleet jobs fanned out at once (FleetCoordinator)
};

// Turns what a child did into the job's end. Pure: unit-testable without processes.
// why_stopped: what made us signal the child (kNone when we did not; never kLeaseLost,
// whose child's end is not written).
Outcome interpret_child_exit(const ChildExit& exit, StopReason why_stopped,
                             const std::string& stderr_tail, double job_time_limit_s,
                             std::size_t memory_limit_bytes = 0);

// Reports a job's end, kept until the store takes it: a store that is down for a while
// loses nothing a worker has finished (unless this process stops meanwhile, or the job's
// lease is found lost when the store is back; then another worker runs the job again).
void finish_job(JobManager& jobs, const Assignment& job, const Outcome& outcome);

class WorkerPool {
 public:
  WorkerPool(JobManager& jobs, WorkerOptions options);
  ~WorkerPool();  // joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void start();
  // Returns when every worker thread has ended (after JobManager::close()).
  void join();

  int size() const { return options_.count; }
  int busy() const { return busy_.load(); }

 private:
  void loop();
  void run(const Assignment& job);
  void progress(const Assignment& job, const JobProgress& progress);

  JobManager& jobs_;
  const WorkerOptions options_;
  FleetCoordinator fleets_;
  std::vector<std::thread> threads_;
  std::atomic<int> busy_{0};
};

}  // namespace buoyplan::service
