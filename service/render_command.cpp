#include "service/render_command.h"

#include <fstream>
#include <iostream>

#include "api/output_formats.h"
#include "api/scenario_json.h"
#include "service/input_file.h"

namespace buoyplan::service {
namespace {

constexpr const char* kDefaultFormat = "svg";

const api::OutputFormat& format_named(const std::string& name) {
  if (const api::OutputFormat* format = api::find_output_format(name)) return *format;
  throw std::invalid_argument("--format must be " + api::output_format_names());
}

}  // namespace

std::string render_usage() {
  std::string names, needing_origin;
  for (const api::OutputFormat& format : api::output_formats()) {
    names += (names.empty() ? "" : "|") + std::string(format.name);
    if (format.needs_origin)
      needing_origin += (needing_origin.empty() ? "" : ", ") + std::string(format.name);
  }
  return "  buoyplan render PLAN.json [--format " + names + "] [-o FILE]\n"
         "      Draws or converts a plan with the service's renderers (default: " +
         kDefaultFormat + ").\n      Formats that need the scenario's origin {lat, lon}: " +
         needing_origin + ".\n";
}

int render_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                   std::ostream& err) {
  std::string path, format = kDefaultFormat, output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool takes_value = args[i] == "--format" || args[i] == "-o";
    if (takes_value && i + 1 < args.size()) {
      std::string& target = args[i] == "-o" ? output : format;
      target = args[++i];
    } else if (path.empty()) {
      path = args[i];
    } else {
      err << "error: unexpected argument " << args[i] << "\n";
      return 2;
    }
  }
  if (path.empty()) {
    err << "error: render needs a PLAN file\n";
    return 2;
  }
  try {
    const api::OutputFormat& renderer = format_named(format);
    const std::string text = renderer.render(api::parse_json_text(read_input_file(path, in)));
    if (output.empty()) {
      out << text;
    } else {
      std::ofstream file(output);
      if (!(file << text)) throw std::runtime_error("cannot write " + output);
    }
    return 0;
  } catch (const api::InvalidInput& e) {
    for (const api::InputError& x : e.errors)
      err << "error: " << path << ": " << x.pointer << ": " << x.message << "\n";
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace buoyplan::service
