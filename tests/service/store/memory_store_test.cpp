// Unit tests of service/store/memory_store: the memory store: order, Idempotency-Keys, paging,
// caps, TTL, result cache, bytes.
#include "tests/service/helpers.h"

TEST_CASE("the store orders jobs, claims Idempotency-Keys and pages newest first") {
  MemoryStore store({100, std::chrono::hours(1), 10});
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
  MemoryStore store({3, std::chrono::hours(1), 0});
  store.insert(record("a", JobState::kQueued));
  store.insert(record("b", JobState::kSucceeded));
  store.insert(record("c", JobState::kRunning));
  CHECK(store.insert(record("d")).status == JobStore::InsertStatus::kInserted);
  CHECK(!store.get("b"));
  CHECK(store.insert(record("e")).status == JobStore::InsertStatus::kFull);
}

TEST_CASE("finished jobs expire after the TTL, active ones do not") {
  MemoryStore store({10, std::chrono::milliseconds(1000), 0});
  store.insert(record("done", JobState::kFailed));
  store.insert(record("busy", JobState::kRunning));
  CHECK(store.expire(WallClock::now()).empty());
  const auto later = WallClock::now() + std::chrono::seconds(2);
  CHECK(store.expire(later) == std::vector<std::string>{"done"});
  CHECK(store.get("busy"));
}

TEST_CASE("the result cache answers only the identical scenario of an existing success") {
  MemoryStore store({10, std::chrono::hours(1), 2});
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

TEST_CASE("the memory store holds at most its bytes: finished jobs go first, then 507") {
  MemoryStore store({100, std::chrono::hours(1), 0, 10000});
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
