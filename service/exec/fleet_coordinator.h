// A fleet job (issue 26) is coordinated, not solved: its coordinator runs the assignment
// search (solve_fleet, which calls no optimiser itself) in a thread of this process, and
// hands each round's tours to the job store as child jobs, which any worker takes (the
// local pool; with a shared store, every worker of every machine) with leases, attempts
// and the result cache as for any job. The coordinator holds no worker slot while it
// waits; the fleet job stays this process's running job (JobManager renews its lease).
//
// A child's Idempotency-Key is derived from its parent's id and its text, so that a search
// run again (the coordinator's process died, and another worker took the fleet job after
// its lease) finds the same children, and ends with the same plan. Children are admitted
// beyond the queue's capacity (SubmitRequest::parent); a store with no room is waited for.
#pragma once

#include <atomic>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "service/jobs/job_manager.h"

// No solver header here: the HTTP layer includes this one after httplib, whose <resolv.h>
// defines a macro Eigen's headers use as a name (../shared/TOOLCHAIN.md).
namespace buoyplan {
struct Scenario;
struct Plan;
}  // namespace buoyplan

namespace buoyplan::service {

// Whether a canonical scenario is a fleet's (mission.type "fleet").
bool is_fleet_scenario(const std::string& canonical);

// The child job of one tour of a fleet job: the tour as a scenario document with the
// fleet document's "origin" and "start_time", its owner the parent's.
SubmitRequest child_request(const std::string& parent_id, const std::string& owner,
                            const nlohmann::json& fleet_document, const Scenario& tour);

// The plan of a child job: a succeeded child's plan document read as the tour's plan; a
// child that failed, was cancelled, is gone or has not ended (nullopt, or not terminal), a
// plan with that status (failed or cancelled) and why.
Plan child_plan(const std::optional<JobRecord>& child, const Scenario& tour);

class FleetCoordinator {
 public:
  // capacity: fleet jobs coordinated at once; job_time_limit_s: the server's limit of a
  // job, named by a fleet job's time_limit end.
  FleetCoordinator(JobManager& jobs, int capacity, double job_time_limit_s);
  ~FleetCoordinator();  // joins
  FleetCoordinator(const FleetCoordinator&) = delete;
  FleetCoordinator& operator=(const FleetCoordinator&) = delete;

  // Starts coordinating the job in a thread of its own and returns true; false when it is
  // not a fleet job, or every coordinator is busy (the worker then solves it as any job:
  // its tours one after another in one solver process).
  bool take(const Assignment& job);
  // Returns when every coordination has ended (they end soon after JobManager::close()).
  void join();

 private:
  struct Coordination {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  void coordinate(const Assignment& job);
  void reap_locked();  // joins the coordinations that have ended

  JobManager& jobs_;
  const int capacity_;
  const double job_time_limit_s_;
  std::mutex mutex_;
  std::list<Coordination> running_;
};

}  // namespace buoyplan::service
