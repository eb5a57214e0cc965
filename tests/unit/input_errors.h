// Test helpers shared by the api and render suites: which pointers a scenario's errors name.
#pragma once

#include <string>
#include <vector>

#include "api/scenario_json.h"

namespace buoyplan::testing {

// The pointers of every error parse_scenario reports; empty when it accepts the scenario.
inline std::vector<std::string> error_pointers(const nlohmann::json& scenario) {
  std::vector<std::string> pointers;
  try {
    api::parse_scenario(scenario);
  } catch (const api::InvalidInput& e) {
    for (const auto& error : e.errors) pointers.push_back(error.pointer);
  }
  return pointers;
}

inline bool contains(const std::vector<std::string>& xs, const std::string& x) {
  for (const std::string& y : xs)
    if (y == x) return true;
  return false;
}

}  // namespace buoyplan::testing
