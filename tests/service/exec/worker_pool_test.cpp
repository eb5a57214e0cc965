// Unit tests of service/exec/worker_pool: workers: a child's exit becomes the job's end; a job
// taken again is stopped.
#include "tests/service/helpers.h"

TEST_CASE("a worker's exit becomes the job's end") {
  ChildExit exit;
  exit.spawned = true;
  exit.wall_s = 1.5;
  SUBCASE("exit 0 with a plan: succeeded") {
    exit.exited = true;
    exit.exit_code = 0;
    exit.output = "{\"status\": \"optimal\", \"energy_J\": 12.5}";
    const Outcome o = interpret_child_exit(exit, StopReason::kNone, "", 60);
    CHECK(o.state == JobState::kSucceeded);
    CHECK(o.plan_status == "optimal");
    CHECK(o.energy_J == 12.5);
    CHECK(*o.result == "{\"energy_J\":12.5,\"status\":\"optimal\"}");
  }
  SUBCASE("exit 3, infeasible: failed, the plan kept and its reason given") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.output = "{\"status\": \"infeasible\", \"message\": \"too much data\"}";
    const Outcome o = interpret_child_exit(exit, StopReason::kNone, "", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorInfeasible);
    CHECK(o.error->message == "too much data");
    CHECK(o.result);
  }
  SUBCASE("exit 3, failed without a proof: no_plan_found, not infeasible") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.output = "{\"status\": \"failed\", \"message\": \"failed (not proven infeasible)\"}";
    const Outcome o = interpret_child_exit(exit, StopReason::kNone, "", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorNoPlanFound);
    CHECK(o.result);
  }
  SUBCASE("exit 3 after our SIGTERM: cancelled with the partial plan") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.terminated = true;
    exit.output = "{\"status\": \"cancelled\"}";
    const Outcome o = interpret_child_exit(exit, StopReason::kCancel, "", 60);
    CHECK(o.state == JobState::kCancelled);
    CHECK(o.result);
    CHECK(interpret_child_exit(exit, StopReason::kTimeLimit, "", 60).error->code ==
          kJobErrorTimeLimit);
    CHECK(interpret_child_exit(exit, StopReason::kShutdown, "", 60).error->code ==
          kJobErrorShutdown);
  }
  SUBCASE("a signal nobody sent: failed, worker_crashed, naming the signal") {
    exit.signaled = true;
    exit.signal = 11;
    const Outcome o = interpret_child_exit(exit, StopReason::kNone, "double free", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorWorkerCrashed);
    CHECK(o.error->message.find("signal 11") != std::string::npos);
    CHECK(o.error->message.find("double free") != std::string::npos);
  }
  SUBCASE("killed after the grace period of a cancel: cancelled") {
    exit.signaled = true;
    exit.signal = 9;
    exit.killed = true;
    CHECK(interpret_child_exit(exit, StopReason::kCancel, "", 60).state == JobState::kCancelled);
  }
  SUBCASE("out of memory (exit 4, past RLIMIT_AS): failed, memory_limit, naming the limit") {
    exit.exited = true;
    exit.exit_code = 4;
    const Outcome o = interpret_child_exit(exit, StopReason::kNone, "", 60, std::size_t{1} << 30);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorMemoryLimit);
    CHECK(o.error->message.find("1024 MiB") != std::string::npos);
  }
  SUBCASE("garbage on stdout, or a spawn failure: failed, internal") {
    exit.exited = true;
    exit.exit_code = 0;
    exit.output = "not json";
    CHECK(interpret_child_exit(exit, StopReason::kNone, "", 60).error->code == kJobErrorInternal);
    ChildExit never;
    never.spawn_error = "posix_spawn: No such file";
    CHECK(interpret_child_exit(never, StopReason::kNone, "", 60).error->code == kJobErrorInternal);
  }
}

TEST_CASE("a worker whose job was taken again is told to stop and writes no progress, no end") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto a = jobs.submit(request("{\"x\":1}"));
  const auto taken = jobs.take();
  REQUIRE(taken);
  CHECK(taken->attempt == 1);
  jobs.report_progress(*taken, JobProgress{"nlp", 1, std::nullopt, 0.5});
  CHECK(jobs.get(a.job.id)->progress->elapsed_s == 0.5);
  CHECK(taken->stop->load() == static_cast<int>(StopReason::kNone));

  store.update(a.job.id, [](JobRecord& j) {  // as a worker elsewhere that took it again
    j.attempts = 2;
    j.progress.reset();
    return true;
  });
  jobs.report_progress(*taken, JobProgress{"nlp", 9, std::nullopt, 9});
  CHECK(!jobs.get(a.job.id)->progress);
  CHECK(taken->stop->load() == static_cast<int>(StopReason::kLeaseLost));
  jobs.cancel(a.job.id);  // a cancel does not make a lost lease a cancel
  CHECK(taken->stop->load() == static_cast<int>(StopReason::kLeaseLost));
  Outcome o;
  o.state = JobState::kSucceeded;
  o.result = std::make_shared<const std::string>("{\"status\":\"optimal\"}");
  jobs.report_finished(*taken, o);
  const auto job = jobs.get(a.job.id);
  CHECK(job->state == JobState::kRunning);
  CHECK(job->attempts == 2);
  CHECK(!job->result);
  CHECK(jobs.running() == 0);
}
