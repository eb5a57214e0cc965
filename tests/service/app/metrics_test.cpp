// Unit tests of service/app/metrics: metrics.
#include "tests/service/helpers.h"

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
