// Counters and a histogram of the service, written in the Prometheus text format (0.0.4).
// Gauges that other parts own (jobs by state, queue depth, busy workers) are passed in at
// render time, so that each number has one owner.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "service/http/connections.h"
#include "service/jobs/job.h"
#include "service/store/job_store.h"

namespace buoyplan::service {

struct Gauges {
  StateCounts jobs;
  std::size_t queue_depth = 0;
  std::size_t queue_capacity = 0;
  std::size_t workers = 0;
  std::size_t busy_workers = 0;
  std::size_t sse_streams = 0;
  std::size_t waiters = 0;
  bool shutting_down = false;
  ConnectionCounts connections;  // of the connection guard
  std::size_t connections_max = 0;
};

class Metrics {
 public:
  // Upper bounds (seconds) of the solve-duration histogram buckets; +Inf is implied.
  static constexpr std::array<double, 12> kSolveBuckets = {0.1, 0.25, 0.5, 1,   2.5, 5,
                                                           10,  30,   60,  120, 300, 600};

  void count_request(const std::string& route, int status);
  void count_submitted(bool from_cache);
  void count_finished(JobState state, double solve_seconds, bool ran);
  void count_rejected(const std::string& reason);  // queue_full, shutting_down, ...

  std::string render(const Gauges& gauges) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::uint64_t submitted_ = 0, cache_hits_ = 0;
  std::map<std::string, std::uint64_t> finished_, rejected_;
  std::array<std::uint64_t, kSolveBuckets.size()> solve_buckets_{};
  std::uint64_t solve_count_ = 0;
  double solve_sum_ = 0;
};

}  // namespace buoyplan::service
