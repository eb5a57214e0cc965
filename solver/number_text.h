// A number in messages, metrics and help texts, as a stream prints it by default (six
// significant digits: 0.5, 1e+09, 600): the one way every layer writes a number as words.
#pragma once

#include <sstream>
#include <string>

namespace buoyplan {

inline std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace buoyplan
