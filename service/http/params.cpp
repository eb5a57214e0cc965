#include "service/http/params.h"

#include "solver/number_text.h"

#include <httplib.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace buoyplan::service {
namespace {

// Well-formed UTF-8 (shortest forms, no surrogates) of no control character (C0, DEL, C1).
bool printable_utf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    const std::size_t length = lead < 0x80 ? 1 : lead < 0xC2 ? 0 : lead < 0xE0 ? 2
                               : lead < 0xF0 ? 3 : lead < 0xF5 ? 4 : 0;
    if (length == 0 || i + length > text.size()) return false;
    std::uint32_t code = length == 1 ? lead : lead & (0x7F >> length);
    for (std::size_t k = i + 1; k < i + length; ++k) {
      if ((byte(k) & 0xC0) != 0x80) return false;
      code = (code << 6) | (byte(k) & 0x3F);
    }
    const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < least[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF) ||
        code < 0x20 || (code >= 0x7F && code <= 0x9F))
      return false;
    i += length;
  }
  return true;
}

}  // namespace

std::optional<std::uint64_t> parse_digits(const std::string& text) {
  // strtoull takes "-1" (as 2^64 - 1) and saturates past 2^64 - 1: digits first, then range.
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  errno = 0;
  const unsigned long long n = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return n;
}

ProblemError bad_parameter(const std::string& name, const std::string& message) {
  return ProblemError(ProblemCode::kInvalidParameter, name + " " + message, {{"", name, message}});
}

JobListQuery job_list_query(const httplib::Request& req) {
  JobListQuery query;
  if (req.has_param("limit")) {
    const std::optional<long long> n = integer_from_text(req.get_param_value("limit"));
    if (!n || *n < 1 || *n > static_cast<long long>(JobListQuery::kMaxLimit))
      throw bad_parameter(
          "limit", "must be an integer in [1, " + std::to_string(JobListQuery::kMaxLimit) + "]");
    query.limit = static_cast<std::size_t>(*n);
  }
  if (req.has_param("cursor")) {
    query.before = parse_digits(req.get_param_value("cursor"));
    if (!query.before || *query.before == 0)
      throw bad_parameter("cursor", "must be a next_cursor of an earlier page");
  }
  if (req.has_param("state")) {
    query.state = job_state_from_string(req.get_param_value("state"));
    if (!query.state)
      throw bad_parameter("state", "must be queued, running, succeeded, failed or cancelled");
  }
  if (req.has_param("parent")) {
    query.parent = req.get_param_value("parent");
    if (query.parent.empty()) throw bad_parameter("parent", "must be a job id");
  }
  return query;
}

std::string job_name_query(const httplib::Request& req, std::size_t max_bytes) {
  if (!req.has_param("name")) return {};
  std::string name = req.get_param_value("name");
  if (name.empty() || name.size() > max_bytes || !printable_utf8(name))
    throw bad_parameter("name", "must be 1 to " + std::to_string(max_bytes) +
                                    " bytes of UTF-8 without control characters");
  return name;
}

std::optional<double> wait_query(const httplib::Request& req) {
  if (!req.has_param("wait")) return std::nullopt;
  const std::optional<double> s = number_from_text(req.get_param_value("wait"));
  if (!s || !std::isfinite(*s) || *s < 0)
    throw bad_parameter("wait", "must be a number of seconds >= 0");
  return s;
}

api::WaypointOptions waypoint_query(const httplib::Request& req) {
  api::WaypointOptions options;
  for (auto [name, value] : {std::pair{"tolerance_m", &options.tolerance_m},
                             std::pair{"speed_step_mps", &options.speed_step_mps}})
    if (req.has_param(name))  // not a number: NaN, which IsValid names
      *value = number_from_text(req.get_param_value(name)).value_or(std::nan(""));
  if (std::string field, message; !options.IsValid(&field, &message))
    throw bad_parameter(field, message);
  return options;
}

std::optional<ResultFormat> format_query(const httplib::Request& req) {
  if (!req.has_param("format")) return std::nullopt;
  std::optional<ResultFormat> format = format_from_name(req.get_param_value("format"));
  if (!format) throw bad_parameter("format", "must be " + api::output_format_names());
  return format;
}

}  // namespace buoyplan::service
