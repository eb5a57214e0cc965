// POST /v1/evaluate in a child process of its own: the server never parses an evaluate body
// itself. Parsed in the server, a 1 MiB body of empty objects took 28 MB and one of 500 000
// zeros 16 MB, and the process kept much of it after (issue 12, item 2, measured); the
// child takes that, under an address-space limit, and exits.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "service/jobs/admission.h"

namespace buoyplan::service {

struct EvaluateChild {
  std::string executable = "/proc/self/exe";
  std::size_t memory_limit_bytes = 0;  // the child's RLIMIT_AS; 0 = none
  double time_limit_s = 30;            // then the child is killed, and the answer is 500
};

// The evaluation of the body (its text) by `buoyplan evaluate-request`, or throws the
// child's ProblemError (malformed-json, validation-failed; internal when the child fails).
nlohmann::json evaluate_in_child(const std::string& body, const AdmissionLimits& limits,
                                 const EvaluateChild& child);

// The child: `buoyplan evaluate-request LIMITS-JSON` (child_protocol.h) reads the body from
// stdin and writes {"evaluation": ...} or {"problem": problem document} to stdout. Returns
// the exit code.
int evaluate_request_command(const std::vector<std::string>& args, std::istream& in,
                             std::ostream& out);

}  // namespace buoyplan::service
