#include "api/clock_time.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <regex>

namespace buoyplan::api {
namespace {

constexpr const char* kRule =
    "must be an RFC 3339 time in UTC, such as 2026-12-21T09:30:00Z (a real date and time, "
    "ending in Z)";

bool leap_year(long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(long y, int m) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap_year(y) ? 29 : kDays[m - 1];
}

// Days from 1970-01-01 to y-m-d (proleptic Gregorian): H. Hinnant's days_from_civil.
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

struct Civil {
  std::int64_t year;
  int month, day;
};

// Its inverse, civil_from_days.
Civil civil_from_days(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const int day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  return {yoe + era * 400 + (month <= 2), month, day};
}

std::optional<UtcTime> parse_rfc3339_utc(const std::string& text) {
  static const std::regex kForm(
      R"(^(\d{4})-(\d{2})-(\d{2})[Tt](\d{2}):(\d{2}):(\d{2})(\.\d{1,9})?[Zz]$)");
  std::smatch m;
  if (!std::regex_match(text, m, kForm)) return std::nullopt;
  const long year = std::stol(m[1]);
  const int month = std::stoi(m[2]), day = std::stoi(m[3]);
  const int hour = std::stoi(m[4]), minute = std::stoi(m[5]), second = std::stoi(m[6]);
  if (month < 1 || month > 12 || day < 1 || day > days_in_month(year, month)) return std::nullopt;
  if (hour > 23 || minute > 59 || second > 59) return std::nullopt;
  const double fraction = m[7].matched ? std::stod("0" + m[7].str()) : 0.0;
  const double seconds_of_day = hour * 3600.0 + minute * 60.0 + second + fraction;
  return UtcTime{static_cast<double>(days_from_civil(year, month, day)) * 86400 + seconds_of_day};
}

// Whole units of `unit` seconds since the epoch, rounded, and split into day and rest.
struct Split {
  std::int64_t day, units_of_day;
};
Split split(UtcTime t, std::int64_t units_per_second) {
  const std::int64_t per_day = 86400 * units_per_second;
  const auto units = static_cast<std::int64_t>(std::llround(t.unix_s * units_per_second));
  const std::int64_t day = units >= 0 ? units / per_day : -((-units + per_day - 1) / per_day);
  return {day, units - day * per_day};
}

}  // namespace

std::optional<UtcTime> read_utc_time(JsonReader& r, const Field& f) {
  if (!f.value) return std::nullopt;
  const std::optional<UtcTime> t =
      f.value->is_string() ? parse_rfc3339_utc(f.value->get<std::string>()) : std::nullopt;
  if (!t) r.fail(f.at, kRule);
  return t;
}

void require_end_writable(JsonReader& r, const Field& start_time, UtcTime start, double flight_s) {
  static const double kLastWritable_s =
      static_cast<double>(days_from_civil(9999, 12, 31)) * 86400 + 86399;
  const UtcTime end = later(start, flight_s);
  if (end.unix_s > kLastWritable_s)
    r.fail(start_time.at, "the mission would end at " + rfc3339(end) +
                              " (year 10000 or later), after 9999-12-31T23:59:59Z, the last time "
                              "RFC 3339 can write: start it earlier");
}

std::optional<UtcTime> parse_start_time(const nlohmann::json& document) {
  JsonReader r;
  const std::optional<UtcTime> t =
      read_utc_time(r, member(Field{&document, Pointer()}, "start_time"));
  r.throw_if_failed();
  return t;
}

std::string rfc3339(UtcTime t) {
  const Split s = split(t, 1000);
  const Civil c = civil_from_days(s.day);
  const std::int64_t ms = s.units_of_day;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%04lld-%02d-%02dT%02lld:%02lld:%02lld.%03lldZ",
                static_cast<long long>(c.year), c.month, c.day,
                static_cast<long long>(ms / 3600000), static_cast<long long>(ms / 60000 % 60),
                static_cast<long long>(ms / 1000 % 60), static_cast<long long>(ms % 1000));
  return buffer;
}

std::string clock_of_day(UtcTime t) {
  const std::int64_t s = split(t, 1).units_of_day;
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  return buffer;
}

}  // namespace buoyplan::api
