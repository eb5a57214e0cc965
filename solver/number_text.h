// Numbers as words, both ways, in one place for every layer: a number in messages, metrics
// and help texts as a stream prints it by default (six significant digits: 0.5, 1e+09, 600),
// and a command line's, a query's or a URL's text read back as a number.
#pragma once

#include <cerrno>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

namespace buoyplan {

inline std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// The whole text as a number (strtod's syntax: "1e3", leading blanks), or nullopt: empty, a
// character after the number, or out of a double's range. Finiteness and range are the caller's.
inline std::optional<double> number_from_text(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return x;
}

// The whole text as a base-10 integer with its sign, or nullopt (also past long long).
inline std::optional<long long> integer_from_text(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return n;
}

}  // namespace buoyplan
