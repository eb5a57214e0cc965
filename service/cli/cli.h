// The buoyplan command line: solve a scenario, check a plan against one. Streams are passed
// in so that tests can run it without a process.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "service/exec/child_protocol.h"  // ExitCode: the CLI's exit codes are the children's

namespace buoyplan::service {

// Runs `buoyplan ARGS...` (args exclude the program name). Never throws.
int run_cli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
            std::ostream& err);

}  // namespace buoyplan::service
