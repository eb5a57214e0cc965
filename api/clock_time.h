// A scenario's optional "start_time": the UTC clock time of the flight's t = 0, as RFC 3339
// writes it ("2026-12-21T09:30:00Z"). The solver never sees it: the plan echoes it, and the
// renderers turn a plan's t into clock times for a person or a ground station. No HTTP here.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/scenario_json.h"

namespace buoyplan::api {

// An instant, in seconds since 1970-01-01T00:00:00Z without leap seconds (POSIX time).
struct UtcTime {
  double unix_s = 0;
};

// The RFC 3339 UTC time at f ("YYYY-MM-DDTHH:MM:SS", optional fraction, then "Z"), checked
// (a real date, hours < 24, minutes and seconds < 60); nullopt when absent or bad, the
// error recorded at f.
std::optional<UtcTime> read_utc_time(JsonReader& r, const Field& f);

// Records an error at start_time when a flight of flight_s seconds from start would end
// after 9999-12-31T23:59:59Z: RFC 3339 writes four-digit years, and every format with clock
// times would write the year 10000.
void require_end_writable(JsonReader& r, const Field& start_time, UtcTime start, double flight_s);

// The document's "start_time" (a scenario's or a plan's echo of it); nullopt when it has
// none. Throws InvalidInput naming /start_time when it is bad.
std::optional<UtcTime> parse_start_time(const nlohmann::json& document);

// "2026-12-21T09:30:00.000Z": RFC 3339, to the millisecond. Every format writes this form.
std::string rfc3339(UtcTime t);

// "09:30:00": the time of day, to the nearest second.
std::string clock_of_day(UtcTime t);

// t + seconds.
inline UtcTime later(UtcTime t, double seconds) { return {t.unix_s + seconds}; }

}  // namespace buoyplan::api
