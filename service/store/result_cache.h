// The result cache of a job store: a succeeded job remembered under its scenario
// fingerprint, found again only when the scenario text is identical and the job still
// exists (store_policy.h: answers_from_cache). At most StoreOptions::cache_entries results,
// the least recently remembered dropped first.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "service/jobs/job.h"

namespace buoyplan::service {

class ResultCache {
 public:
  virtual ~ResultCache() = default;

  virtual void remember_result(const JobRecord& succeeded) = 0;
  virtual std::optional<JobRecord> find_result(std::uint64_t scenario_hash,
                                               const std::string& scenario) const = 0;
};

}  // namespace buoyplan::service
