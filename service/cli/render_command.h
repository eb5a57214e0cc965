// `buoyplan render PLAN.json [--format NAME] [-o FILE]`: a plan file in any format of the
// registry (api/output_formats.h), through the same renderers as the service.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace buoyplan::service {

// Returns the exit code: 0 rendered, 2 bad input, 3 a plan with nothing to fly (no
// trajectory: every format but json refuses it). Throws nothing.
int render_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                   std::ostream& err);

// The command's lines of `buoyplan --help`, with every format of the registry.
std::string render_usage();

}  // namespace buoyplan::service
