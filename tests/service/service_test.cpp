// Unit tests of the service's parts that need no process or socket: configuration, the job
// store, the job manager, how a worker's exit becomes a job's end, content negotiation,
// admission limits and problem documents.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "api/scenario_json.h"
#include "service/admission.h"
#include "service/auth.h"
#include "service/byte_range.h"
#include "service/child_process.h"
#include "service/config.h"
#include "service/evaluate_child.h"
#include "service/evaluate_request.h"
#include "service/formats.h"
#include "service/job_json.h"
#include "service/jobs.h"
#include "service/memory_store.h"
#include "service/metrics.h"
#include "service/problem.h"
#include "service/redis_store.h"
#include "service/workers.h"

using namespace buoyplan::service;
using Json = nlohmann::json;

namespace {

ConfigResult parse(std::vector<std::string> args, std::map<std::string, std::string> env = {}) {
  return parse_config(args, [env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

JobRecord record(const std::string& id, JobState state = JobState::kQueued) {
  JobRecord j;
  j.id = id;
  j.state = state;
  j.created_at = WallClock::now();
  if (is_terminal(state)) j.finished_at = j.created_at;
  return j;
}

SubmitRequest request(const std::string& scenario, const std::string& key = "") {
  return {scenario, fingerprint(scenario), key, fingerprint(scenario), ""};
}

ProblemCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ProblemError& e) {
    return e.code;
  }
  FAIL("no ProblemError thrown");
  return ProblemCode::kInternal;
}

}  // namespace

// ------------------------------------------------------------------------------ config

TEST_CASE("the default configuration is valid and listens on loopback only") {
  const ConfigResult r = parse({});
  CHECK(r.error.empty());
  CHECK(r.config.host == "127.0.0.1");
  CHECK(r.config.port == 8080);
  CHECK(r.config.effective_workers() >= 1);
}

// The limits a server without flags applies are the ones `serve --help` states as defaults:
// changing one changes what every deployment accepts, so it must be on purpose.
TEST_CASE("the default request limits: 1 MiB bodies, 100 buoys, 20000 slots, 50 laps") {
  const Config c = parse({}).config;
  CHECK(c.max_body_bytes == 1u << 20);
  CHECK(c.max_buoys == 100);
  CHECK(c.max_slots == 20000);
  CHECK(c.max_laps == 50);
  CHECK(c.max_string_chars == 64u);
  CHECK(c.job_time_limit_s == 600);
  CHECK(c.max_attempts == 3);
  CHECK(c.queue_depth == 64);
}

TEST_CASE("a flag overrides its environment variable, which overrides the default") {
  const ConfigResult r = parse({"--queue-depth", "7", "--port=0"},
                               {{"BUOYPLAN_QUEUE_DEPTH", "3"}, {"BUOYPLAN_MAX_BUOYS", "9"}});
  REQUIRE(r.error.empty());
  CHECK(r.config.queue_depth == 7);
  CHECK(r.config.max_buoys == 9);
  CHECK(r.config.port == 0);
}

TEST_CASE("bad options are named, not ignored") {
  CHECK(parse({"--no-such"}).error.find("--no-such") != std::string::npos);
  CHECK(parse({"--port", "http"}).error.find("--port") != std::string::npos);
  CHECK(parse({"--port"}).error.find("needs a value") != std::string::npos);
  CHECK(parse({}, {{"BUOYPLAN_LOG_FORMAT", "xml"}}).error.find("BUOYPLAN_LOG_FORMAT") == 0);
  CHECK(parse({"--cors-origins", "dashboard.test"}).error.find("cors-origins") !=
        std::string::npos);
  CHECK(parse({"--max-sse-streams", "1000"}).error.find("max-connections") != std::string::npos);
  CHECK(parse({"--workers", "2", "--queue-depth", "9000"}).error.find("store-capacity") !=
        std::string::npos);
  CHECK(parse({"--help"}).help);
}

TEST_CASE("the store is memory or a Redis URL; API-only needs a shared store") {
  CHECK(parse({}).config.store == "memory");
  const ConfigResult redis =
      parse({"--workers", "0"}, {{"BUOYPLAN_STORE", "redis://10.0.0.5:6380/2"}});
  CHECK(redis.error.empty());
  CHECK(redis.config.store == "redis://10.0.0.5:6380/2");
  CHECK(redis.config.effective_workers() == 0);
  CHECK(parse({"--store", "unix:///run/redis.sock"}).error.empty());
  CHECK(parse({"--store", "postgres://x"}).error.find("store") != std::string::npos);
  CHECK(parse({"--workers", "0"}).error.find("shared store") != std::string::npos);
  CHECK(parse({"--store", "redis://h:1", "--lease", "0.5"}).error.find("lease") !=
        std::string::npos);
  CHECK(parse({}).config.lease_s <= 15);
  CHECK(parse({"--max-attempts", "0"}).error.find("max-attempts") != std::string::npos);
  CHECK_THROWS_AS(RedisStore({"redis://:6379"}), std::invalid_argument);
  CHECK_THROWS_AS(RedisStore({"redis://h:port"}), std::invalid_argument);
  CHECK_THROWS_AS(RedisStore({"unix://relative.sock"}), std::invalid_argument);
  CHECK_NOTHROW(RedisStore({"redis://127.0.0.1:6379/3"}));  // connects only when used
}

TEST_CASE("a job record survives the trip to the store and back") {
  JobRecord j = record("j1", JobState::kSucceeded);
  j.sequence = 7;
  j.version = 12;
  j.started_at = j.created_at;
  j.progress = JobProgress{"nlp", 26, 9216.5, 0.3};
  j.error = JobError{kJobErrorWorkerLost, "gone"};
  j.cancel_requested = true;
  j.attempts = 2;
  j.idempotency_key = "key-1";
  j.body_hash = 0xffffffffffffffffULL;
  j.scenario_hash = 42;
  j.result = std::make_shared<const std::string>("{}");
  j.plan_status = "optimal";
  j.energy_J = 9216.5;
  const JobRecord back = record_from_meta(record_to_meta(j));
  CHECK(back.id == j.id);
  CHECK(back.sequence == 7);
  CHECK(back.version == 12);
  CHECK(back.state == JobState::kSucceeded);
  // Milliseconds: what the API shows.
  CHECK(std::chrono::duration_cast<std::chrono::milliseconds>(back.created_at - j.created_at)
            .count() == 0);
  CHECK(back.finished_at.has_value());
  CHECK(back.progress->iteration == 26);
  CHECK(back.progress->best_energy_J == 9216.5);
  CHECK(back.error->code == kJobErrorWorkerLost);
  CHECK(back.cancel_requested);
  CHECK(back.attempts == 2);
  CHECK(back.idempotency_key == "key-1");
  CHECK(back.body_hash == j.body_hash);
  CHECK(back.scenario_hash == 42);
  CHECK(back.result);  // the text itself is a field of its own
  CHECK(back.plan_status == "optimal");
  CHECK(back.energy_J == 9216.5);
  CHECK(!record_from_meta(record_to_meta(record("j2"))).result);
}

TEST_CASE("--help lists every option with its variable") {
  const std::string help = config_help();
  for (const char* v :
       {"BUOYPLAN_HOST", "BUOYPLAN_PORT", "BUOYPLAN_WORKERS", "BUOYPLAN_QUEUE_DEPTH",
        "BUOYPLAN_MAX_BODY_BYTES", "BUOYPLAN_MAX_BUOYS", "BUOYPLAN_MAX_SLOTS", "BUOYPLAN_MAX_LAPS",
        "BUOYPLAN_JOB_TIME_LIMIT", "BUOYPLAN_RESULT_TTL", "BUOYPLAN_STORE_CAPACITY",
        "BUOYPLAN_MAX_SSE_STREAMS", "BUOYPLAN_CORS_ORIGINS", "BUOYPLAN_LOG_FORMAT",
        "BUOYPLAN_SHUTDOWN_GRACE", "BUOYPLAN_STORE", "BUOYPLAN_LEASE", "BUOYPLAN_MAX_ATTEMPTS",
        "BUOYPLAN_MAX_JOB_BYTES"})
    CHECK_MESSAGE(help.find(v) != std::string::npos, v);
}

// ------------------------------------------------------------------------------ store

TEST_CASE("the store orders jobs, claims Idempotency-Keys and pages newest first") {
  MemoryStore store(100, std::chrono::hours(1), 10);
  for (int i = 0; i < 5; ++i)
    CHECK(store.insert(record("j" + std::to_string(i))).status ==
          JobStore::InsertStatus::kInserted);
  JobRecord keyed = record("jk");
  keyed.idempotency_key = "k";
  CHECK(store.insert(keyed).status == JobStore::InsertStatus::kInserted);
  JobRecord again = record("jk2");
  again.idempotency_key = "k";
  const auto dup = store.insert(again);
  CHECK(dup.status == JobStore::InsertStatus::kKeyExists);
  CHECK(dup.job.id == "jk");

  const JobPage first = store.list(4, std::nullopt, std::nullopt);
  REQUIRE(first.jobs.size() == 4);
  CHECK(first.jobs[0].id == "jk");
  CHECK(first.jobs[3].id == "j2");
  REQUIRE(first.next);
  const JobPage second = store.list(4, first.next, std::nullopt);
  REQUIRE(second.jobs.size() == 2);
  CHECK(second.jobs[0].id == "j1");
  CHECK(!second.next);

  store.erase("jk");
  CHECK(!store.find_by_idempotency_key("k"));
}

TEST_CASE("a full store evicts the oldest finished job, never an active one") {
  MemoryStore store(3, std::chrono::hours(1), 0);
  store.insert(record("a", JobState::kQueued));
  store.insert(record("b", JobState::kSucceeded));
  store.insert(record("c", JobState::kRunning));
  CHECK(store.insert(record("d")).status == JobStore::InsertStatus::kInserted);
  CHECK(!store.get("b"));
  CHECK(store.insert(record("e")).status == JobStore::InsertStatus::kFull);
}

TEST_CASE("finished jobs expire after the TTL, active ones do not") {
  MemoryStore store(10, std::chrono::milliseconds(1000), 0);
  store.insert(record("done", JobState::kFailed));
  store.insert(record("busy", JobState::kRunning));
  CHECK(store.expire(WallClock::now()).empty());
  const auto later = WallClock::now() + std::chrono::seconds(2);
  CHECK(store.expire(later) == std::vector<std::string>{"done"});
  CHECK(store.get("busy"));
}

TEST_CASE("the result cache answers only the identical scenario of an existing success") {
  MemoryStore store(10, std::chrono::hours(1), 2);
  JobRecord ok = record("s", JobState::kSucceeded);
  ok.scenario = std::make_shared<const std::string>("{\"a\":1}");
  ok.scenario_hash = fingerprint(*ok.scenario);
  ok.result = std::make_shared<const std::string>("{}");
  store.insert(ok);
  store.remember_result(ok);
  CHECK(store.find_result(ok.scenario_hash, "{\"a\":1}"));
  CHECK(!store.find_result(ok.scenario_hash, "{\"a\":2}"));  // a fingerprint collision
  store.erase("s");
  CHECK(!store.find_result(ok.scenario_hash, "{\"a\":1}"));
}

// ------------------------------------------------------------------------------ metrics

TEST_CASE("metrics: the solve histogram sums the seconds of the solves that ran, only those") {
  Metrics metrics;
  metrics.count_finished(JobState::kSucceeded, 2.5, true);
  metrics.count_finished(JobState::kFailed, 0.25, true);
  metrics.count_finished(JobState::kSucceeded, 0, false);  // a cached answer: no solve ran
  const std::string text = metrics.render(Gauges{});
  CHECK(text.find("\nbuoyplan_solve_duration_seconds_sum 2.75\n") != std::string::npos);
  CHECK(text.find("\nbuoyplan_solve_duration_seconds_count 2\n") != std::string::npos);
  CHECK(text.find("\nbuoyplan_jobs_finished_total{state=\"succeeded\"} 2\n") != std::string::npos);
}

// ------------------------------------------------------------------------------ manager

TEST_CASE("the job manager queues, refuses a full queue, and hands jobs to workers") {
  MemoryStore store(100, std::chrono::hours(1), 10);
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
  MemoryStore store(1000, std::chrono::hours(1), 0);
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
  MemoryStore store(100, std::chrono::hours(1), 10);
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
  MemoryStore store(100, std::chrono::hours(1), 0);
  Metrics metrics;
  JobManager jobs(store, metrics, 8, 1);
  const auto a = jobs.submit(request("{\"x\":1}", "key"));
  const auto b = jobs.submit(request("{\"x\":1}", "key"));
  CHECK(b.kind == SubmitKind::kReplayed);
  CHECK(b.job.id == a.job.id);
  CHECK(code_of([&] { jobs.submit(request("{\"x\":2}", "key")); }) ==
        ProblemCode::kIdempotencyKeyReused);
}

TEST_CASE("queued jobs cancel at once, a long-poll returns when the job ends") {
  MemoryStore store(100, std::chrono::hours(1), 0);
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
  MemoryStore store(100, std::chrono::hours(1), 0);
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
  MemoryStore store(100, std::chrono::hours(1), 0);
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

// ------------------------------------------------------------------------------ workers

TEST_CASE("a worker's exit becomes the job's end") {
  ChildExit exit;
  exit.spawned = true;
  exit.wall_s = 1.5;
  SUBCASE("exit 0 with a plan: succeeded") {
    exit.exited = true;
    exit.exit_code = 0;
    exit.output = "{\"status\": \"optimal\", \"energy_J\": 12.5}";
    const Outcome o = interpret_child_exit(exit, StopCause::kNone, "", 60);
    CHECK(o.state == JobState::kSucceeded);
    CHECK(o.plan_status == "optimal");
    CHECK(o.energy_J == 12.5);
    CHECK(*o.result == "{\"energy_J\":12.5,\"status\":\"optimal\"}");
  }
  SUBCASE("exit 3, infeasible: failed, the plan kept and its reason given") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.output = "{\"status\": \"infeasible\", \"message\": \"too much data\"}";
    const Outcome o = interpret_child_exit(exit, StopCause::kNone, "", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorInfeasible);
    CHECK(o.error->message == "too much data");
    CHECK(o.result);
  }
  SUBCASE("exit 3, failed without a proof: no_plan_found, not infeasible") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.output = "{\"status\": \"failed\", \"message\": \"failed (not proven infeasible)\"}";
    const Outcome o = interpret_child_exit(exit, StopCause::kNone, "", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorNoPlanFound);
    CHECK(o.result);
  }
  SUBCASE("exit 3 after our SIGTERM: cancelled with the partial plan") {
    exit.exited = true;
    exit.exit_code = 3;
    exit.terminated = true;
    exit.output = "{\"status\": \"cancelled\"}";
    const Outcome o = interpret_child_exit(exit, StopCause::kCancel, "", 60);
    CHECK(o.state == JobState::kCancelled);
    CHECK(o.result);
    CHECK(interpret_child_exit(exit, StopCause::kTimeLimit, "", 60).error->code ==
          kJobErrorTimeLimit);
    CHECK(interpret_child_exit(exit, StopCause::kShutdown, "", 60).error->code ==
          kJobErrorShutdown);
  }
  SUBCASE("a signal nobody sent: failed, worker_crashed, naming the signal") {
    exit.signaled = true;
    exit.signal = 11;
    const Outcome o = interpret_child_exit(exit, StopCause::kNone, "double free", 60);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorWorkerCrashed);
    CHECK(o.error->message.find("signal 11") != std::string::npos);
    CHECK(o.error->message.find("double free") != std::string::npos);
  }
  SUBCASE("killed after the grace period of a cancel: cancelled") {
    exit.signaled = true;
    exit.signal = 9;
    exit.killed = true;
    CHECK(interpret_child_exit(exit, StopCause::kCancel, "", 60).state == JobState::kCancelled);
  }
  SUBCASE("out of memory (exit 4, past RLIMIT_AS): failed, memory_limit, naming the limit") {
    exit.exited = true;
    exit.exit_code = 4;
    const Outcome o = interpret_child_exit(exit, StopCause::kNone, "", 60, std::size_t{1} << 30);
    CHECK(o.state == JobState::kFailed);
    CHECK(o.error->code == kJobErrorMemoryLimit);
    CHECK(o.error->message.find("1024 MiB") != std::string::npos);
  }
  SUBCASE("garbage on stdout, or a spawn failure: failed, internal") {
    exit.exited = true;
    exit.exit_code = 0;
    exit.output = "not json";
    CHECK(interpret_child_exit(exit, StopCause::kNone, "", 60).error->code == kJobErrorInternal);
    ChildExit never;
    never.spawn_error = "posix_spawn: No such file";
    CHECK(interpret_child_exit(never, StopCause::kNone, "", 60).error->code == kJobErrorInternal);
  }
}

TEST_CASE("progress lines are read back, anything else is not progress") {
  const auto p =
      parse_progress_line(R"({"best_energy_J":null,"elapsed_s":0.5,"iteration":3,"phase":"nlp"})");
  REQUIRE(p);
  CHECK(p->phase == "nlp");
  CHECK(p->iteration == 3);
  CHECK(!p->best_energy_J);
  CHECK(!parse_progress_line("error: internal: boom"));
  CHECK(!parse_progress_line("{\"iteration\": 1}"));
}

// ------------------------------------------------------------------------------ formats

TEST_CASE("Accept picks the best format offered, nothing acceptable is nullopt") {
  CHECK(negotiate("") == ResultFormat::kJson);
  CHECK(negotiate("*/*") == ResultFormat::kJson);
  CHECK(negotiate("text/csv") == ResultFormat::kCsv);
  CHECK(negotiate("application/json;q=0.5, image/svg+xml") == ResultFormat::kSvg);
  CHECK(negotiate("application/geo+json, */*;q=0.1") == ResultFormat::kGeoJson);
  CHECK(!negotiate("application/xml"));
  CHECK(!negotiate("text/csv;q=0"));
  CHECK(format_from_name("SVG") == ResultFormat::kSvg);
  CHECK(!format_from_name("pdf"));
}

// ------------------------------------------------------------------------------ admission

// Issue 21: result.geojson of a plan with no trajectory was 200, a LineString of no positions.
TEST_CASE("every format but json of a plan with nothing to fly is 422 nothing-to-fly") {
  const std::string plan =
      R"({"status": "failed", "message": "failed (not proven infeasible): no lap",
          "energy_J": null, "trajectory": [], "schedule": [], "buoys": [],
          "origin": {"lat": 54.3, "lon": 10.1}})";
  for (const buoyplan::api::OutputFormat& f : buoyplan::api::output_formats()) {
    CAPTURE(std::string(f.name));
    const ResultFormat format(f);
    if (format.is_plan_document()) {
      CHECK(render_result(format, plan).body == plan);
      continue;
    }
    try {
      render_result(format, plan);
      FAIL("rendered");
    } catch (const ProblemError& e) {
      CHECK(e.code == ProblemCode::kNothingToFly);
      CHECK(problem_info(e.code).status == 422);
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].pointer == "/trajectory");
      CHECK(e.detail.find("no lap") != std::string::npos);
    }
  }
}

TEST_CASE("admission names the server's limits at their pointers, with other errors") {
  Json s = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e11}],
                           "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})");
  AdmissionLimits limits;
  limits.max_slots = 1000;
  try {
    admit_scenario(s, limits);
    FAIL("too many slots admitted");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kValidationFailed);
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/buoys");
  }
  s["buoys"][0]["data_bits"] = 2e8;
  s["solver"]["time_limit_s"] = 1000;
  s["buoys"][0]["position"] = "here";
  try {
    admit_scenario(s, limits, "/scenario");
    FAIL("bad scenario admitted");
  } catch (const ProblemError& e) {
    std::set<std::string> pointers;
    for (const FieldError& x : e.errors) pointers.insert(x.pointer);
    CHECK(pointers.count("/scenario/solver/time_limit_s"));
    CHECK(pointers.count("/scenario/buoys/0/position"));
  }
  s["solver"].erase("time_limit_s");
  s["buoys"][0]["position"] = {0, 0};
  limits.job_time_limit_s = 30;  // below the solver's default of 60 s: made explicit
  const AdmittedScenario ok = admit_scenario(s, limits);
  CHECK(Json::parse(ok.canonical)["solver"]["time_limit_s"] == 30.0);
  CHECK(ok.hash == fingerprint(ok.canonical));
}

// The richest valid scenario of n buoys: every field given, every position as {lat, lon}.
Json richest_scenario(int n) {
  Json params = Json::object();
  for (const buoyplan::ParameterField& f : buoyplan::parameter_fields())
    params[f.name] = buoyplan::Parameters{}.*f.member;
  const buoyplan::SolverOptions solver;
  Json s = {{"origin", {{"lat", 54.0}, {"lon", 10.0}}},
            {"start_time", "2026-12-21T12:00:00Z"},
            {"wind", {{"velocity", {1, 0}}}},
            {"mission",
             {{"type", "transit"},
              {"start", {{"lat", 54.0}, {"lon", 9.99}}},
              {"end", {{"lat", 54.0}, {"lon", 10.01}}},
              {"duration_s", 200},
              {"start_velocity", {20, 0}},
              {"end_velocity", {20, 0}}}},
            {"params", params},
            {"solver",
             {{"method", "nlp"},
              {"max_iterations", solver.max_iterations},
              {"time_limit_s", 30},
              {"sca_tolerance", solver.sca_tolerance},
              {"max_slots", 5000}}}};
  for (int i = 0; i < n; ++i)
    s["buoys"].push_back({{"id", "buoy-" + std::to_string(i)},
                          {"position", {{"lat", 54.0}, {"lon", 10.0 + 1e-5 * i}}},
                          {"data_bits", 1e3}});
  return s;
}

TEST_CASE("the streaming pass passes every valid scenario, the richest of max_buoys too") {
  AdmissionLimits limits;
  limits.max_slots = 5000;
  const Json rich = richest_scenario(limits.max_buoys);
  REQUIRE(buoyplan::api::read_scenario(rich).errors.empty());
  CHECK(parse_scenario_body(rich.dump(), limits) == rich);
  int examples = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(BUOYPLAN_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream file(entry.path());
    const std::string text((std::istreambuf_iterator<char>(file)),
                           std::istreambuf_iterator<char>());
    CAPTURE(entry.path());
    CHECK(parse_scenario_body(text, limits) == parse_body(text));
    ++examples;
  }
  CHECK(examples >= 20);
}

TEST_CASE("the streaming pass refuses long arrays and too many values at their pointers") {
  AdmissionLimits limits;
  limits.max_buoys = 3;
  const auto refusal = [&](const std::string& text) -> std::optional<ProblemError> {
    try {
      parse_scenario_body(text, limits);
    } catch (const ProblemError& e) {
      return e;
    }
    return std::nullopt;
  };
  const std::string buoy = R"({"position": [0, 0], "data_bits": 1})";
  const auto four_buoys = refusal(R"({"buoys": [)" + buoy + "," + buoy + "," + buoy + "," + buoy +
                                  R"(], "mission": {"type": "cyclical"}})");
  REQUIRE(four_buoys);
  CHECK(four_buoys->code == ProblemCode::kValidationFailed);
  REQUIRE(four_buoys->errors.size() == 1);
  CHECK(four_buoys->errors[0].pointer == "/buoys");
  CHECK(four_buoys->errors[0].message ==
        "holds 4 buoys; this server accepts at most 3 (--max-buoys)");
  const auto long_position = refusal(R"({"buoys": [{"position": [0, 0, 0, 0]}]})");
  REQUIRE(long_position);
  CHECK(long_position->errors[0].pointer == "/buoys/0/position");
  // A position of 2 numbers passes with max_buoys 1: arrays of 2 are always allowed.
  limits.max_buoys = 1;
  CHECK_NOTHROW(parse_scenario_body(R"({"buoys": [{"position": [0, 0]}]})", limits));
  limits.max_json_values = 20;
  CHECK(json_values_limit(limits) == 20);
  const auto many = refusal(R"({"buoys": [], "notes": {"a": {"k1": 1, "k2": 2, "k3": 3,
                             "k4": 4, "k5": 5, "k6": 6, "k7": 7, "k8": 8, "k9": 9}}})");
  REQUIRE(many);
  CHECK(many->errors[0].pointer == "/notes/a");
  const std::string unclosed = R"({"notes": [[], [], [], [], [], [], [], [], [], [], [], [])";
  const auto malformed = refusal(unclosed);
  REQUIRE(malformed);
  CHECK(malformed->code == ProblemCode::kMalformedJson);
  try {
    parse_body(unclosed);
    FAIL("malformed JSON parsed");
  } catch (const ProblemError& e) {  // the same answer as without the streaming pass
    CHECK(e.detail == malformed->detail);
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].message == malformed->errors[0].message);
  }
  limits.max_json_values = 0;
  CHECK(json_values_limit(limits) == 16 + 256);
}

// ------------------------------------------------------------------------------ ranges

TEST_CASE("a Range is one byte range, or the whole representation, or past its end") {
  const auto part = [](const std::string& range, std::size_t length) {
    const RangeAnswer a = answer_range({range, "", ""}, length);
    return a.kind == RangeAnswer::kPart ? content_range(a, length)
           : a.kind == RangeAnswer::kWhole ? std::string("whole")
                                           : std::string("416 ") + content_range(a, length);
  };
  CHECK(part("bytes=0-9", 100) == "bytes 0-9/100");
  CHECK(part("bytes=90-", 100) == "bytes 90-99/100");
  CHECK(part("bytes=-10", 100) == "bytes 90-99/100");
  CHECK(part("bytes=-1000", 100) == "bytes 0-99/100");
  CHECK(part("bytes=50-99999999999999999999999", 100) == "bytes 50-99/100");
  CHECK(part("Bytes = 5-5 ,", 100) == "bytes 5-5/100");  // unit case, spaces, empty element
  CHECK(part("bytes=100-", 100) == "416 bytes */100");
  CHECK(part("bytes=99999999999999999999999-", 100) == "416 bytes */100");
  CHECK(part("bytes=-0", 100) == "416 bytes */100");
  CHECK(part("bytes=0-", 0) == "416 bytes */0");
  for (const char* ignored : {"", "bytes=0-1,5-6", "bytes=0-,0-", "items=0-5", "bytes=5-2",
                              "bytes=a-b", "bytes=", "bytes 0-5", "bytes=-", "bytes=1-2-3"})
    CHECK_MESSAGE(part(ignored, 100) == "whole", ignored);
  // If-Range: the part only while the representation is the one named.
  CHECK(answer_range({"bytes=0-9", "\"e1\"", "\"e1\""}, 100).kind == RangeAnswer::kPart);
  CHECK(answer_range({"bytes=0-9", "\"e2\"", "\"e1\""}, 100).kind == RangeAnswer::kWhole);
  CHECK(answer_range({"bytes=0-9", "Tue, 22 Dec 2026 10:00:00 GMT", ""}, 100).kind ==
        RangeAnswer::kWhole);
}

// ------------------------------------------------------------------------------ problems

TEST_CASE("problem documents come from one table of distinct codes") {
  std::set<std::string> slugs;
  for (const ProblemInfo& p : problem_table()) {
    CHECK(slugs.insert(p.slug).second);
    CHECK(p.status >= 400);
  }
  ProblemError e(ProblemCode::kValidationFailed, "2 problems",
                 {{"/buoys/0/position", "", "must be an array of 2 numbers"},
                  {"", "wait", "must be a number"}});
  const Json j = problem_json(e, "/v1/jobs", "r1");
  CHECK(j["type"] == "urn:buoyplan:problem:validation-failed");
  CHECK(j["status"] == 422);
  CHECK(j["errors"][0]["pointer"] == "/buoys/0/position");
  CHECK(j["errors"][1]["parameter"] == "wait");
  CHECK(!j["errors"][1].contains("pointer"));
}

TEST_CASE("a problem document reads back as its problem; an unknown code does not") {
  ProblemError e(ProblemCode::kValidationFailed, "2 problems",
                 {{"/plan/schedule", "", "needs one row per slot"}, {"", "wait", "a number"}});
  const std::optional<ProblemError> back = problem_from_json(problem_json(e, "/v1/evaluate", ""));
  REQUIRE(back);
  CHECK(back->code == ProblemCode::kValidationFailed);
  CHECK(back->detail == "2 problems");
  REQUIRE(back->errors.size() == 2);
  CHECK(back->errors[0].pointer == "/plan/schedule");
  CHECK(back->errors[1].parameter == "wait");
  CHECK(back->errors[1].message == "a number");
  CHECK(!problem_from_json(Json{{"code", "no-such-code"}}));
}

// ------------------------------------------------------------------------------ evaluate

TEST_CASE("evaluate-request (the server's child) answers as the handler, limits included") {
  AdmissionLimits limits;
  limits.max_buoys = 7;
  limits.max_slots = 1234;
  limits.job_time_limit_s = 0.1 + 0.2;  // not a short decimal: must come back exactly
  limits.max_memory_bytes = 3.5e9;
  limits.max_string_chars = 20;
  const AdmissionLimits back = limits_from_json(Json::parse(limits_json(limits).dump()));
  CHECK(back.max_buoys == 7);
  CHECK(back.max_slots == 1234);
  CHECK(back.max_laps == limits.max_laps);
  CHECK(back.job_time_limit_s == limits.job_time_limit_s);
  CHECK(back.max_memory_bytes == limits.max_memory_bytes);
  CHECK(back.max_string_chars == 20);

  const std::string body = R"({"scenario": {"buoys": [{"id": "b1", "position": [0, 0],
      "data_bits": 1e6}], "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}},
      "plan": {"slot_s": 0.5, "schedule": [[0.5], [0.5]], "trajectory": [
        {"t": 0, "x": -600, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 0.5, "x": -585, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 1.0, "x": -570, "y": 0, "vx": 30, "vy": 0}]}})";
  const auto answer = [&](const std::string& text) {
    std::istringstream in(text);
    std::ostringstream out;
    CHECK(evaluate_request_command({limits_json(limits).dump()}, in, out) == 0);
    return Json::parse(out.str());
  };
  CHECK(answer(body)["evaluation"] == evaluate_request(parse_body(body), limits));
  const Json bad = answer(R"({"scenario": {"buoys": []}})");
  CHECK(bad["problem"]["code"] == "validation-failed");
  CHECK(problem_from_json(bad["problem"])->errors.size() >= 2);  // /scenario/buoys, /plan
  CHECK(answer("{")["problem"]["code"] == "malformed-json");
}

TEST_CASE("admission estimates on the parsed scenario: far-apart buoys and GPS positions") {
  AdmissionLimits limits;
  const Json far = Json::parse(R"({"buoys": [{"position": [0, 0], "data_bits": 1e9},
                                             {"position": [1e6, 0], "data_bits": 1e9}],
                                   "mission": {"type": "cyclical"}})");
  try {
    admit_scenario(far, limits);
    FAIL("a lap of 3142 km admitted");
  } catch (const ProblemError& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/buoys");
  }
  // About 2.2 km apart, given as lat/lon: 0.5 s slots at v_max need some 45 of them.
  const Json gps = Json::parse(R"({"origin": {"lat": 54.0, "lon": 10.0},
      "buoys": [{"position": [0, 0], "data_bits": 1e6}],
      "mission": {"type": "transit", "start": {"lat": 53.99, "lon": 10.0},
                  "end": {"lat": 54.01, "lon": 10.0}}})");
  limits.max_slots = 40;
  CHECK_THROWS_AS(admit_scenario(gps, limits), ProblemError);
  limits.max_slots = 60;
  CHECK(admit_scenario(gps, limits).scenario);
}

// ------------------------------------------------------------------------------ API keys

TEST_CASE("API keys: a file of hashed keys, found by the key, roles and ownership") {
  const std::string file = "# keys\n\n" +
                           api_key_line("alice", ClientRole::kSubmit, "alice-0123456789") + "\n" +
                           api_key_line("ops", ClientRole::kAdmin, "ops-key-0123456789") + "\n";
  CHECK(file.find("alice-0123456789") == std::string::npos);  // only the hash is stored
  const ApiKeys keys = ApiKeys::parse(file, "keys.txt");
  CHECK(keys.enabled());
  CHECK(keys.find("alice-0123456789")->name == "alice");
  CHECK(keys.find("ops-key-0123456789")->role == ClientRole::kAdmin);
  CHECK(!keys.find("alice-012345678"));
  CHECK(!keys.find(""));
  CHECK_THROWS_WITH_AS(ApiKeys::parse("alice submit abc\n", "k"),
                       "k:1: SHA256HEX must be 64 hex digits", std::runtime_error);
  CHECK_THROWS_WITH_AS(ApiKeys::parse("# only\n", "k"), "api-keys: k holds no key",
                       std::runtime_error);
  const std::string line = api_key_line("a", ClientRole::kRead, "0123456789abcdef");
  CHECK_THROWS_AS(ApiKeys::parse(line + "\n" + line, "k"), std::runtime_error);  // repeats
  CHECK_THROWS_AS(api_key_line("a", ClientRole::kRead, "short"), std::invalid_argument);

  CHECK(bearer_token("Bearer abc") == "abc");
  CHECK(bearer_token("bearer   abc ") == "abc");
  CHECK(bearer_token("Basic abc").empty());
  CHECK(bearer_token("Bearer ").empty());

  const Client alice{"alice", ClientRole::kSubmit}, reader{"r", ClientRole::kRead};
  CHECK(may_see_job(alice, JobAction::kChange, "alice"));
  CHECK(!may_see_job(alice, JobAction::kRead, "bob"));
  CHECK(may_see_job(reader, JobAction::kRead, "bob"));
  CHECK(!role_allows(ClientRole::kRead, JobAction::kCreate));
  CHECK(!role_allows(ClientRole::kRead, JobAction::kChange));
  CHECK(may_see_job(Client{}, JobAction::kChange, "anyone"));  // keys off: an admin
}

TEST_CASE("a job's owner survives the Redis record") {
  JobRecord job;
  job.id = "j1";
  job.owner = "alice";
  CHECK(record_from_meta(record_to_meta(job)).owner == "alice");
}

TEST_CASE("a child's address space is limited: past it, its allocations fail") {
  ChildSpec spec;
  spec.path = "/usr/bin/python3";
  // 300 MiB in one allocation: within 256 MiB of address space it fails (MemoryError).
  spec.argv = {"python3", "-c", "print(len(bytearray(300 << 20)))"};
  spec.memory_limit_bytes = std::size_t{256} << 20;
  const ChildExit limited = run_child(spec, {});
  REQUIRE(limited.spawned);
  CHECK(limited.exit_code != 0);
  CHECK(limited.output.find("314572800") == std::string::npos);
  spec.memory_limit_bytes = 0;
  CHECK(run_child(spec, {}).output.find("314572800") != std::string::npos);
}

TEST_CASE("strings of a scenario are capped, and named at their pointers") {
  Json s = Json::parse(R"({"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 1e6}],
                           "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}})");
  AdmissionLimits limits;
  CHECK(admit_scenario(s, limits).scenario);
  s["buoys"][0]["id"] = std::string(65, 'x');
  s[std::string(100000, 'k')] = 1;
  try {
    admit_scenario(s, limits);
    FAIL("a 65-character id admitted");
  } catch (const ProblemError& e) {
    CHECK(e.code == ProblemCode::kValidationFailed);
    REQUIRE(e.errors.size() == 2);
    std::set<std::string> pointers;
    std::size_t longest = 0;
    for (const FieldError& x : e.errors) {
      pointers.insert(x.pointer);
      longest = std::max(longest, x.pointer.size() + x.message.size());
    }
    CHECK(pointers.count("/buoys/0/id"));
    CHECK(pointers.count(""));
    CHECK(longest < 200);  // no error repeats the 100 000-character key
  }
}

TEST_CASE("the memory store holds at most its bytes: finished jobs go first, then 507") {
  MemoryStore store(100, std::chrono::hours(1), 0, 10000);
  Metrics metrics;
  JobManager jobs(store, metrics, 50, 1);
  const std::string big(4000, ' ');
  const auto first = jobs.submit(request("[1" + big + "]"));
  jobs.submit(request("[2" + big + "]"));
  CHECK(code_of([&] { jobs.submit(request("[3" + big + "]")); }) ==
        ProblemCode::kInsufficientStorage);
  CHECK(problem_info(ProblemCode::kInsufficientStorage).status == 507);
  CHECK(store.bytes() <= 10000);
  // The first job ends: it makes room for the next.
  jobs.cancel(first.job.id);
  CHECK(jobs.submit(request("[3" + big + "]")).kind == SubmitKind::kCreated);
  CHECK(!jobs.status(first.job.id));
  CHECK(store.bytes() <= 10000);
}

// -------------------------------------------------------------------- fenced attempts

TEST_CASE("a worker whose job was taken again is told to stop and writes no progress, no end") {
  MemoryStore store(100, std::chrono::hours(1), 0);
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
