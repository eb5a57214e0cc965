#include "service/store/store_backend.h"

namespace buoyplan::service {

std::optional<JobRecord> StoreBackend::update(const std::string& id,
                                              const std::function<bool(JobRecord&)>& change) {
  return replace(id, [&](const JobRecord& current) { return apply_change(current, change); });
}

JobPage StoreBackend::list(std::size_t limit, std::optional<std::uint64_t> before,
                           std::optional<JobState> state) const {
  PageBuilder page(limit, state);
  // One more than fit: it shows whether there is a next page.
  scan_newest_first(before, state, limit + 1,
                    [&](const JobRecord& job) { return page.offer(job); });
  return page.take();
}

void StoreBackend::remember_result(const JobRecord& succeeded) {
  if (!caches_results(options_)) return;
  const std::size_t over = cache_entries_over(options_, remember(succeeded));
  if (over > 0) forget_oldest_results(over);
}

std::optional<JobRecord> StoreBackend::find_result(std::uint64_t scenario_hash,
                                                   const std::string& scenario) const {
  if (!caches_results(options_)) return std::nullopt;
  std::optional<JobRecord> job = remembered(scenario_hash);
  if (!answers_from_cache(job, scenario)) return std::nullopt;
  return job;
}

}  // namespace buoyplan::service
