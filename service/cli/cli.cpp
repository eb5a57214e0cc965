#include "service/cli/cli.h"

#include <iostream>
#include <new>

#include "service/app/serve.h"
#include "service/cli/command.h"
#include "service/cli/render_command.h"
#include "service/exec/evaluate_child.h"

namespace buoyplan::service {
namespace {

using Args = std::vector<std::string>;

// The commands' lines of `buoyplan --help` (render's lists the registry's formats:
// render_usage).
constexpr const char* kSolveUsage = R"(  buoyplan solve SCENARIO.json [-o PLAN.json] [--progress]
      Plans the flight; prints the plan (JSON) to stdout, or writes it to PLAN.json.
      --progress writes one JSON line per solver progress report to stderr.
)";
constexpr const char* kCheckUsage = R"(  buoyplan check SCENARIO.json PLAN.json
      Re-evaluates the plan's trajectory and schedule against the scenario; prints the
      evaluation (energy, bits, violations) as JSON, and its risk as flown when the
      scenario has wind.uncertainty (solver.risk's samples and seed).
)";
constexpr const char* kSimulateUsage =
    R"(  buoyplan simulate SCENARIO.json PLAN.json [--wind E,N | --seed S] [--format json|svg]
      Flies the plan's track once in the planned wind, in a constant wind E,N (m/s), or in
      one draw of the scenario's wind.uncertainty by seed S; prints the flight (trajectory,
      bits per buoy, energy, duration, breaches) as JSON, or as an SVG of the flown track
      over the planned one. Exits 3 when the flight fails the plan's requirements.
  buoyplan simulate SCENARIO.json PLAN.json --episodes N [--policy open|online] [--seed S]
                    [--format json|svg]
      The closed loop: N episodes, each a draw of wind.uncertainty (seed S, default
      solver.risk.seed), flown open loop (the plan as it is) or online (re-planned once per
      lap from the wind measured over the lap before, lapping until every buoy's data is
      in); prints each episode and a summary (JSON), or their distributions (SVG).
)";
constexpr const char* kReplanUsage =
    R"(  buoyplan replan SCENARIO.json PLAN.json STATE.json [--format FORMAT]
      Re-plans the rest of a cyclical mission from the aircraft's state and the measured
      wind in STATE.json ({state, wind, deadline_ms}: the body of POST /v1/jobs/{id}/replan);
      prints the rest's plan document, or it in any format of render. The deadline counts
      from the command's start. Exits 3 when no rest could be planned.
)";
constexpr const char* kServeUsage = R"(  buoyplan serve [OPTIONS]
      The HTTP/JSON planning service; 'buoyplan serve --help' lists its options.
)";
constexpr const char* kWorkerUsage = R"(  buoyplan worker --store redis://HOST:PORT [--workers N]
      Solves jobs of a shared store's queue, with no HTTP (the options of serve).
)";
constexpr const char* kHashKeyUsage = R"(  buoyplan hash-key NAME submit|read|admin [--generate]
      Prints the --api-keys line of the key read from stdin; --generate makes a random
      key instead and prints it to stderr.
)";

// One command: its name, its lines of `buoyplan --help` (none: not listed), its handler.
struct Command {
  const char* name;
  std::string (*usage)();
  int (*run)(const Args& args, const Io& io);
  bool own_help = false;  // reads --help itself (serve, worker): never answered by the table
};

// In the order of `buoyplan --help`.
const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {kSolveCommand, [] { return std::string(kSolveUsage); }, solve_command},
      {"check", [] { return std::string(kCheckUsage); }, check_command},
      {"simulate", [] { return std::string(kSimulateUsage); }, simulate_command},
      {"replan", [] { return std::string(kReplanUsage); }, replan_command},
      {"render", render_usage,
       [](const Args& args, const Io& io) { return render_command(args, io.in, io.out, io.err); }},
      {"serve", [] { return std::string(kServeUsage); },
       [](const Args& args, const Io& io) { return run_serve(args, io.out, io.err); }, true},
      {"worker", [] { return std::string(kWorkerUsage); },
       [](const Args& args, const Io& io) { return run_worker(args, io.out, io.err); }, true},
      {"hash-key", [] { return std::string(kHashKeyUsage); }, hash_key_command},
      // The server's child for POST /v1/evaluate (evaluate_child.h).
      {kEvaluateRequestCommand, nullptr,
       [](const Args& args, const Io& io) {
         return evaluate_request_command(args, io.in, io.out);
       }},
  };
  return table;
}

constexpr const char* kUsageTail = R"(  buoyplan --help | --version

  A file name "-" reads standard input.

exit codes:
  0  a plan was found (optimal, feasible, time_limit) / the plan is feasible
  1  internal error
  2  bad input: errors go to stderr as "error: [FILE: ]JSON-POINTER: message"
  3  no plan was found / the plan is infeasible / the plan has nothing to fly (render,
     simulate) / the flight fails the plan's requirements (simulate)
  4  out of memory (an allocation failed)
)";

std::string usage() {
  std::string text = "usage:\n";
  for (const Command& command : commands())
    if (command.usage) text += command.usage();
  return text + kUsageTail;
}

const Command* find_command(const std::string& name) {
  for (const Command& command : commands())
    if (name == command.name) return &command;
  return nullptr;
}

bool wants_help(const Args& args) {
  for (const std::string& arg : args)
    if (arg == "--help" || arg == "-h") return true;
  return false;
}

int dispatch(const Args& args, const Io& io) {
  if (args.empty()) throw UsageError("no command given");
  const Command* command = find_command(args[0]);
  const Args rest(args.begin() + 1, args.end());
  if (command && command->own_help) return command->run(rest, io);
  if (args[0] == "help" || wants_help(args)) {
    io.out << usage();
    return kExitOk;
  }
  if (args[0] == "--version") {
    io.out << "buoyplan " << BUOYPLAN_VERSION << "\n";
    return kExitOk;
  }
  if (!command) throw UsageError("unknown command \"" + args[0] + "\"");
  return command->run(rest, io);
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
