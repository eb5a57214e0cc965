#include "api/text.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace buoyplan::api {

std::string shortest_number(double x) {
  if (!std::isfinite(x)) return "";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::string fixed_number(double x, int decimals) {
  if (!std::isfinite(x)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  const std::string s = buffer;
  return s.find_first_not_of("-0.") == std::string::npos ? s.substr(s[0] == '-') : s;
}

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' ? '?' : c;
    }
  }
  return out;
}

}  // namespace buoyplan::api
