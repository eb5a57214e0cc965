// Caps and eviction of a job store: a finished job is kept StoreOptions::ttl after it
// ended; when the store is full (capacity or max_bytes) the oldest finished job makes room
// at insert (store_policy.h). Queued and running jobs are never evicted.
#pragma once

#include <string>
#include <vector>

#include "service/jobs/job.h"

namespace buoyplan::service {

class JobRetention {
 public:
  virtual ~JobRetention() = default;

  // Forgets finished jobs whose TTL has passed; returns their ids.
  virtual std::vector<std::string> expire(WallClock::time_point now) = 0;
};

}  // namespace buoyplan::service
