// Unit tests of service/store/redis_store: the Redis store's record codec.
#include "tests/service/helpers.h"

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

TEST_CASE("a job's owner survives the Redis record") {
  JobRecord job;
  job.id = "j1";
  job.owner = "alice";
  CHECK(record_from_meta(record_to_meta(job)).owner == "alice");
}

TEST_CASE("a fleet child's parent and a fleet job's children count survive the Redis record") {
  JobRecord job = record("j1", JobState::kRunning);
  job.parent = "j0";
  job.progress = JobProgress{"fleet", 3, 5e4, 1.5, ChildCount{2, 5}};
  const JobRecord back = record_from_meta(record_to_meta(job));
  CHECK(back.parent == "j0");
  REQUIRE(back.progress->children);
  CHECK(back.progress->children->done == 2);
  CHECK(back.progress->children->total == 5);
  CHECK(record_from_meta(record_to_meta(record("j2"))).parent.empty());
}

TEST_CASE("a job's name survives the Redis record; a record written before names has none") {
  JobRecord job = record("j1");
  job.name = "north survey";
  CHECK(record_from_meta(record_to_meta(job)).name == "north survey");
  nlohmann::json older = nlohmann::json::parse(record_to_meta(job));
  older.erase("name");
  CHECK(record_from_meta(older.dump()).name.empty());
}

TEST_CASE("a job's replans survive the Redis replans field") {
  const WallClock::time_point at = std::chrono::time_point_cast<std::chrono::milliseconds>(
      WallClock::now());
  std::vector<ReplanRecord> replans = {
      {3, at, std::make_shared<const std::string>("{\"state\":{}}"),
       std::make_shared<const std::string>("{\"status\":\"optimal\"}")},
      {4, at + std::chrono::seconds(1), std::make_shared<const std::string>("{\n\"a\": 1}\n"),
       std::make_shared<const std::string>("{\"x\":\"3 4 5 6\\n\"}")}};
  const std::vector<ReplanRecord> back = replans_from_text(replans_to_text(replans));
  REQUIRE(back.size() == 2);
  CHECK(back[0].index == 3);
  CHECK(back[0].received_at == at);
  CHECK(*back[0].request == "{\"state\":{}}");
  CHECK(*back[0].plan == "{\"status\":\"optimal\"}");
  CHECK(back[1].index == 4);
  CHECK(back[1].received_at == at + std::chrono::seconds(1));
  CHECK(*back[1].request == *replans[1].request);  // newlines and digits inside: as they were
  CHECK(*back[1].plan == *replans[1].plan);
  CHECK(replans_from_text("").empty());
  const std::string text = replans_to_text(replans);
  CHECK_THROWS(replans_from_text(text.substr(0, text.size() - 1)));
}
