// One conformance suite for job stores: every case runs against the memory store and against
// a real redis-server (started here, on a free loopback port, in its own temporary folder,
// killed at the end). The cases assert the contract of service/store/job_store.h, not what one
// store happens to do: a new backend is added to StoreBackends and passes every case, or it
// is not done.
#include <doctest/doctest.h>
#include <hiredis.h>

#include <chrono>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "service/store/job_store.h"
#include "service/store/memory_store.h"
#include "service/store/store_registry.h"
#include "tests/service/store/redis_server.h"

using namespace buoyplan::service;
using buoyplan::service::testing::RedisServerProcess;
using namespace std::chrono_literals;
using Millis = std::chrono::milliseconds;
using SteadyClock = std::chrono::steady_clock;

namespace {

// ---------------------------------------------------------------------- the backends

// The memory store: one process, so every "replica" is the same instance.
class MemoryBackend {
 public:
  explicit MemoryBackend(const StoreOptions& options) : store_(make_store("memory", options)) {}
  JobStore& store() { return *store_; }
  JobStore& replica() { return *store_; }
  std::size_t byte_count() const { return dynamic_cast<const MemoryStore&>(*store_).bytes(); }

 private:
  const std::unique_ptr<JobStore> store_;
};

// Two Redis stores on one fresh database of the real server: two replicas.
class RedisBackend {
 public:
  explicit RedisBackend(const StoreOptions& options)
      : url_(RedisServerProcess::instance().url_of_new_database()),
        store_(make_store(url_, options)),
        replica_(make_store(url_, options)) {}
  JobStore& store() { return *store_; }
  JobStore& replica() { return *replica_; }

  // The count that --max-store-bytes is checked against (bp:bytes), read from Redis itself.
  std::size_t byte_count() const {
    const timeval timeout{5, 0};
    redisContext* c =
        redisConnectWithTimeout("127.0.0.1", RedisServerProcess::instance().port(), timeout);
    REQUIRE((c && !c->err));
    const std::string database = url_.substr(url_.rfind('/') + 1);
    freeReplyObject(redisCommand(c, "SELECT %s", database.c_str()));
    auto* reply = static_cast<redisReply*>(redisCommand(c, "GET bp:bytes"));
    REQUIRE(reply);
    const std::size_t count = reply->type == REDIS_REPLY_STRING ? std::stoull(reply->str) : 0;
    freeReplyObject(reply);
    redisFree(c);
    return count;
  }

 private:
  const std::string url_;
  const std::unique_ptr<JobStore> store_, replica_;
};

}  // namespace

TYPE_TO_STRING_AS("memory", MemoryBackend);
TYPE_TO_STRING_AS("redis", RedisBackend);
#define STORE_BACKENDS MemoryBackend, RedisBackend

namespace {

// Times as every store keeps them: whole milliseconds.
WallClock::time_point now_ms() { return std::chrono::time_point_cast<Millis>(WallClock::now()); }

std::shared_ptr<const std::string> text(const std::string& s) {
  return std::make_shared<const std::string>(s);
}

// A job as JobManager::submit builds one: its scenario, that scenario's hash, a body hash.
JobRecord new_job(const std::string& id, JobState state = JobState::kQueued,
                  const std::string& key = "") {
  JobRecord j;
  j.id = id;
  j.state = state;
  j.created_at = now_ms();
  if (is_terminal(state)) j.started_at = j.finished_at = j.created_at;
  j.idempotency_key = key;
  j.scenario = text("{\"scenario of\":\"" + id + "\"}");
  j.scenario_hash = fingerprint(*j.scenario);
  j.body_hash = fingerprint("body of " + id);
  return j;
}

JobStore::InsertStatus insert(JobStore& store, const JobRecord& job) {
  return store.insert(job).status;
}

// The worker's steps, as JobManager writes them.
std::optional<JobRecord> start(JobStore& store, const std::string& id) {
  return store.update(id, [](JobRecord& j) {
    j.state = JobState::kRunning;
    j.started_at = now_ms();
    ++j.attempts;
    return true;
  });
}

// A delivery started as the job's next attempt, as JobManager::take does: its lease then
// carries that attempt (the fence of its writes and renewals).
Lease started(JobStore& store, Lease lease) {
  const std::optional<JobRecord> job = start(store, lease.job_id);
  REQUIRE(job);
  lease.attempt = job->attempts;
  return lease;
}

std::optional<JobRecord> succeed(JobStore& store, const std::string& id, const std::string& plan,
                                 WallClock::time_point finished_at = now_ms()) {
  return store.update(id, [&](JobRecord& j) {
    j.state = JobState::kSucceeded;
    j.finished_at = finished_at;
    j.result = text(plan);
    j.plan_status = "optimal";
    j.energy_J = 1234.5;
    return true;
  });
}

std::optional<JobRecord> cancel_queued(JobStore& store, const std::string& id) {
  return store.update(id, [](JobRecord& j) {
    if (j.state != JobState::kQueued) return false;
    j.state = JobState::kCancelled;
    j.cancel_requested = true;
    j.finished_at = now_ms();
    return true;
  });
}

std::vector<std::string> ids_of(const JobPage& page) {
  std::vector<std::string> ids;
  for (const JobRecord& j : page.jobs) ids.push_back(j.id);
  return ids;
}

// The bytes of every job the store holds, summed from the jobs themselves.
std::size_t bytes_of_stored_jobs(JobStore& store) {
  std::size_t sum = 0;
  for (const JobRecord& listed : store.list(1000, std::nullopt, std::nullopt).jobs)
    if (const std::optional<JobRecord> job = store.get(listed.id)) sum += stored_bytes(*job);
  return sum;
}

SteadyClock::time_point in(Millis m) { return SteadyClock::now() + m; }

}  // namespace

TEST_CASE_TEMPLATE("store conformance: insert assigns order, keeps the record and queues it",
                   Backend, STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  JobRecord a = new_job("a"), b = new_job("b"), done = new_job("done", JobState::kSucceeded);
  a.owner = "team-a";
  const auto inserted_a = store.insert(a);
  CHECK(inserted_a.status == JobStore::InsertStatus::kInserted);
  CHECK(inserted_a.job.version == 1);
  CHECK(insert(store, b) == JobStore::InsertStatus::kInserted);
  CHECK(insert(store, done) == JobStore::InsertStatus::kInserted);

  const std::optional<JobRecord> got = backend.replica().get("a");
  REQUIRE(got);
  CHECK(got->sequence == inserted_a.job.sequence);
  CHECK(got->state == JobState::kQueued);
  CHECK(got->created_at == a.created_at);
  CHECK(got->owner == "team-a");
  CHECK(got->body_hash == a.body_hash);
  CHECK(got->scenario_hash == a.scenario_hash);
  REQUIRE(got->scenario);
  CHECK(*got->scenario == *a.scenario);
  CHECK(store.get("b")->sequence > got->sequence);
  CHECK(store.get("done")->sequence > store.get("b")->sequence);
  CHECK(!store.get("nobody"));

  CHECK(store.queue_depth() == 2);  // a job inserted finished (a cached answer) is not queued
  CHECK(store.queue_position("a") == std::optional<std::size_t>(0));
  CHECK(store.queue_position("b") == std::optional<std::size_t>(1));
  CHECK(!store.queue_position("done"));
  const StateCounts counts = store.counts();
  CHECK(counts.of(JobState::kQueued) == 2);
  CHECK(counts.of(JobState::kSucceeded) == 1);
  CHECK(counts.total() == 3);

  const std::optional<Lease> first = store.take(in(1000ms));
  REQUIRE(first);
  CHECK(first->job_id == "a");  // first in, first out
  CHECK(!first->redelivered);
  CHECK(store.queue_position("b") == std::optional<std::size_t>(0));
  CHECK(store.queue_depth() == 1);

  // update: a change that declines leaves the record; one that applies bumps the version,
  // and identity and order stay the store's.
  const std::uint64_t version = store.get("a")->version;
  CHECK(store.update("a", [](JobRecord&) { return false; })->version == version);
  const auto changed = store.update("a", [](JobRecord& j) {
    j.id = "forged";
    j.sequence = 999;
    j.state = JobState::kRunning;
    return true;
  });
  REQUIRE(changed);
  CHECK(changed->id == "a");
  CHECK(changed->sequence == inserted_a.job.sequence);
  CHECK(changed->version == version + 1);
  CHECK(store.get("a")->state == JobState::kRunning);
  CHECK(!store.get("forged"));
  CHECK(!store.update("nobody", [](JobRecord&) { return true; }));
  CHECK(store.counts().of(JobState::kRunning) == 1);
}

TEST_CASE_TEMPLATE(
    "store conformance: a full store evicts the oldest finished job, never an "
    "active one",
    Backend, STORE_BACKENDS) {
  StoreOptions limits;
  limits.capacity = 3;
  Backend backend(limits);
  JobStore& store = backend.store();
  CHECK(insert(store, new_job("queued")) == JobStore::InsertStatus::kInserted);
  CHECK(insert(store, new_job("old", JobState::kSucceeded)) == JobStore::InsertStatus::kInserted);
  CHECK(insert(store, new_job("running")) == JobStore::InsertStatus::kInserted);
  start(store, "running");
  CHECK(insert(store, new_job("next")) == JobStore::InsertStatus::kInserted);
  CHECK(!store.get("old"));
  CHECK(store.insert(new_job("one too many")).status == JobStore::InsertStatus::kFull);
  CHECK(!store.get("one too many"));
  CHECK(store.get("queued"));
  CHECK(store.get("running"));
}

TEST_CASE_TEMPLATE("store conformance: an Idempotency-Key claims one job and replays it", Backend,
                   STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  JobStore& replica = backend.replica();
  const JobRecord first = new_job("first", JobState::kQueued, "key-1");
  CHECK(insert(store, first) == JobStore::InsertStatus::kInserted);

  const auto retry = replica.insert(new_job("retry", JobState::kQueued, "key-1"));
  CHECK(retry.status == JobStore::InsertStatus::kKeyExists);
  CHECK(retry.job.id == "first");
  CHECK(retry.job.body_hash == first.body_hash);  // what the manager compares with the retry's
  CHECK(!store.get("retry"));
  CHECK(store.queue_depth() == 1);
  REQUIRE(replica.find_by_idempotency_key("key-1"));
  CHECK(replica.find_by_idempotency_key("key-1")->id == "first");
  CHECK(!store.find_by_idempotency_key("key-2"));

  // Keys are opaque bytes: no decoding makes two keys one.
  CHECK(insert(store, new_job("percent", JobState::kQueued, "k%41")) ==
        JobStore::InsertStatus::kInserted);
  CHECK(insert(store, new_job("plain", JobState::kQueued, "kA")) ==
        JobStore::InsertStatus::kInserted);
  CHECK(store.find_by_idempotency_key("k%41")->id == "percent");
  CHECK(store.find_by_idempotency_key("kA")->id == "plain");

  // A finished job still answers its key; an erased one frees it.
  store.take(in(1000ms));
  succeed(store, "first", "{\"plan\":1}");
  CHECK(replica.insert(new_job("late retry", JobState::kQueued, "key-1")).job.id == "first");
  CHECK(store.erase("first"));
  CHECK(!replica.find_by_idempotency_key("key-1"));
  CHECK(insert(replica, new_job("new owner", JobState::kQueued, "key-1")) ==
        JobStore::InsertStatus::kInserted);
  CHECK(store.find_by_idempotency_key("key-1")->id == "new owner");
}

TEST_CASE_TEMPLATE("store conformance: the result cache answers the identical scenario only",
                   Backend, STORE_BACKENDS) {
  StoreOptions limits;
  limits.cache_entries = 2;
  Backend backend(limits);
  JobStore& store = backend.store();
  auto finished = [&](const std::string& id) {
    JobRecord j = new_job(id, JobState::kSucceeded);
    j.result = text("{\"plan of\":\"" + id + "\"}");
    j.plan_status = "optimal";
    REQUIRE(insert(store, j) == JobStore::InsertStatus::kInserted);
    store.remember_result(j);
    // A shared store orders the cache by the millisecond a result was remembered.
    std::this_thread::sleep_for(5ms);
    return j;
  };
  const JobRecord a = finished("a");
  const std::optional<JobRecord> hit = backend.replica().find_result(a.scenario_hash, *a.scenario);
  REQUIRE(hit);
  CHECK(hit->id == "a");
  REQUIRE(hit->result);
  CHECK(*hit->result == *a.result);
  CHECK(hit->plan_status == "optimal");
  CHECK(!store.find_result(a.scenario_hash, "{\"another\":\"text\"}"));  // a hash collision
  CHECK(!store.find_result(a.scenario_hash + 1, *a.scenario));

  // cache_entries results at most: the least recently remembered go first.
  const JobRecord b = finished("b"), c = finished("c");
  CHECK(!store.find_result(a.scenario_hash, *a.scenario));
  CHECK(store.find_result(b.scenario_hash, *b.scenario));
  CHECK(store.find_result(c.scenario_hash, *c.scenario));
  // A job that is gone answers nothing.
  store.erase("c");
  CHECK(!store.find_result(c.scenario_hash, *c.scenario));
}

TEST_CASE_TEMPLATE("store conformance: a renewed lease is not taken by another worker", Backend,
                   STORE_BACKENDS) {
  StoreOptions limits;
  limits.lease = 600ms;
  Backend backend(limits);
  JobStore& store = backend.store();
  JobStore& other_worker = backend.replica();
  store.insert(new_job("a"));
  const std::optional<Lease> lease = store.take(in(1000ms));
  REQUIRE(lease);
  CHECK(lease->job_id == "a");
  const Lease held = started(store, *lease);
  // Renewed every 100 ms for more than three leases: no other take may get the job.
  for (int i = 0; i < 20; ++i) {
    CHECK(store.renew(held));
    CHECK(!other_worker.take(in(100ms)));
  }
  store.ack(held);
  std::this_thread::sleep_for(limits.lease + 200ms);
  CHECK(!other_worker.take(in(100ms)));  // acknowledged: never delivered again
}

TEST_CASE_TEMPLATE("store conformance: a lost lease is taken again by another worker", Backend,
                   STORE_BACKENDS) {
  StoreOptions limits;
  limits.lease = 300ms;
  Backend backend(limits);
  JobStore& store = backend.store();
  JobStore& other_worker = backend.replica();
  // A store that is not shared has no lease to lose: its workers live and die with it.
  if (!store.shared()) return;
  store.insert(new_job("a"));
  const std::optional<Lease> taken = store.take(in(1000ms));
  REQUIRE(taken);
  const Lease lost = started(store, *taken);
  std::this_thread::sleep_for(limits.lease + 200ms);  // silent for longer than its lease

  const std::optional<Lease> again = other_worker.take(in(2000ms));
  REQUIRE(again);
  CHECK(again->job_id == "a");
  CHECK(again->redelivered);
  const Lease second = started(other_worker, *again);
  CHECK(second.attempt == 2);
  CHECK(!store.renew(lost));  // the first worker learns that it lost the job
  CHECK(other_worker.renew(second));
  other_worker.ack(second);
  std::this_thread::sleep_for(limits.lease + 200ms);
  CHECK(!store.take(in(100ms)));
}

TEST_CASE_TEMPLATE("store conformance: a lease idle for a whole lease is lost, even to no one",
                   Backend, STORE_BACKENDS) {
  StoreOptions limits;
  limits.lease = 300ms;
  Backend backend(limits);
  JobStore& store = backend.store();
  if (!store.shared()) return;  // as above: no lease to lose
  store.insert(new_job("a"));
  const std::optional<Lease> taken = store.take(in(1000ms));
  REQUIRE(taken);
  const Lease first = started(store, *taken);
  // A Redis outage (or a pause) longer than the lease: when the worker comes back, any
  // worker may take the job over at once, so its holder may not renew it and race them.
  std::this_thread::sleep_for(limits.lease + 200ms);
  CHECK(!store.renew(first));
  // The same process may be the one that takes it again (one consumer, two attempts): the
  // old attempt's lease stays lost, the new one holds.
  const std::optional<Lease> again = store.take(in(2000ms));
  REQUIRE(again);
  const Lease second = started(store, *again);
  CHECK(store.renew(second));
  CHECK(!store.renew(first));
}

TEST_CASE_TEMPLATE("store conformance: a write of an attempt the job has moved past is refused",
                   Backend, STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  JobStore& other_worker = backend.replica();
  store.insert(new_job("a"));
  const std::optional<Lease> taken = store.take(in(1000ms));
  REQUIRE(taken);
  const Lease first = started(store, *taken);
  auto progress_at = [](double elapsed_s) {
    return [elapsed_s](JobRecord& j) {
      j.progress = JobProgress{"nlp", 1, std::nullopt, elapsed_s};
      return true;
    };
  };
  CHECK(store.update_attempt("a", first.attempt, progress_at(1)) == AttemptWrite::kWritten);
  CHECK(store.update_attempt("a", first.attempt, [](JobRecord&) { return false; }) ==
        AttemptWrite::kUnchanged);

  start(other_worker, "a");  // another worker took the job again: attempt 2
  const std::uint64_t version = store.get("a")->version;
  std::optional<JobRecord> after;
  CHECK(store.update_attempt("a", first.attempt, progress_at(9), &after) == AttemptWrite::kStale);
  REQUIRE(after);
  CHECK(after->version == version);  // refused, not applied
  CHECK(after->progress->elapsed_s == 1);
  CHECK(!store.renew(first));
  CHECK(other_worker.update_attempt("a", 2, progress_at(2)) == AttemptWrite::kWritten);
  CHECK(store.get("a")->progress->elapsed_s == 2);

  // An ended job (by its attempt, or as worker_lost by a re-take) takes no attempt's write.
  succeed(other_worker, "a", "{\"plan\":2}");
  CHECK(store.update_attempt("a", 2, progress_at(3)) == AttemptWrite::kStale);
  CHECK(store.get("a")->progress->elapsed_s == 2);
  CHECK(store.update_attempt("nobody", 1, progress_at(3)) == AttemptWrite::kNoJob);
}

TEST_CASE_TEMPLATE("store conformance: a cancel on one replica is seen on the other", Backend,
                   STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  JobStore& replica = backend.replica();

  // A queued job ends at once and leaves the queue.
  store.insert(new_job("queued"));
  REQUIRE(cancel_queued(replica, "queued"));
  replica.dequeue("queued");
  CHECK(store.get("queued")->state == JobState::kCancelled);
  CHECK(!store.queue_position("queued"));
  CHECK(store.queue_depth() == 0);
  CHECK(store.counts().of(JobState::kCancelled) == 1);

  // A running job is asked to stop: its worker, watching the job's changes, sees the request.
  store.insert(new_job("running"));
  std::optional<Lease> lease = store.take(in(1000ms));
  while (lease && lease->job_id == "queued") {  // "a lease of it may still come"
    store.ack(*lease);
    lease = store.take(in(1000ms));
  }
  REQUIRE(lease);
  REQUIRE(lease->job_id == "running");
  const std::uint64_t running_version = start(store, "running")->version;
  replica.update("running", [](JobRecord& j) {
    if (is_terminal(j.state) || j.cancel_requested) return false;
    j.cancel_requested = true;
    return true;
  });
  const std::vector<JobRecord> seen = store.changes("running", running_version, in(2000ms));
  REQUIRE(!seen.empty());
  CHECK(seen.back().cancel_requested);
  CHECK(seen.back().state == JobState::kRunning);
  store.ack(*lease);
}

TEST_CASE_TEMPLATE("store conformance: results count in the bytes; past them insert is refused",
                   Backend, STORE_BACKENDS) {
  StoreOptions limits;
  limits.max_bytes = 1000;
  Backend backend(limits);
  JobStore& store = backend.store();
  auto job_of = [](const std::string& id, std::size_t scenario_bytes, const std::string& key = "") {
    JobRecord j = new_job(id, JobState::kQueued, key);
    j.scenario = text(std::string(scenario_bytes, 's'));
    j.scenario_hash = fingerprint(*j.scenario);
    return j;
  };
  auto counted_right = [&] {
    CHECK(backend.byte_count() == bytes_of_stored_jobs(store));
    CHECK(backend.byte_count() <= limits.max_bytes);
  };

  CHECK(insert(store, job_of("A", 100)) == JobStore::InsertStatus::kInserted);
  counted_right();
  start(store, "A");
  succeed(store, "A", std::string(500, 'r'));  // the record grows by its result
  CHECK(stored_bytes(*store.get("A")) == 1 + 100 + 500);
  counted_right();

  // 601 + 451 > 1000: the finished job makes room.
  CHECK(insert(store, job_of("B", 450)) == JobStore::InsertStatus::kInserted);
  CHECK(!store.get("A"));
  counted_right();
  // 451 + 601 > 1000 with nothing finished: refused, and its key is not claimed.
  CHECK(store.insert(job_of("C", 600, "key-c")).status == JobStore::InsertStatus::kNoBytes);
  CHECK(!store.get("C"));
  CHECK(!store.find_by_idempotency_key("key-c"));
  counted_right();
  CHECK(insert(backend.replica(), job_of("D", 100, "key-c")) == JobStore::InsertStatus::kInserted);
  counted_right();
  store.erase("B");
  CHECK(backend.byte_count() == stored_bytes(*store.get("D")));
  counted_right();
}

// A replan kept on the job, as JobManager::record_replan keeps it.
std::optional<JobRecord> add_replan(JobStore& store, const std::string& id, std::uint64_t index,
                                    const std::string& plan) {
  return store.update(id, [&](JobRecord& j) {
    j.replans.push_back({index, now_ms(), text("{\"state\":" + std::to_string(index) + "}"),
                         text(plan)});
    if (j.replans.size() > 2) j.replans.erase(j.replans.begin());
    return true;
  });
}

TEST_CASE_TEMPLATE(
    "store conformance: a job's name and replans are kept with it, counted in its bytes, and "
    "go with it",
    Backend, STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  JobRecord named = new_job("named", JobState::kSucceeded);
  named.name = "Survey \xc3\xa9 north";
  named.result = text("{\"plan\":1}");
  CHECK(insert(store, named) == JobStore::InsertStatus::kInserted);
  CHECK(backend.replica().get("named")->name == named.name);
  CHECK(backend.replica().get_status("named")->name == named.name);
  CHECK(store.list(10, std::nullopt, std::nullopt).jobs.at(0).name == named.name);
  CHECK(backend.replica().get("named")->replans.empty());  // none yet: none written

  const WallClock::time_point before = now_ms();
  add_replan(store, "named", 0, "{\"rest\":0}");
  add_replan(backend.replica(), "named", 1, "{\"rest\":1}");
  add_replan(store, "named", 2, "{\"rest\":2}");  // the oldest goes
  const std::optional<JobRecord> got = backend.replica().get("named");
  REQUIRE(got);
  REQUIRE(got->replans.size() == 2);
  CHECK(got->replans[0].index == 1);
  CHECK(got->replans[1].index == 2);
  CHECK(*got->replans[0].request == "{\"state\":1}");
  CHECK(*got->replans[1].plan == "{\"rest\":2}");
  CHECK(got->replans[1].received_at >= before);
  CHECK(got->name == named.name);
  CHECK(backend.byte_count() == stored_bytes(*got));
  CHECK(stored_bytes(*got) == stored_bytes(named) + 2 * (std::strlen("{\"state\":1}") +
                                                          std::strlen("{\"rest\":1}")));
  // A snapshot is the job without its texts.
  const std::vector<JobRecord> snapshots = store.changes("named", 0, in(100ms));
  REQUIRE(!snapshots.empty());
  CHECK(snapshots.back().replans.empty());

  store.erase("named");
  CHECK(!backend.replica().get("named"));
  CHECK(backend.byte_count() == 0);
  CHECK(insert(store, new_job("named")) == JobStore::InsertStatus::kInserted);
  CHECK(store.get("named")->replans.empty());  // nothing of the old job's is left
  CHECK(store.get("named")->name.empty());
}

TEST_CASE_TEMPLATE(
    "store conformance: a finished job expires its TTL after it finished, not "
    "after it was created",
    Backend, STORE_BACKENDS) {
  StoreOptions limits;
  limits.ttl = std::chrono::hours(1);
  Backend backend(limits);
  JobStore& store = backend.store();
  const WallClock::time_point now = now_ms();

  // Waited and ran for three hours, ended now.
  JobRecord slow = new_job("slow", JobState::kQueued, "key-slow");
  slow.created_at = now - std::chrono::hours(3);
  store.insert(slow);
  store.take(in(1000ms));
  start(store, "slow");
  succeed(store, "slow", "{\"plan\":1}", now);
  // Inserted already ended (as a cached answer is), half an hour ago, created long before.
  JobRecord ended = new_job("ended", JobState::kFailed);
  ended.created_at = now - std::chrono::hours(3);
  ended.finished_at = now - 30min;
  store.insert(ended);
  // Queued for ten hours: an unfinished job never expires.
  JobRecord waiting = new_job("waiting");
  waiting.created_at = now - std::chrono::hours(10);
  store.insert(waiting);

  CHECK(store.expire(now + 30min - 1ms).empty());
  CHECK(store.expire(now + 30min) == std::vector<std::string>{"ended"});
  CHECK(store.expire(now + 60min - 1ms).empty());
  CHECK(store.get("slow"));
  CHECK(store.expire(now + 60min) == std::vector<std::string>{"slow"});
  CHECK(!store.get("slow"));
  CHECK(!store.find_by_idempotency_key("key-slow"));
  CHECK(store.expire(now + std::chrono::hours(100)).empty());
  CHECK(store.get("waiting"));
  CHECK(store.counts().total() == 1);
}

TEST_CASE_TEMPLATE("store conformance: list pages newest first, by state, from a cursor", Backend,
                   STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  for (const char* id : {"j1", "j2", "j3", "j4", "j5", "j6"}) store.insert(new_job(id));
  for (const char* id : {"j2", "j4", "j5"}) succeed(store, id, "{}");
  const std::uint64_t sequence_of_j3 = store.get("j3")->sequence;

  const JobPage first = backend.replica().list(4, std::nullopt, std::nullopt);
  CHECK(ids_of(first) == std::vector<std::string>{"j6", "j5", "j4", "j3"});
  // A listed job says whether it has a result, as GET job does (the page's plan column).
  for (const JobRecord& job : first.jobs)
    CHECK_MESSAGE(static_cast<bool>(job.result) == (job.state == JobState::kSucceeded), job.id);
  REQUIRE(first.next);
  CHECK(*first.next == sequence_of_j3);
  const JobPage last = store.list(4, first.next, std::nullopt);
  CHECK(ids_of(last) == std::vector<std::string>{"j2", "j1"});
  CHECK(!last.next);
  const JobPage exactly = store.list(2, sequence_of_j3, std::nullopt);  // no more after it
  CHECK(ids_of(exactly) == std::vector<std::string>{"j2", "j1"});
  CHECK(!exactly.next);

  const JobPage succeeded = store.list(2, std::nullopt, JobState::kSucceeded);
  CHECK(ids_of(succeeded) == std::vector<std::string>{"j5", "j4"});
  REQUIRE(succeeded.next);
  const JobPage rest = store.list(2, succeeded.next, JobState::kSucceeded);
  CHECK(ids_of(rest) == std::vector<std::string>{"j2"});
  CHECK(!rest.next);
  const JobPage queued = store.list(10, std::nullopt, JobState::kQueued);
  CHECK(ids_of(queued) == std::vector<std::string>{"j6", "j3", "j1"});
  CHECK(store.list(10, std::nullopt, JobState::kRunning).jobs.empty());
  CHECK(!store.list(10, std::nullopt, JobState::kRunning).next);
}

TEST_CASE_TEMPLATE(
    "store conformance: changes() gives newer snapshots, or waits until its "
    "deadline",
    Backend, STORE_BACKENDS) {
  Backend backend(StoreOptions{});
  JobStore& store = backend.store();
  store.insert(new_job("a"));

  const std::vector<JobRecord> from_start = store.changes("a", 0, in(1000ms));
  REQUIRE(!from_start.empty());
  CHECK(from_start.back().version == 1);
  CHECK(from_start.back().state == JobState::kQueued);
  CHECK(!from_start.back().scenario);  // snapshots carry no scenario

  const std::uint64_t version = store.get("a")->version;
  CHECK(store.changes("a", version, in(200ms)).empty());  // nothing changed until the deadline
  CHECK(store.changes("nobody", 0, in(200ms)).empty());

  // A change on the other replica wakes a waiting reader.
  std::thread writer([&] {
    std::this_thread::sleep_for(100ms);
    backend.replica().update("a", [](JobRecord& j) {
      j.state = JobState::kRunning;
      j.progress = JobProgress{"nlp", 7, 1000.0, 0.5};
      return true;
    });
  });
  const std::vector<JobRecord> seen = store.changes("a", version, in(10000ms));
  writer.join();
  REQUIRE(!seen.empty());
  for (const JobRecord& snapshot : seen) CHECK(snapshot.version > version);
  CHECK(seen.back().version == store.get("a")->version);
  CHECK(seen.back().state == JobState::kRunning);
  REQUIRE(seen.back().progress);
  CHECK(seen.back().progress->iteration == 7);

  store.erase("a");
  CHECK(store.changes("a", 0, in(200ms)).empty());
}

TEST_CASE_TEMPLATE("store conformance: every operation works with one connection to the store",
                   Backend, STORE_BACKENDS) {
  // A store with a bounded pool, where one step waited for a second connection while it
  // held the first, would wait for itself: each operation holds one at a time.
  StoreOptions options;
  options.capacity = 2;
  options.max_bytes = 100000;
  options.cache_entries = 4;
  options.max_connections = 1;
  Backend backend(options);
  JobStore& store = backend.store();
  CHECK(insert(store, new_job("old", JobState::kSucceeded, "key-old")) ==
        JobStore::InsertStatus::kInserted);
  CHECK(insert(store, new_job("a", JobState::kQueued, "key-a")) ==
        JobStore::InsertStatus::kInserted);
  // Full: the finished job makes room, within the insert.
  CHECK(insert(store, new_job("b", JobState::kQueued, "key-b")) ==
        JobStore::InsertStatus::kInserted);
  CHECK(!store.get("old"));
  CHECK(store.insert(new_job("retry", JobState::kQueued, "key-a")).job.id == "a");
  REQUIRE(store.find_by_idempotency_key("key-b"));
  CHECK(store.find_by_idempotency_key("key-b")->id == "b");

  const std::optional<Lease> lease = store.take(in(1000ms));
  REQUIRE(lease);
  CHECK(lease->job_id == "a");
  const Lease held = started(store, *lease);
  CHECK(store.renew(held));
  const std::optional<JobRecord> done = succeed(store, "a", "{\"plan\":1}");
  REQUIRE(done);
  store.ack(held);
  store.remember_result(*store.get("a"));
  CHECK(store.find_result(done->scenario_hash, *store.get("a")->scenario));
  CHECK(store.erase("b"));
  CHECK(store.expire(now_ms() + std::chrono::hours(2)) == std::vector<std::string>{"a"});
  CHECK(store.counts().total() == 0);
}
