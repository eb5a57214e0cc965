// `buoyplan serve`: the HTTP service, wired together, until SIGTERM or SIGINT.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace buoyplan::service {

// args exclude "serve". Returns the exit code: 0 after a graceful shutdown, 2 for a bad
// configuration, 1 when the server cannot listen.
int run_serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace buoyplan::service
