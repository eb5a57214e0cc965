// Unit tests of service/jobs/job_manager: the job manager: queue, ids, cache, Idempotency-Keys,
// cancel, long-poll, shutdown.
#include "tests/service/helpers.h"

TEST_CASE("the job manager queues, refuses a full queue, and hands jobs to workers") {
  MemoryStore store({100, std::chrono::hours(1), 10});
  Metrics metrics;
  JobManager jobs(store, metrics, 2, 4);
  const auto a = jobs.submit(request("{\"a\":1}"));
  CHECK(a.kind == SubmitKind::kCreated);
  CHECK(a.job.state == JobState::kQueued);
  jobs.submit(request("{\"a\":2}"));
  try {
    jobs.submit(request("{\"a\":3}"));
    FAIL("a full queue accepted a job");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kQueueFull);
    CHECK(e.retry_after_s == 4);
  }
  CHECK(jobs.queue_position(a.job.id) == 0u);
  const auto taken = jobs.take();
  REQUIRE(taken);
  CHECK(taken->id == a.job.id);
  CHECK(jobs.get(a.job.id)->state == JobState::kRunning);
  CHECK(jobs.running() == 1);

  // Cancel of a running job asks its worker to stop; the worker reports the end.
  jobs.cancel(a.job.id);
  CHECK(taken->stop->load() == static_cast<int>(StopReason::kCancel));
  Outcome o;
  o.state = JobState::kCancelled;
  o.error = JobError{kJobErrorCancelled, "cancelled by request"};
  jobs.report_finished(*taken, o);
  CHECK(jobs.get(a.job.id)->state == JobState::kCancelled);
  CHECK(jobs.running() == 0);
  CHECK(code_of([&] { jobs.remove("nope"); }) == ProblemCode::kNotFound);
}

TEST_CASE("job ids are 128 random bits: distinct, and no id tells the next") {
  MemoryStore store({1000, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 500, 1);
  std::set<std::string> ids;
  std::array<int, 128> ones{};
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const std::string id = jobs.submit(request("{\"n\":" + std::to_string(i) + "}")).job.id;
    REQUIRE(id.size() == 33);  // "j" and 32 hex digits
    CHECK(id[0] == 'j');
    CHECK(id.find_first_not_of("0123456789abcdef", 1) == std::string::npos);
    ids.insert(id);
    for (int bit = 0; bit < 128; ++bit) {
      const int digit = std::stoi(id.substr(1 + bit / 4, 1), nullptr, 16);
      ones[bit] += (digit >> (3 - bit % 4)) & 1;
    }
  }
  CHECK(ids.size() == static_cast<std::size_t>(n));
  // Every bit varies: none is fixed by a prefix, a counter's high bits or a zero padding.
  for (int bit = 0; bit < 128; ++bit) {
    CHECK(ones[bit] > n / 4);
    CHECK(ones[bit] < 3 * n / 4);
  }
}

TEST_CASE("a success is remembered: the same scenario is answered from the cache") {
  MemoryStore store({100, std::chrono::hours(1), 10});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto first = jobs.submit(request("{\"x\":1}"));
  const auto taken = jobs.take();
  Outcome o;
  o.state = JobState::kSucceeded;
  o.result = std::make_shared<const std::string>("{\"status\":\"optimal\"}");
  o.plan_status = "optimal";
  jobs.report_finished(*taken, o);
  const auto second = jobs.submit(request("{\"x\":1}"));
  CHECK(second.kind == SubmitKind::kCached);
  CHECK(second.job.state == JobState::kSucceeded);
  CHECK(second.job.id != first.job.id);
  CHECK(*second.job.result == *o.result);
  const std::string text = metrics.render(Gauges{});  // two successes, one solve that ran
  CHECK(text.find("\nbuoyplan_jobs_finished_total{state=\"succeeded\"} 2\n") != std::string::npos);
  CHECK(text.find("\nbuoyplan_solve_duration_seconds_count 1\n") != std::string::npos);
  CHECK(code_of([&] { jobs.remove(first.job.id), jobs.remove(first.job.id); }) ==
        ProblemCode::kNotFound);
}

TEST_CASE("an Idempotency-Key replays its job, and refuses another body") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto a = jobs.submit(request("{\"x\":1}", "key"));
  const auto b = jobs.submit(request("{\"x\":1}", "key"));
  CHECK(b.kind == SubmitKind::kReplayed);
  CHECK(b.job.id == a.job.id);
  CHECK(code_of([&] { jobs.submit(request("{\"x\":2}", "key")); }) ==
        ProblemCode::kIdempotencyKeyReused);
}

TEST_CASE("a job keeps its name, a cached answer included") {
  MemoryStore store({100, std::chrono::hours(1), 10});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  SubmitRequest named = request("{\"x\":1}");
  named.name = "north";
  const auto first = jobs.submit(named);
  CHECK(jobs.get(first.job.id)->name == "north");
  Outcome o;
  o.state = JobState::kSucceeded;
  o.result = std::make_shared<const std::string>("{}");
  jobs.report_finished(*jobs.take(), o);
  named.name = "south";  // the same scenario, another name: the cache answers, named anew
  const auto second = jobs.submit(named);
  CHECK(second.kind == SubmitKind::kCached);
  CHECK(jobs.get(second.job.id)->name == "south");
  CHECK(jobs.get(first.job.id)->name == "north");
}

TEST_CASE("a replan is kept on its job: the latest max_replans_kept, numbered on") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobLimits limits;
  limits.max_replans_kept = 2;
  JobManager jobs(store, metrics, 8, 1, limits);
  const std::string id = jobs.submit(request("{\"x\":1}")).job.id;
  for (int i = 0; i < 3; ++i)
    CHECK(jobs.record_replan(id, "{\"n\":" + std::to_string(i) + "}", "{\"plan\":" +
                                                                         std::to_string(i) + "}"));
  const std::vector<ReplanRecord> kept = jobs.get(id)->replans;
  REQUIRE(kept.size() == 2);
  CHECK(kept[0].index == 1);
  CHECK(*kept[0].request == "{\"n\":1}");
  CHECK(kept[1].index == 2);
  CHECK(*kept[1].plan == "{\"plan\":2}");
  CHECK(kept[0].received_at <= kept[1].received_at);
  CHECK(store.bytes() == stored_bytes(*jobs.get(id)));
  CHECK(!jobs.record_replan("nobody", "{}", "{}"));

  limits.max_replans_kept = 0;  // none kept
  MemoryStore other({100, std::chrono::hours(1), 0});
  JobManager keeps_none(other, metrics, 8, 1, limits);
  const std::string unkept = keeps_none.submit(request("{\"x\":1}")).job.id;
  CHECK(!keeps_none.record_replan(unkept, "{}", "{}"));
  CHECK(keeps_none.get(unkept)->replans.empty());
}

TEST_CASE("queued jobs cancel at once, a long-poll returns when the job ends") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto a = jobs.submit(request("{\"x\":1}"));
  CHECK(jobs.cancel(a.job.id).state == JobState::kCancelled);
  CHECK(jobs.cancel(a.job.id).state == JobState::kCancelled);  // harmless again
  const auto b = jobs.submit(request("{\"x\":2}"));
  CHECK(code_of([&] { jobs.remove(b.job.id); }) == ProblemCode::kJobActive);
  std::thread worker([&] {
    const auto t = jobs.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    Outcome o;
    o.state = JobState::kFailed;
    o.error = JobError{kJobErrorInfeasible, "no"};
    jobs.report_finished(*t, o);
  });
  const auto t0 = SteadyClock::now();
  const auto done = jobs.wait(b.job.id, t0 + std::chrono::seconds(10));
  worker.join();
  REQUIRE(done);
  CHECK(done->state == JobState::kFailed);
  CHECK(SteadyClock::now() - t0 < std::chrono::seconds(5));
  CHECK(code_of([&] { jobs.cancel(b.job.id); }) == ProblemCode::kJobFinished);
}

TEST_CASE("a cancelled queued job frees its queue slot") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 1, 1);
  const auto a = jobs.submit(request("{\"x\":1}"));
  jobs.cancel(a.job.id);
  CHECK(jobs.queue_depth() == 0);
  CHECK(!jobs.queue_position(a.job.id));
  const auto b = jobs.submit(request("{\"x\":2}"));  // the queue of one has room again
  CHECK(b.kind == SubmitKind::kCreated);
  const auto taken = jobs.take();
  REQUIRE(taken);
  CHECK(taken->id == b.job.id);
}

TEST_CASE("shutdown: no new jobs, queued ones cancelled, workers released") {
  MemoryStore store({100, std::chrono::hours(1), 0});
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto a = jobs.submit(request("{\"x\":1}"));
  jobs.stop_accepting();
  CHECK(code_of([&] { jobs.submit(request("{\"x\":2}")); }) == ProblemCode::kShuttingDown);
  jobs.cancel_queued({kJobErrorShutdown, "bye"});
  CHECK(jobs.get(a.job.id)->state == JobState::kCancelled);
  CHECK(jobs.get(a.job.id)->error->code == kJobErrorShutdown);
  jobs.close();
  CHECK(!jobs.take());
}
