// The buoyplan command line: solve a scenario, check a plan against one. Streams are passed
// in so that tests can run it without a process.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace buoyplan::service {

enum ExitCode : int {
  kExitOk = 0,             // a plan was found (optimal, feasible, time_limit); a plan checks out
  kExitInternalError = 1,  // a bug, or the machine ran out of something
  kExitBadInput = 2,       // bad command line, unreadable file, or invalid scenario / plan
  kExitInfeasible = 3,     // solve found no plan; check found the plan infeasible; render:
                           // the plan has nothing to fly
  kExitOutOfMemory = 4,    // an allocation failed (past the service's --job-memory-limit)
};

// Runs `buoyplan ARGS...` (args exclude the program name). Never throws.
int run_cli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
            std::ostream& err);

}  // namespace buoyplan::service
