// Where jobs live, and the queue of jobs waiting for a worker: the five parts of a store,
// each its own small interface (records, queue and leases, change feed, caps and eviction,
// result cache), and their aggregate, which is what JobManager holds. The interface is what
// a shared store (Redis, for several replicas) offers too: every operation is one atomic
// step on one job or one index.
//
// Every write of one attempt of a job (its progress, its end, its lease renewal) is fenced
// with the attempt's number, the job's `attempts` when that attempt started it: a write of
// an attempt the job has moved past is refused inside the store's atomic step, never
// applied.
//
// A backend implements the parts' primitives; the rules every backend follows (identity
// on update, room at insert, the cache hit, cache size, paging, expiry) are written once,
// in store_policy.h. Backends are built by URL (store_registry.h) and pass the one
// conformance suite (tests/service/store/store_conformance_test.cpp).
//
// A shared store that cannot be reached throws StoreUnavailable from any operation.
#pragma once

#include <stdexcept>
#include <string>

#include "service/store/job_changes.h"
#include "service/store/job_queue.h"
#include "service/store/job_records.h"
#include "service/store/job_retention.h"
#include "service/store/result_cache.h"

namespace buoyplan::service {

// The store could not be reached (or answered an error): the request may be retried.
struct StoreUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class JobStore : public JobRecords,
                 public JobQueue,
                 public JobChanges,
                 public JobRetention,
                 public ResultCache {
 public:
  using Deadline = std::chrono::steady_clock::time_point;

  // True when other processes share this store (then jobs outlive this process).
  virtual bool shared() const = 0;
  // "" when the store answers; else why not (readiness).
  virtual std::string check_health() = 0;
};

}  // namespace buoyplan::service
