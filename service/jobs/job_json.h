// Jobs as the API shows them (openapi.yaml: Job, Progress). No HTTP here. (The worker's
// progress lines are read by service/exec/child_protocol.h.)
#pragma once

#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "service/jobs/job.h"

namespace buoyplan::service {

class JobManager;

// id, name, state, timestamps, progress, error, plan summary, links. queue_position (0 = next)
// only for a queued job.
nlohmann::json job_to_json(const JobRecord& job, std::optional<std::size_t> queue_position);
// The same, with the job's place in the queue asked of the manager when it is queued.
nlohmann::json job_to_json(const JobRecord& job, const JobManager& jobs);

nlohmann::json progress_to_json(const JobProgress& progress);

// GET /v1/jobs/{id}/replans' items, oldest first: {index, received_at, request, plan}.
nlohmann::json replans_to_json(const std::vector<ReplanRecord>& replans);

}  // namespace buoyplan::service
