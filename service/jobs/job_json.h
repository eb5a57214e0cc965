// Jobs as the API shows them (openapi.yaml: Job, Progress), and the worker's progress lines
// read back. No HTTP here.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "service/jobs/job.h"

namespace buoyplan::service {

class JobManager;

// id, state, timestamps, progress, error, plan summary, links. queue_position (0 = next)
// only for a queued job.
nlohmann::json job_to_json(const JobRecord& job, std::optional<std::size_t> queue_position);
// The same, with the job's place in the queue asked of the manager when it is queued.
nlohmann::json job_to_json(const JobRecord& job, const JobManager& jobs);

nlohmann::json progress_to_json(const JobProgress& progress);

// One line of `buoyplan solve --progress` stderr: {"phase","iteration","best_energy_J",
// "elapsed_s"}. nullopt for anything else (an error message, say).
std::optional<JobProgress> parse_progress_line(std::string_view line);

}  // namespace buoyplan::service
