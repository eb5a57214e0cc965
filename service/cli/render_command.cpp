#include "service/cli/render_command.h"

#include <fstream>
#include <iostream>

#include "api/fleet_plan.h"
#include "api/output_formats.h"
#include "api/scenario_json.h"
#include "api/text.h"
#include "service/cli/cli.h"
#include "service/cli/input_file.h"
#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

constexpr const char* kDefaultFormat = "svg";

struct RenderArgs {
  std::string path, format = kDefaultFormat, output;
  std::optional<std::string> uav;  // one aircraft of a fleet plan
  api::WaypointOptions waypoints;
};

const api::OutputFormat& format_named(const std::string& name) {
  if (const api::OutputFormat* format = api::find_output_format(name)) return *format;
  throw std::invalid_argument("--format must be " + api::output_format_names());
}

double number_argument(const std::string& option, const std::string& text) {
  const std::optional<double> x = number_from_text(text);
  if (!x) throw std::invalid_argument(option + " must be a number");
  return *x;
}

// Throws std::invalid_argument for a command line that makes no sense.
RenderArgs parse_args(const std::vector<std::string>& args) {
  RenderArgs out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--format" && has_value) {
      out.format = args[++i];
    } else if (a == "--uav" && has_value) {
      out.uav = args[++i];
    } else if (a == "-o" && has_value) {
      out.output = args[++i];
    } else if (a == "--tolerance-m" && has_value) {
      out.waypoints.tolerance_m = number_argument(a, args[++i]);
    } else if (a == "--speed-step-mps" && has_value) {
      out.waypoints.speed_step_mps = number_argument(a, args[++i]);
    } else if (out.path.empty()) {
      out.path = a;
    } else {
      throw std::invalid_argument("unexpected argument " + a);
    }
  }
  if (out.path.empty()) throw std::invalid_argument("render needs a PLAN file");
  if (std::string field, message; !out.waypoints.IsValid(&field, &message))
    throw std::invalid_argument(field + " " + message);
  return out;
}

void report_waypoints(const api::WaypointReport& r, std::ostream& err) {
  err << "waypoints: " << r.waypoints << ", tolerance " << api::shortest_number(r.tolerance_m)
      << " m, largest deviation " << api::fixed_number(r.max_deviation_m, 2)
      << " m, shortest spacing " << api::fixed_number(r.min_spacing_m, 1)
      << " m, largest airspeed departure " << api::fixed_number(r.max_speed_departure_mps, 2)
      << " m/s\n";
}

}  // namespace

std::string render_usage() {
  std::string names, needing_origin;
  for (const api::OutputFormat& format : api::output_formats()) {
    names += (names.empty() ? "" : "|") + std::string(format.name);
    if (format.needs_origin)
      needing_origin += (needing_origin.empty() ? "" : ", ") + std::string(format.name);
  }
  return "  buoyplan render PLAN.json [--format " + names +
         "] [-o FILE]\n"
         "                  [--uav ID] [--tolerance-m M] [--speed-step-mps V]\n"
         "      Draws or converts a plan with the service's renderers (default: " +
         kDefaultFormat +
         ").\n      Formats that need the scenario's origin {lat, lon}: " + needing_origin +
         ".\n      A plan with nothing to fly (a failed solve's) renders as json only.\n"
         "      A fleet plan renders whole as json, geojson, svg or kml; --uav ID renders one\n"
         "      aircraft's flight, in any format.\n"
         "      Waypoint formats keep the track within M metres "
         "(default 5) and command a new\n      airspeed where the plan's departs by more than "
         "V m/s (default 0.05); stderr reports them.\n";
}

int render_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                   std::ostream& err) {
  std::string path;
  try {
    const RenderArgs a = parse_args(args);
    path = a.path;
    const api::OutputFormat& renderer = format_named(a.format);
    const api::Rendering rendering = api::render_plan(
        renderer, api::parse_json_text(read_input_file(path, in)), a.waypoints, a.uav);
    if (a.output.empty()) {
      out << rendering.body;
    } else {
      std::ofstream file(a.output);
      if (!(file << rendering.body)) throw std::runtime_error("cannot write " + a.output);
    }
    if (rendering.waypoints) report_waypoints(*rendering.waypoints, err);
    return kExitOk;
  } catch (const api::NothingToFly& e) {
    // Not bad input: the plan is the record of a solve that found nothing to fly.
    err << "error: " << path << ": " << api::kNoFlightPointer << ": " << e.what() << "\n";
    return kExitInfeasible;
  } catch (const api::AircraftChoice& e) {
    err << "error: " << path << ": --uav: " << e.what();
    if (!e.uavs.empty()) err << ": add --uav ID (one of " << e.uav_list() << ")";
    err << "\n";
  } catch (const api::InvalidInput& e) {
    for (const api::InputError& x : e.errors)
      err << "error: " << path << ": " << x.pointer << ": " << x.message << "\n";
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
  }
  return kExitBadInput;
}

}  // namespace buoyplan::service
