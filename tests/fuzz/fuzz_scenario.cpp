// libFuzzer target: a POST /v1/jobs body as the service admits it. JSON text (depth check,
// parse) -> api::read_scenario -> this server's limits and resource estimate. Any bad input
// must end in ProblemError, never in a crash, a sanitizer report or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "service/jobs/admission.h"
#include "service/http/problem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace buoyplan::service;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    admit_scenario(parse_body(text), AdmissionLimits{});
  } catch (const ProblemError&) {
  }
  return 0;
}
