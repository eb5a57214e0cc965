// Unit tests of service/app/config: configuration: defaults, flags over variables, named bad
// options, --help.
#include "tests/service/helpers.h"

TEST_CASE("the default configuration is valid and listens on loopback only") {
  const ConfigResult r = parse({});
  CHECK(r.error.empty());
  CHECK(r.config.host == "127.0.0.1");
  CHECK(r.config.port == 8080);
  CHECK(r.config.effective_workers() >= 1);
}

// The limits a server without flags applies are the ones `serve --help` states as defaults:
// changing one changes what every deployment accepts, so it must be on purpose.
TEST_CASE(
    "the default request limits: 1 MiB bodies, 100 buoys, 20000 slots, 50 laps, 100000 draws") {
  const Config c = parse({}).config;
  CHECK(c.max_body_bytes == 1u << 20);
  CHECK(c.max_buoys == 100);
  CHECK(c.max_slots == 20000);
  CHECK(c.max_laps == 50);
  CHECK(c.max_risk_samples == 100000);
  CHECK(c.max_string_chars == 64u);
  CHECK(c.job_time_limit_s == 600);
  CHECK(c.max_attempts == 3);
  CHECK(c.queue_depth == 64);
}

// The store's defaults, as `serve --help` states them (sampled mutant: the result cache's 256
// became 255 and no test saw it).
TEST_CASE(
    "the default store limits: 10000 jobs, 256 cached results, an hour, 64 MiB, 4 MiB a job") {
  const Config c = parse({}).config;
  CHECK(c.store == "memory");
  CHECK(c.store_capacity == 10000);
  CHECK(c.result_cache == 256);
  CHECK(c.result_ttl_s == 3600);
  CHECK(c.max_store_bytes == std::size_t{64} << 20);
  CHECK(c.max_job_bytes == std::size_t{4} << 20);
  CHECK(c.lease_s == 10);
}

// The job API's limits, as `serve --help` states them, and their ranges' ends.
TEST_CASE("replans kept: 10, from 0 to 1000; job names: 100 bytes, from 1 to 4096") {
  const Config c = parse({}).config;
  CHECK(c.max_replans_kept == 10);
  CHECK(c.max_job_name_bytes == 100u);
  for (const char* kept : {"0", "1000"})
    CHECK_MESSAGE(parse({"--max-replans-kept", kept}).error.empty(), kept);
  for (const char* kept : {"-1", "1001"})
    CHECK(parse({"--max-replans-kept", kept}).error.find("max-replans-kept") != std::string::npos);
  for (const char* bytes : {"1", "4096"})
    CHECK_MESSAGE(parse({"--max-job-name-bytes", bytes}).error.empty(), bytes);
  for (const char* bytes : {"0", "4097"})
    CHECK(parse({"--max-job-name-bytes", bytes}).error.find("max-job-name-bytes") !=
          std::string::npos);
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
  CHECK_THROWS_AS(make_store("redis://:6379", StoreOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(make_store("redis://h:port", StoreOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(make_store("unix://relative.sock", StoreOptions{}), std::invalid_argument);
  CHECK_NOTHROW(make_store("redis://127.0.0.1:6379/3", StoreOptions{}));  // connects only when used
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
