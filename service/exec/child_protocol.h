// The protocol between the service and the children it runs of its own binary, both sides
// in one place: the parent (worker_pool.cpp, evaluate_child.cpp) and the child (the CLI
// commands, child_side.h) read the same names from here.
//
// The solve child, `buoyplan solve - --progress`:
//   stdin   the canonical scenario (JSON), then end of file;
//   stdout  the plan document (JSON), once, at the end;
//   stderr  one progress line (progress_line) per report, anything else is the child's
//           last words (an error message);
//   exit    an ExitCode below.
// The evaluate child, `buoyplan evaluate-request LIMITS-JSON` (limits_json): the request
// body on stdin, {"evaluation": ...} or {"problem": ...} on stdout, exit 0.
//
// Stop rules: the parent stops a child for a StopReason (job.h). kCancel, kShutdown and
// kTimeLimit send kStopSignal; the child then returns its best plan so far with status
// "cancelled", or after kChildStopGraceS writes a cancelled plan without a trajectory and
// exits kExitInfeasible; the parent sends SIGKILL if it is still running kill_grace_s after
// the signal. kLeaseLost sends SIGKILL at once: another attempt owns the job.
#pragma once

#include <csignal>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "service/jobs/admission.h"
#include "service/jobs/job.h"

namespace buoyplan {
struct IterationSummary;
}

namespace buoyplan::service {

// The exit codes of every command of the binary, children included.
enum ExitCode : int {
  kExitOk = 0,             // a plan was found (optimal, feasible, time_limit); a plan checks out
  kExitInternalError = 1,  // a bug, or the machine ran out of something
  kExitBadInput = 2,       // bad command line, unreadable file, or invalid scenario / plan
  kExitInfeasible = 3,     // solve found no plan; check found the plan infeasible; render:
                           // the plan has nothing to fly
  kExitOutOfMemory = 4,    // an allocation failed (past the service's --job-memory-limit)
};

// The command names and the solve child's options, as the CLI's command table reads them.
inline constexpr const char* kSolveCommand = "solve";
inline constexpr const char* kEvaluateRequestCommand = "evaluate-request";
inline constexpr const char* kProgressOption = "--progress";
inline constexpr const char* kStandardInput = "-";  // a file name that reads stdin

// argv (argv[0] included) of the solve child and of the evaluate child.
std::vector<std::string> solve_child_argv();
std::vector<std::string> evaluate_child_argv(const AdmissionLimits& limits);

// AdmissionLimits as the evaluate child's argument, and back (throws nlohmann::json::exception):
// the child enforces exactly the server's limits.
nlohmann::json limits_json(const AdmissionLimits& limits);
AdmissionLimits limits_from_json(const nlohmann::json& limits);

// One progress line, without its '\n': {"best_energy_J","elapsed_s","iteration","phase"}.
std::string progress_line(const IterationSummary& progress);
// The line read back; nullopt for anything else (an error message, say).
std::optional<JobProgress> parse_progress_line(std::string_view line);

// Stop rules (above).
inline constexpr int kStopSignal = SIGTERM;
inline constexpr double kChildStopGraceS = 0.6;  // SIGTERM to a written plan, at most
inline constexpr double kChildHeartbeatS = 1.0;  // a silent phase repeats its last line
int stop_signal(StopReason why);                 // kStopSignal, or SIGKILL for kLeaseLost
const char* to_string(StopReason why);           // as logs name it: "cancel", "lease_lost"

}  // namespace buoyplan::service
