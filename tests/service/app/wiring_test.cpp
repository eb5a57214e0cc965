// Unit tests of service/app/wiring: every option reaches the part that uses it.
#include "tests/service/helpers.h"

TEST_CASE("each option set by a flag reaches its part's options") {
  const ConfigResult r = parse(
      {"--max-buoys",       "9",    "--max-slots",        "300",       "--max-laps",         "4",
       "--job-time-limit",  "12.5", "--job-memory-limit", "536870912", "--max-string-chars", "20",
       "--max-json-values", "777",  "--queue-depth",      "5",         "--retry-after",      "7",
       "--lease",           "3",    "--max-attempts",     "2",         "--max-job-bytes",    "2048",
       "--workers",         "3",    "--kill-grace",       "0.5",       "--max-risk-samples", "250",
       "--fleet-coordinators", "2"});
  REQUIRE(r.error.empty());
  const AdmissionLimits admission = admission_limits(r.config);
  CHECK(admission.max_buoys == 9);
  CHECK(admission.max_slots == 300);
  CHECK(admission.max_laps == 4);
  CHECK(admission.max_risk_samples == 250);
  CHECK(admission.job_time_limit_s == 12.5);
  CHECK(admission.max_memory_bytes == 536870912.0);
  CHECK(admission.max_string_chars == 20u);
  CHECK(admission.max_json_values == 777u);

  const JobManagerOptions jobs = job_manager_options(r.config);
  CHECK(jobs.queue_capacity == 5u);
  CHECK(jobs.retry_after_s == 7);
  CHECK(jobs.limits.lease_s == 3);
  CHECK(jobs.limits.max_attempts == 2);
  CHECK(jobs.limits.max_job_bytes == 2048u);

  const WorkerOptions workers = worker_options(r.config);
  CHECK(workers.count == 3);
  CHECK(workers.job_time_limit_s == 12.5);
  CHECK(workers.kill_grace_s == 0.5);
  CHECK(workers.memory_limit_bytes == 536870912u);
  CHECK(workers.fleet_coordinators == 2);

  CHECK(evaluate_child(r.config).memory_limit_bytes == 536870912u);
}
