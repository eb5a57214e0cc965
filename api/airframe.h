// Whether a plan's speed envelope is one a small fixed wing can fly. The paper's defaults
// (stall 3 m/s, limit 100 m/s) describe no real airframe: plans made with them are exported
// as they are, with these warnings in the plan's "warnings" and in every flyable file.
#pragma once

#include <string>
#include <vector>

#include "solver/model.h"

namespace buoyplan::api {

constexpr double kLowestRealisticStallMps = 8.0;    // a small fixed wing stalls above this
constexpr double kHighestRealisticLimitMps = 50.0;  // and flies no faster than this

// One sentence per speed outside that envelope; empty when both are inside.
std::vector<std::string> airframe_warnings(const Parameters& params);

}  // namespace buoyplan::api
