// Config -> the options of every part of the service: the one place a configuration value
// is copied into a part (a new option: its row in config.cpp, then one line here). exec/,
// jobs/ and store/ take plain structs and know nothing of Config.
#pragma once

#include <cstddef>

#include "service/app/config.h"
#include "service/exec/evaluate_child.h"
#include "service/exec/worker_pool.h"
#include "service/http/connections.h"
#include "service/jobs/admission.h"
#include "service/jobs/job_manager.h"
#include "service/store/store_policy.h"

namespace buoyplan::service {

// JobManager's constructor arguments beside its store and metrics.
struct JobManagerOptions {
  std::size_t queue_capacity = 0;
  int retry_after_s = 0;
  JobLimits limits;
};

// What a request must pass (POST /v1/jobs, POST /v1/evaluate and its child).
AdmissionLimits admission_limits(const Config& config);
JobManagerOptions job_manager_options(const Config& config);
WorkerOptions worker_options(const Config& config);
EvaluateChild evaluate_child(const Config& config);
ConnectionLimits connection_limits(const Config& config);
StoreOptions store_options(const Config& config);

}  // namespace buoyplan::service
