// The OpenAPI document the server was built with (openapi.yaml at the top of the source
// tree), embedded in the binary, served at GET /openapi.yaml.
#pragma once

#include <string_view>

namespace buoyplan::service {

std::string_view openapi_yaml();

}  // namespace buoyplan::service
