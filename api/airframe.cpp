#include "api/airframe.h"

#include "api/text.h"

namespace buoyplan::api {

std::vector<std::string> airframe_warnings(const Parameters& params) {
  std::vector<std::string> warnings;
  if (params.v_stall < kLowestRealisticStallMps)
    warnings.push_back("params.v_stall " + shortest_number(params.v_stall) +
                       " m/s is below what a small fixed wing can fly (stall above " +
                       shortest_number(kLowestRealisticStallMps) +
                       " m/s): check the planned airspeeds against the airframe");
  if (params.v_max > kHighestRealisticLimitMps)
    warnings.push_back("params.v_max " + shortest_number(params.v_max) +
                       " m/s is above what a small fixed wing can fly (at most " +
                       shortest_number(kHighestRealisticLimitMps) +
                       " m/s): check the planned airspeeds against the airframe");
  return warnings;
}

}  // namespace buoyplan::api
