// `buoyplan serve` and `buoyplan worker`: the HTTP service and the workers, wired
// together, until SIGTERM or SIGINT.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace buoyplan::service {

// args exclude "serve". Returns the exit code: 0 after a graceful shutdown, 2 for a bad
// configuration, 1 when the server cannot listen.
int run_serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `buoyplan worker --store URL [--workers N]`: takes jobs from a shared store's queue and
// runs each in a child process, with no HTTP. The same options and exit codes as serve.
int run_worker(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace buoyplan::service
