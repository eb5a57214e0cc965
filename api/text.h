// Numbers and text as the machine-readable renderers write them (csv, kml, qgc-plan,
// mavlink-wpl, svg markup). No HTTP here.
#pragma once

#include <string>

namespace buoyplan::api {

// The shortest text that reads back as x; "" for NaN or infinity.
std::string shortest_number(double x);

// x with that many decimals, "-0" written "0"; "nan" for NaN or infinity.
std::string fixed_number(double x, int decimals);

// Text content or attribute value of XML 1.0; control characters, invalid there, become '?'.
std::string escape_xml(const std::string& text);

}  // namespace buoyplan::api
