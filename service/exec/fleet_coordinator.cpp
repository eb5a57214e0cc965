#include "service/exec/fleet_coordinator.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "api/clock_time.h"
#include "api/geo.h"
#include "api/plan_json.h"
#include "api/scenario_document.h"
#include "api/scenario_json.h"
#include "service/app/log.h"
#include "service/cli/command.h"  // plan_found
#include "service/exec/plan_outcome.h"
#include "service/exec/worker_pool.h"
#include "service/http/problem.h"
#include "solver/fleet.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// How long a coordinator waits for a change of a child before it looks at all of them
// again (and at its own stop), and before it submits again to a store with no room.
constexpr auto kChildPoll = std::chrono::milliseconds(500);
constexpr auto kStoreRetry = std::chrono::seconds(1);

std::string hex(std::uint64_t x) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(x));
  return text;
}

std::string dump(const Json& document) {
  return document.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Plan plan_saying(const Scenario& tour, PlanStatus status, std::string message) {
  Plan plan;
  plan.params = tour.params;
  plan.status = status;
  plan.message = std::move(message);
  return plan;
}

// One run of a fleet job's search: its children, their count, its progress and its stop.
class FleetRun {
 public:
  FleetRun(JobManager& jobs, const Assignment& parent, const Json& document, std::string owner)
      : jobs_(jobs), parent_(parent), document_(document), owner_(std::move(owner)) {}

  // Why the run stops (kNone: it goes on): the parent's stop flag, or the server stopping.
  StopReason why() const {
    const auto asked = static_cast<StopReason>(parent_.stop->load());
    if (asked != StopReason::kNone) return asked;
    return jobs_.accepting() && !jobs_.closed() ? StopReason::kNone : StopReason::kShutdown;
  }

  std::vector<Plan> solve(const std::vector<Scenario>& tours) {
    std::vector<std::string> ids, refusals;
    for (const Scenario& tour : tours) {
      std::string refused;
      ids.push_back(submit(tour, refused));
      refusals.push_back(std::move(refused));
    }
    await(ids);
    std::vector<Plan> plans;
    for (std::size_t i = 0; i < tours.size(); ++i)
      plans.push_back(ids[i].empty() ? plan_saying(tours[i], PlanStatus::kFailed, refusals[i])
                                     : child_plan(fetch(ids[i]), tours[i]));
    return plans;
  }

  bool progress(const IterationSummary& summary) {
    iteration_ = summary.iteration;
    if (std::isfinite(summary.best_energy_J)) best_energy_J_ = summary.best_energy_J;
    report();
    return why() == StopReason::kNone;
  }

 private:
  // The child's id; "" when it was refused (why in `refused`) or the run stopped first.
  std::string submit(const Scenario& tour, std::string& refused) {
    const SubmitRequest request = child_request(parent_.id, owner_, document_, tour);
    while (why() == StopReason::kNone) {
      try {
        const SubmitResult submitted = jobs_.submit(request);
        ++children_.total;
        return submitted.job.id;
      } catch (const ProblemError& e) {
        if (e.code != ProblemCode::kQueueFull && e.code != ProblemCode::kInsufficientStorage) {
          refused = "its child job was refused: " + e.detail;
          return {};
        }
      } catch (const StoreUnavailable& e) {
        log::warn("fleet_child_waiting_for_store", {{"job_id", parent_.id}, {"reason", e.what()}});
      }
      std::this_thread::sleep_for(kStoreRetry);
    }
    refused = "stopped before its child job was submitted";
    return {};
  }

  // Until every child has ended, or the run stops (then its unfinished children are
  // cancelled, unless a run of the fleet job elsewhere will want them).
  void await(const std::vector<std::string>& ids) {
    std::vector<bool> ended(ids.size(), false);
    for (std::size_t i = 0; i < ids.size(); ++i) ended[i] = ids[i].empty();
    for (;;) {
      std::optional<std::pair<std::string, std::uint64_t>> unfinished;
      try {
        for (std::size_t i = 0; i < ids.size(); ++i) {
          if (ended[i]) continue;
          const std::optional<JobRecord> child = jobs_.status(ids[i]);
          if (!child || is_terminal(child->state)) {
            ended[i] = true;
            ++children_.done;
            report();
          } else if (!unfinished) {
            unfinished = {{ids[i], child->version}};
          }
        }
        if (!unfinished) return;
        if (const StopReason stop = why(); stop != StopReason::kNone) {
          if (stop == StopReason::kCancel || !jobs_.shared_store()) cancel_unfinished(ids, ended);
          return;
        }
        jobs_.wait(unfinished->first, Clock::now() + kChildPoll, unfinished->second);
      } catch (const StoreUnavailable& e) {
        log::warn("fleet_child_waiting_for_store", {{"job_id", parent_.id}, {"reason", e.what()}});
        if (why() != StopReason::kNone) return;
        std::this_thread::sleep_for(kStoreRetry);
      }
    }
  }

  void cancel_unfinished(const std::vector<std::string>& ids, const std::vector<bool>& ended) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ended[i]) continue;
      try {
        jobs_.cancel(ids[i]);
      } catch (const ProblemError&) {  // it ended or went meanwhile
      }
    }
  }

  std::optional<JobRecord> fetch(const std::string& id) const {
    try {
      return jobs_.get(id);
    } catch (const StoreUnavailable&) {
      return std::nullopt;
    }
  }

  void report() {
    JobProgress progress;
    progress.phase = "fleet";
    progress.iteration = iteration_;
    progress.best_energy_J = best_energy_J_;
    progress.elapsed_s = std::chrono::duration<double>(Clock::now() - started_).count();
    progress.children = children_;
    try {
      jobs_.report_progress(parent_, progress);
    } catch (const StoreUnavailable&) {
      // Progress is a hint: the next report replaces it.
    }
  }

  JobManager& jobs_;
  const Assignment& parent_;
  const Json& document_;
  const std::string owner_;
  const Clock::time_point started_ = Clock::now();
  ChildCount children_;
  int iteration_ = 0;
  std::optional<double> best_energy_J_;
};

}  // namespace

bool is_fleet_scenario(const std::string& canonical) {
  const Json document = Json::parse(canonical, nullptr, false);
  if (!document.is_object() || !document.contains("mission")) return false;
  const Json& mission = document["mission"];
  return mission.is_object() && mission.value("type", "") == fleet_module().name;
}

SubmitRequest child_request(const std::string& parent_id, const std::string& owner,
                            const Json& fleet_document, const Scenario& tour) {
  Json document = api::scenario_to_json(tour);
  for (const char* echo : {"origin", "start_time"})
    if (fleet_document.contains(echo)) document[echo] = fleet_document[echo];
  SubmitRequest request;
  request.scenario = dump(document);
  request.scenario_hash = fingerprint(request.scenario);
  // A space: no client's Idempotency-Key holds one (jobs.cpp), so none can be this.
  request.idempotency_key = "fleet-child " + parent_id + " " + hex(request.scenario_hash);
  request.body_hash = request.scenario_hash;
  request.owner = owner;
  request.parent = parent_id;
  return request;
}

Plan child_plan(const std::optional<JobRecord>& child, const Scenario& tour) {
  if (!child) return plan_saying(tour, PlanStatus::kFailed, "its child job is gone");
  const std::string why = child->error ? child->error->message : std::string();
  switch (child->state) {
    case JobState::kSucceeded:
      if (!child->result)
        return plan_saying(tour, PlanStatus::kFailed, "child job " + child->id + " has no plan");
      try {
        return api::plan_from_json(Json::parse(*child->result), tour);
      } catch (const std::exception& e) {
        return plan_saying(tour, PlanStatus::kFailed,
                           "child job " + child->id + "'s plan does not read back: " + e.what());
      }
    case JobState::kFailed:
      // Its plan, when it wrote one (an infeasible or failed tour is a plan the search
      // judges, as in one process); one stopped at the server's time limit says cancelled,
      // which would stop the search: that is a tour out of time.
      if (child->result) try {
          Plan plan = api::plan_from_json(Json::parse(*child->result), tour);
          if (plan.status == PlanStatus::kCancelled) plan.status = PlanStatus::kTimeLimit;
          if (plan.message.empty()) plan.message = why;
          return plan;
        } catch (const std::exception&) {
          // no plan that reads back: the error says why
        }
      return plan_saying(tour, PlanStatus::kFailed, "child job " + child->id + " failed: " + why);
    case JobState::kCancelled:
      return plan_saying(tour, PlanStatus::kCancelled,
                         "child job " + child->id + " was cancelled: " + why);
    case JobState::kQueued:
    case JobState::kRunning:
      break;
  }
  return plan_saying(tour, PlanStatus::kCancelled,
                     "stopped before child job " + child->id + " ended");
}

FleetCoordinator::FleetCoordinator(JobManager& jobs, int capacity, double job_time_limit_s)
    : jobs_(jobs), capacity_(capacity), job_time_limit_s_(job_time_limit_s) {}

FleetCoordinator::~FleetCoordinator() { join(); }

bool FleetCoordinator::take(const Assignment& job) {
  if (!job.scenario || !is_fleet_scenario(*job.scenario)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  reap_locked();
  if (static_cast<int>(running_.size()) >= capacity_) {
    log::info("fleet_solved_in_one_worker",
              {{"job_id", job.id}, {"reason", "every fleet coordinator is busy"}});
    return false;
  }
  auto done = std::make_shared<std::atomic<bool>>(false);
  running_.push_back({std::thread([this, job, done] {
                        coordinate(job);
                        done->store(true);
                      }),
                      done});
  return true;
}

void FleetCoordinator::reap_locked() {
  for (auto it = running_.begin(); it != running_.end();) {
    if (!it->done->load()) {
      ++it;
      continue;
    }
    it->thread.join();
    it = running_.erase(it);
  }
}

void FleetCoordinator::join() {
  std::list<Coordination> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    all.swap(running_);
  }
  for (Coordination& c : all) c.thread.join();
}

void FleetCoordinator::coordinate(const Assignment& job) {
  log::info("fleet_coordinating", {{"job_id", job.id}, {"attempt", job.attempt}});
  Outcome outcome;
  StopReason why = StopReason::kNone;
  try {
    const Json document = Json::parse(*job.scenario);
    const Scenario scenario = api::parse_scenario(document);
    const std::optional<JobRecord> record = jobs_.status(job.id);
    FleetRun run(jobs_, job, document, record ? record->owner : std::string());
    const Plan plan = solve_fleet(
        scenario, [&](const std::vector<Scenario>& tours) { return run.solve(tours); },
        [&](const IterationSummary& summary) { return run.progress(summary); });
    why = run.why();
    // The plan document as `buoyplan solve` writes it, read as the worker reads a child's.
    const std::optional<ParsedPlan> parsed = parse_plan_output(dump(api::plan_to_json(
        plan, scenario, api::parse_origin(document), api::parse_start_time(document))));
    outcome = plan_outcome(parsed.value(), plan_found(plan.status), why, job_time_limit_s_);
  } catch (const std::exception& e) {
    why = static_cast<StopReason>(job.stop->load());
    outcome.state = JobState::kFailed;
    outcome.error = JobError{kJobErrorInternal, std::string("the fleet search failed: ") + e.what()};
  }
  // Another attempt runs the fleet job now, or another worker will (a server stopping with
  // a shared store): this one writes nothing; its children are theirs.
  if (why == StopReason::kLeaseLost || (why == StopReason::kShutdown && jobs_.shared_store())) {
    jobs_.release(job);
    return;
  }
  finish_job(jobs_, job, outcome);
}

}  // namespace buoyplan::service
