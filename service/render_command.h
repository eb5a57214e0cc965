// `buoyplan render PLAN.json [--format svg|csv|geojson|json] [-o FILE]`: a plan file in the
// formats the service serves, through the same api renderers.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace buoyplan::service {

// Returns the exit code (0 rendered, 2 bad input). Throws nothing.
int render_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                   std::ostream& err);

}  // namespace buoyplan::service
