// Unit tests of service/exec/fleet_coordinator and the job manager's side of fleets: a
// fleet job's tours are child jobs of the memory store, solved by real workers (solve
// children of the buoyplan binary); cancel, a finished parent's queued child, and delete.
#include "tests/service/helpers.h"

#include "service/exec/fleet_coordinator.h"

namespace {

// One aircraft, one buoy on its way: its tour, one transit, solves in about a second (a
// minute under ThreadSanitizer, hence no time limit of the solver's to end it early).
const std::string kOneAircraftFleet =
    R"({"buoys":[{"id":"w1","position":[-1500,300],"data_bits":5e7}],)"
    R"("solver":{"time_limit_s":3600},)"
    R"("mission":{"type":"fleet","uavs":[{"id":"bravo","start":[300,0],"end":[-3000,300],)"
    R"("battery_J":40000}]}})";

SubmitRequest child_of(const std::string& parent, const std::string& scenario) {
  SubmitRequest child = request(scenario);
  child.parent = parent;
  return child;
}

// Ends a taken job succeeded with a plan.
void succeed(JobManager& jobs, const Assignment& taken) {
  Outcome done;
  done.state = JobState::kSucceeded;
  done.result = std::make_shared<const std::string>("{\"status\":\"optimal\"}");
  jobs.report_finished(taken, done);
}

// Takes the job and ends it succeeded.
void run_to_success(JobManager& jobs, const std::string& id) {
  const auto taken = jobs.take();
  REQUIRE(taken);
  REQUIRE(taken->id == id);
  succeed(jobs, *taken);
}

// The job's children once there are some (the coordinator submits them in its thread).
std::vector<JobRecord> children_when_submitted(const JobManager& jobs, const std::string& parent) {
  for (int look = 0; look < 600; ++look) {
    if (auto children = jobs.children(parent); !children.empty()) return children;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return {};
}

}  // namespace

TEST_CASE("a fleet job with one worker finishes, its tours solved by child jobs") {
  MemoryStore store({100, std::chrono::hours(1), 16});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  WorkerOptions options;
  options.count = 1;  // the coordinator must not hold it while its children wait
  options.executable = BUOYPLAN_BINARY;
  // No address-space limit: a sanitizer build's child maps terabytes of shadow memory, and
  // under the default 2 GiB ThreadSanitizer's allocator cannot start (SIGSEGV at init).
  options.memory_limit_bytes = 0;
  WorkerPool pool(jobs, options);
  pool.start();
  const std::string id = jobs.submit(request(kOneAircraftFleet)).job.id;
  const auto fleet = jobs.wait(id, SteadyClock::now() + std::chrono::seconds(120));
  jobs.close();
  pool.join();

  REQUIRE(fleet);
  CHECK(fleet->state == JobState::kSucceeded);
  const std::vector<JobRecord> children = jobs.children(id);
  REQUIRE(!children.empty());
  for (const JobRecord& child : children) {
    INFO("child error: " << (child.error ? child.error->message : std::string("none")));
    CHECK(child.state == JobState::kSucceeded);
    CHECK(child.parent == id);
  }
  REQUIRE(fleet->progress);
  CHECK(fleet->progress->phase == "fleet");
  REQUIRE(fleet->progress->children);
  CHECK(fleet->progress->children->total == static_cast<int>(children.size()));
  CHECK(fleet->progress->children->done == fleet->progress->children->total);
  const Json plan = Json::parse(*jobs.get(id)->result);
  REQUIRE(plan["fleet"].size() == 1);
  CHECK(plan["fleet"][0]["uav"] == "bravo");
  CHECK(plan["fleet"][0]["plan"].is_object());
  CHECK(fleet->energy_J == plan["energy_J"].get<double>());
}

TEST_CASE("cancelling a fleet job cancels its unfinished children, and it ends cancelled") {
  MemoryStore store({100, std::chrono::hours(1), 16});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  FleetCoordinator fleets(jobs, 1, 60);
  const std::string id = jobs.submit(request(kOneAircraftFleet)).job.id;
  const auto parent = jobs.take();
  REQUIRE(parent);
  REQUIRE(fleets.take(*parent));
  const std::vector<JobRecord> submitted = children_when_submitted(jobs, id);
  REQUIRE(!submitted.empty());
  CHECK(submitted[0].state == JobState::kQueued);  // no worker takes it here

  jobs.cancel(id);
  const auto fleet = jobs.wait(id, SteadyClock::now() + std::chrono::seconds(30));
  fleets.join();
  REQUIRE(fleet);
  CHECK(fleet->state == JobState::kCancelled);
  CHECK(fleet->error->code == kJobErrorCancelled);
  for (const JobRecord& child : jobs.children(id)) CHECK(child.state == JobState::kCancelled);
  jobs.close();
}

TEST_CASE("a queued child of a finished fleet job is cancelled when taken") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const std::string parent = jobs.submit(request("{\"fleet\":1}")).job.id;
  run_to_success(jobs, parent);
  const std::string orphan = jobs.submit(child_of(parent, "{\"tour\":1}")).job.id;
  const std::string other = jobs.submit(request("{\"x\":1}")).job.id;

  const auto taken = jobs.take();
  REQUIRE(taken);
  CHECK(taken->id == other);  // the orphan was passed over
  const auto child = jobs.get(orphan);
  CHECK(child->state == JobState::kCancelled);
  CHECK(child->error->code == kJobErrorCancelled);
  CHECK(child->error->message.find("has ended succeeded") != std::string::npos);
  jobs.close();
}

TEST_CASE("a child of a running fleet job is taken, even beyond the queue's capacity") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 1, 1);  // one queue slot
  const std::string parent = jobs.submit(request("{\"fleet\":1}")).job.id;
  REQUIRE(jobs.take());
  jobs.submit(request("{\"x\":1}"));  // the queue is full now
  CHECK(code_of([&] { jobs.submit(request("{\"x\":2}")); }) == ProblemCode::kQueueFull);
  const std::string child = jobs.submit(child_of(parent, "{\"tour\":1}")).job.id;
  CHECK(jobs.get(child)->parent == parent);
  REQUIRE(jobs.take());
  const auto taken = jobs.take();
  REQUIRE(taken);
  CHECK(taken->id == child);
  jobs.close();
}

TEST_CASE("deleting a finished fleet job deletes its children") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const std::string parent = jobs.submit(request("{\"fleet\":1}")).job.id;
  const auto fleet = jobs.take();
  REQUIRE(fleet);
  const std::string done = jobs.submit(child_of(parent, "{\"tour\":1}")).job.id;
  run_to_success(jobs, done);
  succeed(jobs, *fleet);
  const std::string queued = jobs.submit(child_of(parent, "{\"tour\":2}")).job.id;
  const std::string other = jobs.submit(request("{\"x\":1}")).job.id;
  CHECK(jobs.children(parent).size() == 2);

  jobs.remove(parent);
  CHECK(!jobs.get(parent));
  CHECK(!jobs.get(done));
  CHECK(!jobs.get(queued));
  CHECK(jobs.get(other));
  CHECK(code_of([&] { jobs.remove(other); }) == ProblemCode::kJobActive);
  jobs.close();
}

TEST_CASE("a tour's child job: the same tour of the same fleet job, the same text and key") {
  const Json fleet = Json::parse(R"({"origin":{"lat":54.5,"lon":10.4}})");
  const buoyplan::Scenario tour = buoyplan::api::parse_scenario(Json::parse(
      R"({"buoys":[{"id":"w1","position":[-1500,300],"data_bits":5e7}],)"
      R"("mission":{"type":"tour","start":[300,0],"end":[300,0]}})"));
  const SubmitRequest a = child_request("j1", "alice", fleet, tour);
  const SubmitRequest b = child_request("j1", "alice", fleet, tour);
  CHECK(a.scenario == b.scenario);
  CHECK(a.idempotency_key == b.idempotency_key);
  CHECK(a.scenario_hash == fingerprint(a.scenario));
  CHECK(a.parent == "j1");
  CHECK(a.owner == "alice");
  CHECK(Json::parse(a.scenario)["origin"] == fleet["origin"]);
  CHECK(child_request("j2", "alice", fleet, tour).idempotency_key != a.idempotency_key);
  CHECK(is_fleet_scenario(kOneAircraftFleet));
  CHECK(!is_fleet_scenario(a.scenario));
}
