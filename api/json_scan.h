// A streaming pass over JSON text that counts what the parsed document would hold, keeping
// only the path it is at: a gate before building a DOM, which costs some 100 bytes a value
// (1 MiB of `{}` parses to 29 MB). No HTTP here: the limits are the caller's.
#pragma once

#include <cstddef>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace buoyplan::api {

struct LongArray {
  std::string pointer;  // JSON pointer to the array
  std::size_t items = 0;
};

struct JsonScanLimits {
  std::size_t max_values = 0;  // values and keys of the whole document
  std::size_t max_items = 0;   // entries of any one array, but those below
  // Arrays allowed more entries than max_items: each at its pointer, its most entries.
  std::vector<LongArray> longer_arrays;
};

struct JsonScan {
  std::string malformed;   // not empty: the text is no JSON (parse_json_text's message)
  std::size_t values = 0;  // values and keys in all (up to the error, when malformed)
  // The first array to end holding more than max_items entries, with all its entries.
  std::optional<LongArray> long_array;
  // The container in which the count passed max_values, when it did.
  std::optional<std::string> values_passed_at;
  // Pointers to keys given again in the same object (the first kMaxDuplicateKeys, looked
  // for until the count passes max_values): parsers disagree on which one counts, so a
  // document holding one means two things.
  std::vector<std::string> duplicate_keys;
  static constexpr std::size_t kMaxDuplicateKeys = 10;
};

// Reads the whole text (a limit passed does not stop it: malformed text is reported as
// such, as when parsed). It holds one frame per level of nesting: bound the depth first.
JsonScan scan_json(const std::string& text, const JsonScanLimits& limits);

// "malformed JSON: " and nlohmann's message without its "[json.exception.…] " prefix,
// which means nothing to users.
std::string malformed_json_message(const std::exception& e);

}  // namespace buoyplan::api
