// libFuzzer target: a POST /v1/evaluate body, through the handler's own path: JSON text ->
// scenario and plan parsers -> shape checks -> the one evaluator. Bad input must end in
// ProblemError, never in a crash, a sanitizer report or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "service/jobs/admission.h"
#include "service/exec/evaluate_request.h"
#include "service/http/problem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace buoyplan::service;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    evaluate_request(parse_body(text), AdmissionLimits{});
  } catch (const ProblemError&) {
  }
  return 0;
}
