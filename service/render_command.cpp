#include "service/render_command.h"

#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "api/csv.h"
#include "api/geojson.h"
#include "api/scenario_json.h"
#include "api/svg.h"

namespace buoyplan::service {
namespace {

std::string read_all(const std::string& path, std::istream& in) {
  if (path == "-") return std::string(std::istreambuf_iterator<char>(in), {});
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string render(const nlohmann::json& plan, const std::string& format) {
  if (format == "svg") return api::render_svg(plan);
  if (format == "csv") return api::render_csv(plan);
  if (format == "geojson") return api::render_geojson(plan);
  if (format == "json") return plan.dump(2) + "\n";
  throw std::invalid_argument("--format must be svg, csv, geojson or json");
}

}  // namespace

int render_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                   std::ostream& err) {
  std::string path, format = "svg", output;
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
    const std::string text = render(api::parse_json_text(read_all(path, in)), format);
    if (output.empty()) {
      out << text;
    } else {
      std::ofstream file(output);
      if (!(file << text)) throw std::runtime_error("cannot write " + output);
    }
    return 0;
  } catch (const api::InvalidInput& e) {
    for (const api::InputError& x : e.errors) err << "error: " << path << ": " << x.pointer << ": " << x.message << "\n";
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace buoyplan::service
