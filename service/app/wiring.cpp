#include "service/app/wiring.h"

#include <chrono>

namespace buoyplan::service {

AdmissionLimits admission_limits(const Config& config) {
  AdmissionLimits limits;
  limits.max_buoys = config.max_buoys;
  limits.max_slots = config.max_slots;
  limits.max_laps = config.max_laps;
  limits.max_risk_samples = config.max_risk_samples;
  limits.job_time_limit_s = config.job_time_limit_s;
  // A double: the solver's estimate it is compared with is one (resources.h).
  limits.max_memory_bytes = static_cast<double>(config.job_memory_limit_bytes);
  limits.max_string_chars = config.max_string_chars;
  limits.max_json_values = config.max_json_values;
  return limits;
}

JobManagerOptions job_manager_options(const Config& config) {
  JobManagerOptions options;
  options.queue_capacity = static_cast<std::size_t>(config.queue_depth);
  options.retry_after_s = config.retry_after_s;
  options.limits.lease_s = config.lease_s;
  options.limits.max_attempts = config.max_attempts;
  options.limits.max_job_bytes = config.max_job_bytes;
  options.limits.max_replans_kept = static_cast<std::size_t>(config.max_replans_kept);
  return options;
}

WorkerOptions worker_options(const Config& config) {
  WorkerOptions options;
  options.count = config.effective_workers();
  options.job_time_limit_s = config.job_time_limit_s;
  options.kill_grace_s = config.kill_grace_s;
  options.memory_limit_bytes = config.job_memory_limit_bytes;
  options.fleet_coordinators = config.fleet_coordinators;
  return options;
}

// The evaluate child runs under the memory limit of a job.
EvaluateChild evaluate_child(const Config& config) {
  EvaluateChild child;
  child.memory_limit_bytes = config.job_memory_limit_bytes;
  return child;
}

StoreOptions store_options(const Config& config) {
  StoreOptions options;
  options.capacity = static_cast<std::size_t>(config.store_capacity);
  options.ttl = std::chrono::milliseconds(static_cast<long long>(config.result_ttl_s * 1000));
  options.cache_entries = static_cast<std::size_t>(config.result_cache);
  options.lease = std::chrono::milliseconds(static_cast<long long>(config.lease_s * 1000));
  options.max_bytes = config.max_store_bytes;
  // A connection for each thread that may use the store at once (every HTTP connection,
  // every worker and fleet coordinator, JobManager's janitor and lease keeper): no caller
  // waits for one.
  options.max_connections = static_cast<std::size_t>(config.max_connections) +
                            static_cast<std::size_t>(config.effective_workers()) +
                            static_cast<std::size_t>(config.fleet_coordinators) + 2;
  return options;
}

ConnectionLimits connection_limits(const Config& config) {
  ConnectionLimits limits;
  limits.max_connections = config.max_connections;
  limits.header_timeout_s = config.header_timeout_s;
  limits.body_timeout_s = config.body_timeout_s;
  limits.keep_alive_s = config.keep_alive_s;
  limits.retry_after_s = config.retry_after_s;
  return limits;
}

}  // namespace buoyplan::service
