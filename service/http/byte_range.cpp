#include "service/http/byte_range.h"

#include <cctype>
#include <limits>
#include <optional>
#include <string_view>

namespace buoyplan::service {
namespace {

constexpr std::size_t kHuge = std::numeric_limits<std::size_t>::max();

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Digits only; a number past size_t saturates (it lies past any end).
std::optional<std::size_t> position(std::string_view digits) {
  if (digits.empty()) return std::nullopt;
  std::size_t n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto d = static_cast<std::size_t>(c - '0');
    n = n > (kHuge - d) / 10 ? kHuge : n * 10 + d;
  }
  return n;
}

bool is_bytes_unit(std::string_view unit) {
  if (unit.size() != 5) return false;
  for (std::size_t i = 0; i < 5; ++i)
    if (std::tolower(static_cast<unsigned char>(unit[i])) != "bytes"[i]) return false;
  return true;
}

// The one range-spec of "bytes=SPEC", empty list elements skipped (RFC 9110 5.6.1);
// nullopt when there are none or several.
std::optional<std::string_view> single_spec(std::string_view specs) {
  std::optional<std::string_view> found;
  for (std::size_t begin = 0; begin <= specs.size();) {
    const std::size_t end = std::min(specs.find(',', begin), specs.size());
    const std::string_view spec = trimmed(specs.substr(begin, end - begin));
    if (!spec.empty()) {
      if (found) return std::nullopt;
      found = spec;
    }
    begin = end + 1;
  }
  return found;
}

}  // namespace

RangeAnswer answer_range(const RangeRequest& request, std::size_t length) {
  const RangeAnswer whole;
  if (request.range.empty()) return whole;
  if (!request.if_range.empty() && (request.etag.empty() || request.if_range != request.etag))
    return whole;
  const std::string_view range = trimmed(request.range);
  const std::size_t equals = range.find('=');
  if (equals == std::string_view::npos || !is_bytes_unit(trimmed(range.substr(0, equals))))
    return whole;
  const std::optional<std::string_view> spec = single_spec(range.substr(equals + 1));
  if (!spec) return whole;
  const std::size_t dash = spec->find('-');
  if (dash == std::string_view::npos) return whole;
  const std::string_view first_text = spec->substr(0, dash), last_text = spec->substr(dash + 1);
  RangeAnswer answer;
  answer.kind = RangeAnswer::kPart;
  if (first_text.empty()) {  // "-N": the last N bytes
    const std::optional<std::size_t> suffix = position(last_text);
    if (!suffix) return whole;
    if (*suffix == 0 || length == 0) return {RangeAnswer::kUnsatisfiable};
    answer.length = std::min(*suffix, length);
    answer.first = length - answer.length;
    return answer;
  }
  const std::optional<std::size_t> first = position(first_text);
  const std::optional<std::size_t> last =
      last_text.empty() ? std::optional<std::size_t>(kHuge) : position(last_text);
  if (!first || !last || *last < *first) return whole;
  if (*first >= length) return {RangeAnswer::kUnsatisfiable};
  answer.first = *first;
  answer.length = std::min(*last, length - 1) - *first + 1;
  return answer;
}

std::string content_range(const RangeAnswer& answer, std::size_t length) {
  if (answer.kind != RangeAnswer::kPart) return "bytes */" + std::to_string(length);
  return "bytes " + std::to_string(answer.first) + "-" +
         std::to_string(answer.first + answer.length - 1) + "/" + std::to_string(length);
}

}  // namespace buoyplan::service
