// The change feed of a job store: waiting for a change of one job (long-polls, event
// streams). A condition variable in memory; a per-job stream of snapshots in Redis (which
// also lets an event stream resume elsewhere).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "service/jobs/job.h"

namespace buoyplan::service {

class JobChanges {
 public:
  using Deadline = std::chrono::steady_clock::time_point;
  virtual ~JobChanges() = default;

  // Snapshots of the job newer than after_version, oldest first, waiting until deadline
  // for the first one (empty: none came, or there is no such job). Snapshots carry no
  // scenario and no replans; a shared store leaves the result text out too (an empty text
  // stands for it: result_available stays true). A store without history (memory) returns
  // only the latest.
  virtual std::vector<JobRecord> changes(const std::string& id, std::uint64_t after_version,
                                         Deadline deadline) const = 0;
};

}  // namespace buoyplan::service
