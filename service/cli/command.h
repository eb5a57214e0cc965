// What the commands of the command line share: their streams, a usage error, reading an
// input file with every problem printed, and writing a JSON answer.
#pragma once

#include <fstream>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/scenario_json.h"
#include "service/cli/input_file.h"
#include "service/exec/child_protocol.h"  // ExitCode

namespace buoyplan::service {

struct Io {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

// A command line that makes no sense: exit 2, with a pointer to --help.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool is_option(const std::string& arg);

// The statuses that exit 0 (solve, replan): a plan to fly was found.
bool plan_found(PlanStatus status);

// "error: [LABEL: ][POINTER: ]MESSAGE", one line per problem.
void print_input_errors(std::ostream& err, const api::InvalidInput& e, const std::string& label);

// Reads and parses one input file; on bad input prints every problem and returns nullopt.
template <class Parse>
auto load(const std::string& path, const std::string& label, const Io& io, Parse parse)
    -> std::optional<decltype(parse(api::Json()))> {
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
  Output(const std::string& path, std::ostream& standard);
  // Never throws on invalid UTF-8 (a string from a solver message): replaces it.
  void write(const api::Json& j);

 private:
  std::string path_;
  std::ostream& standard_;
  std::ofstream file_;
};

// The commands of cli.cpp's table (render: render_command.h; serve, worker: serve.h).
int solve_command(const std::vector<std::string>& args, const Io& io);
int check_command(const std::vector<std::string>& args, const Io& io);
// 0: the flight met every requirement; 3: it did not (short of data, out of the envelope,
// or past the battery); 2: bad arguments or files.
int simulate_command(const std::vector<std::string>& args, const Io& io);
// 0: a rest to fly was found; 3: none was (the plan says why); 2: bad arguments or files.
int replan_command(const std::vector<std::string>& args, const Io& io);
int hash_key_command(const std::vector<std::string>& args, const Io& io);

}  // namespace buoyplan::service
