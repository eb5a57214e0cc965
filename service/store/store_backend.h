// What a store backend derives from: the parts of JobStore that are rules over a few
// primitives (an update keeps the store's identity and order, a page of list, the result
// cache's size and hit), written once here; the backend overrides the primitives below,
// and its insert() and expire() call store_policy.h for room and expiry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "service/store/job_store.h"
#include "service/store/store_policy.h"

namespace buoyplan::service {

class StoreBackend : public JobStore {
 public:
  std::optional<JobRecord> update(const std::string& id,
                                  const std::function<bool(JobRecord&)>& change) final;
  JobPage list(std::size_t limit, std::optional<std::uint64_t> before,
               std::optional<JobState> state) const final;
  void remember_result(const JobRecord& succeeded) final;
  std::optional<JobRecord> find_result(std::uint64_t scenario_hash,
                                       const std::string& scenario) const final;

 protected:
  explicit StoreBackend(const StoreOptions& options) : options_(options) {}

  // --- the primitives ---
  // The job's next record from its current one; nullopt: leave it as it is.
  using NextRecord = std::function<std::optional<JobRecord>(const JobRecord& current)>;
  // Replaces the job by next(job) in one atomic step (next may run again: a retry after a
  // concurrent write). The job as it is afterwards; nullopt when there is no such job.
  virtual std::optional<JobRecord> replace(const std::string& id, const NextRecord& next) = 0;
  // Calls visit with the jobs older than sequence `before` (all, without it), newest first,
  // until visit returns false or there are none left. With a state, the backend may skip
  // the jobs of other states (visit skips them anyway). batch: how many visit wants at
  // least, for a backend that reads in batches.
  virtual void scan_newest_first(std::optional<std::uint64_t> before, std::optional<JobState> state,
                                 std::size_t batch,
                                 const std::function<bool(const JobRecord&)>& visit) const = 0;
  // Remembers the job's result under its scenario fingerprint, in place of any before it;
  // returns how many results are remembered now.
  virtual std::size_t remember(const JobRecord& succeeded) = 0;
  virtual void forget_oldest_results(std::size_t count) = 0;  // least recently remembered
  // The job remembered under the fingerprint, if it still exists.
  virtual std::optional<JobRecord> remembered(std::uint64_t scenario_hash) const = 0;

  const StoreOptions options_;
};

}  // namespace buoyplan::service
