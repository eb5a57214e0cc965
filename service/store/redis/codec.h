// The job record as the Redis store keeps it: the record as JSON (meta) without its
// scenario, result and replans texts, which are fields of their own; times in whole
// milliseconds.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "service/jobs/job.h"
#include "service/store/redis/client.h"

namespace buoyplan::service {

std::string record_to_meta(const JobRecord& job);
// A record with a result stands for it with an empty text (the text is read apart).
JobRecord record_from_meta(const std::string& meta);

// The replans field: each replan's index, time and the sizes of its two texts, then the
// texts. A record written before replans were kept has none (nil: empty).
std::string replans_to_text(const std::vector<ReplanRecord>& replans);
std::vector<ReplanRecord> replans_from_text(const std::string& text);

namespace redis {

std::int64_t to_ms(WallClock::time_point t);

// HMGET job:{id} meta [scenario [result [replans]]] -> the record (the texts when asked).
std::optional<JobRecord> decode_job(const Reply& fields);

}  // namespace redis
}  // namespace buoyplan::service
