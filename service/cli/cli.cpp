#include "service/cli/cli.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <fstream>
#include <iostream>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "api/geo.h"
#include "api/plan_json.h"
#include "api/scenario_json.h"
#include "service/exec/child_side.h"
#include "service/exec/evaluate_child.h"
#include "service/cli/input_file.h"
#include "service/cli/render_command.h"
#include "service/http/auth.h"
#include "service/app/serve.h"
#include "solver/evaluate.h"
#include "solver/number_text.h"
#include "solver/solve.h"

namespace buoyplan::service {
namespace {

using api::Json;

constexpr const char* kUsageHead = R"(usage:
  buoyplan solve SCENARIO.json [-o PLAN.json] [--progress]
      Plans the flight; prints the plan (JSON) to stdout, or writes it to PLAN.json.
      --progress writes one JSON line per solver progress report to stderr.
  buoyplan check SCENARIO.json PLAN.json
      Re-evaluates the plan's trajectory and schedule against the scenario; prints the
      evaluation (energy, bits, violations) as JSON.
)";
// Then render_usage() (render_command.h), which lists the registry's formats, and:
constexpr const char* kUsageTail = R"(  buoyplan serve [OPTIONS]
      The HTTP/JSON planning service; 'buoyplan serve --help' lists its options.
  buoyplan worker --store redis://HOST:PORT [--workers N]
      Solves jobs of a shared store's queue, with no HTTP (the options of serve).
  buoyplan hash-key NAME submit|read|admin [--generate]
      Prints the --api-keys line of the key read from stdin; --generate makes a random
      key instead and prints it to stderr.
  buoyplan --help | --version

  A file name "-" reads standard input.

exit codes:
  0  a plan was found (optimal, feasible, time_limit) / the plan is feasible
  1  internal error
  2  bad input: errors go to stderr as "error: [FILE: ]JSON-POINTER: message"
  3  no plan was found / the plan is infeasible / the plan has nothing to fly (render)
  4  out of memory (an allocation failed)
)";

struct Io {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

// A command line that makes no sense.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool is_option(const std::string& arg) { return arg.size() > 1 && arg[0] == '-'; }

// "error: [LABEL: ][POINTER: ]MESSAGE", one line per problem.
void print_input_errors(std::ostream& err, const api::InvalidInput& e, const std::string& label) {
  for (const api::InputError& x : e.errors) {
    err << "error: ";
    if (!label.empty()) err << label << ": ";
    if (!x.pointer.empty()) err << x.pointer << ": ";
    err << x.message << "\n";
  }
}

// Reads and parses one input file; on bad input prints every problem and returns nullopt.
template <class Parse>
auto load(const std::string& path, const std::string& label, const Io& io, Parse parse)
    -> std::optional<decltype(parse(Json()))> {
  const std::string text = read_input_file(path, io.in);
  try {
    return parse(api::parse_json_text(text));
  } catch (const api::InvalidInput& e) {
    print_input_errors(io.err, e, label);
    return std::nullopt;
  }
}

// Opened before a long solve, so that a bad -o fails at once rather than after it.
class Output {
 public:
  Output(const std::string& path, std::ostream& standard) : path_(path), standard_(standard) {
    if (path.empty() || path == "-") return;
    file_.open(path, std::ios::binary | std::ios::trunc);
    if (!file_) throw FileError("cannot write " + path + ": " + std::strerror(errno));
  }
  // Never throws on invalid UTF-8 (a string from a solver message): replaces it.
  void write(const Json& j) {
    std::ostream& out = file_.is_open() ? file_ : standard_;
    out << j.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
    out.flush();
    if (!out) throw FileError("cannot write " + (path_.empty() ? "stdout" : path_));
  }

 private:
  std::string path_;
  std::ostream& standard_;
  std::ofstream file_;
};

bool plan_found(PlanStatus status) {
  return status == PlanStatus::kOptimal || status == PlanStatus::kFeasible ||
         status == PlanStatus::kTimeLimit;
}

struct SolveArgs {
  std::string scenario_path;
  std::string output_path;
  bool progress = false;
};

SolveArgs parse_solve_args(const std::vector<std::string>& args) {
  SolveArgs parsed;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-o" || arg == "--output") {
      if (i + 1 == args.size()) throw UsageError(arg + " needs a file name");
      parsed.output_path = args[++i];
    } else if (arg == "--progress") {
      parsed.progress = true;
    } else if (is_option(arg)) {
      throw UsageError("unknown option " + arg + " for solve");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 1) throw UsageError("solve needs exactly one SCENARIO file");
  parsed.scenario_path = positional[0];
  return parsed;
}

// The scenario with its GPS origin and start time, if any: the plan echoes them for the
// map formats and the clock times.
struct LoadedScenario {
  Scenario scenario;
  std::optional<api::GeoOrigin> origin;
  std::optional<api::UtcTime> start_time;
};

LoadedScenario parse_with_echoes(const Json& document) {
  return {api::parse_scenario(document), api::parse_origin(document),
          api::parse_start_time(document)};
}

int solve_command(const std::vector<std::string>& args, const Io& io) {
  const SolveArgs parsed = parse_solve_args(args);
  const auto loaded = load(parsed.scenario_path, "", io, parse_with_echoes);
  if (!loaded) return kExitBadInput;
  Output output(parsed.output_path, io.out);
  const StopOnSignal stop_on_signal;
  SolveWatch watch(io.err, parsed.progress, [&] {
    Plan cancelled;
    cancelled.params = loaded->scenario.params;
    cancelled.status = PlanStatus::kCancelled;
    cancelled.message =
        "cancelled inside a solver step that did not return within " +
        number_text(kChildStopGraceS) + " s; no plan is kept";
    cancelled.summary.termination = Termination::kCancelled;
    output.write(
        api::plan_to_json(cancelled, loaded->scenario, loaded->origin, loaded->start_time));
  });
  const Plan plan = solve(loaded->scenario, watch.callback());
  watch.solved();
  output.write(api::plan_to_json(plan, loaded->scenario, loaded->origin, loaded->start_time));
  return plan_found(plan.status) ? kExitOk : kExitInfeasible;
}

// Both files are labelled in error lines: a pointer alone would not say which file it is in.
int check_command(const std::vector<std::string>& args, const Io& io) {
  for (const std::string& arg : args)
    if (is_option(arg)) throw UsageError("unknown option " + arg + " for check");
  if (args.size() != 2) throw UsageError("check needs SCENARIO and PLAN files");
  if (args[0] == "-" && args[1] == "-") throw UsageError("only one file can be read from stdin");

  const auto scenario = load(args[0], args[0], io, api::parse_scenario);
  if (!scenario) return kExitBadInput;
  const auto plan = load(args[1], args[1], io,
                         [&](const Json& j) { return api::parse_plan(j, scenario->buoys.size()); });
  if (!plan) return kExitBadInput;
  const MissionEvaluation verdict = evaluate_mission(*scenario, *plan);
  Output(std::string(), io.out).write(api::mission_evaluation_to_json(verdict, plan->laps));
  return verdict.total.feasible ? kExitOk : kExitInfeasible;
}

// The key is read from stdin, not from the command line (which other users can see).
int hash_key_command(const std::vector<std::string>& args, const Io& io) {
  const bool generate = args.size() == 3 && args[2] == "--generate";
  if (args.size() != 2 && !generate) throw UsageError("hash-key needs NAME ROLE [--generate]");
  const std::optional<ClientRole> role = client_role_from_string(args[1]);
  if (!role) throw UsageError("ROLE must be submit, read or admin");
  std::string key;
  if (generate) {
    key = generate_api_key();
    io.err << "key: " << key << "\n";
  } else {
    std::getline(io.in, key);
    if (!key.empty() && key.back() == '\r') key.pop_back();
  }
  try {
    io.out << api_key_line(args[0], *role, key) << "\n";
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return kExitOk;
}

bool wants_help(const std::vector<std::string>& args) {
  for (const std::string& arg : args)
    if (arg == "--help" || arg == "-h") return true;
  return false;
}

int dispatch(const std::vector<std::string>& args, const Io& io) {
  if (args.empty()) throw UsageError("no command given");
  const std::string& command = args[0];
  // serve has options of its own, and its own --help.
  if (command == "serve") return run_serve({args.begin() + 1, args.end()}, io.out, io.err);
  if (command == "worker") return run_worker({args.begin() + 1, args.end()}, io.out, io.err);
  if (command == "help" || wants_help(args)) {
    io.out << kUsageHead << render_usage() << kUsageTail;
    return kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--version") {
    io.out << "buoyplan " << BUOYPLAN_VERSION << "\n";
    return kExitOk;
  }
  if (command == "solve") return solve_command(rest, io);
  if (command == "check") return check_command(rest, io);
  if (command == "hash-key") return hash_key_command(rest, io);
  if (command == "render") return render_command(rest, io.in, io.out, io.err);
  // Not in the usage: the server's child for POST /v1/evaluate (evaluate_child.h).
  if (command == "evaluate-request") return evaluate_request_command(rest, io.in, io.out);
  throw UsageError("unknown command \"" + command + "\"");
}

}  // namespace

int run_cli(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
            std::ostream& err) {
  const Io io{in, out, err};
  try {
    return dispatch(args, io);
  } catch (const UsageError& e) {
    err << "error: " << e.what() << "\nrun 'buoyplan --help' for usage\n";
    return kExitBadInput;
  } catch (const FileError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const api::InvalidInput& e) {
    print_input_errors(err, e, "");
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    err << "error: out of memory\n";
    return kExitOutOfMemory;
  } catch (const std::exception& e) {
    err << "error: internal: " << e.what() << "\n";
  } catch (...) {
    err << "error: internal: unknown exception\n";
  }
  return kExitInternalError;
}

}  // namespace buoyplan::service
