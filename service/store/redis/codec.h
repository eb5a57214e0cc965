// The job record as the Redis store keeps it: the record as JSON (meta) without its
// scenario and result texts, which are fields of their own; times in whole milliseconds.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "service/jobs/job.h"
#include "service/store/redis/client.h"

namespace buoyplan::service {

std::string record_to_meta(const JobRecord& job);
// A record with a result stands for it with an empty text (the text is read apart).
JobRecord record_from_meta(const std::string& meta);

namespace redis {

std::int64_t to_ms(WallClock::time_point t);

// HMGET job:{id} meta [scenario [result]] -> the record (scenario and result when asked).
std::optional<JobRecord> decode_job(const Reply& fields);

}  // namespace redis
}  // namespace buoyplan::service
