// Counters and a histogram of the service, written in the Prometheus text format (0.0.4).
// Gauges that other parts own (jobs by state, queue depth, busy workers) are passed in at
// render time, so that each number has one owner.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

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

// Durations, seconds, counted in buckets of upper bounds (+Inf implied), as Prometheus
// histograms are.
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds)
      : bounds_(std::move(bounds)), counts_(bounds_.size()) {}
  void observe(double seconds);
  // The _bucket, _sum and _count lines of `name`.
  void render(std::ostream& out, const char* name) const;

 private:
  std::vector<double> bounds_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t count_ = 0;
  double sum_ = 0;
};

class Metrics {
 public:

  void count_request(const std::string& route, int status);
  void count_submitted(bool from_cache);
  void count_finished(JobState state, double solve_seconds, bool ran);
  void count_rejected(const std::string& reason);  // queue_full, shutting_down, ...
  void count_replan(double seconds);               // answered, from the request's arrival
  void count_replan_refused();                     // --max-replans were running

  std::string render(const Gauges& gauges) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::uint64_t submitted_ = 0, cache_hits_ = 0;
  std::map<std::string, std::uint64_t> finished_, rejected_;
  Histogram solve_seconds_{{0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120, 300, 600}};
  // A replan's deadline is 100 ms by default: the buckets resolve the tens of milliseconds.
  Histogram replan_seconds_{{0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 10, 60}};
  std::uint64_t replans_refused_ = 0;
};

}  // namespace buoyplan::service
