#include "service/exec/child_protocol.h"

#include "api/plan_json.h"
#include "solver/options.h"

namespace buoyplan::service {

using Json = nlohmann::json;

std::vector<std::string> solve_child_argv() {
  return {"buoyplan", kSolveCommand, kStandardInput, kProgressOption};
}

std::vector<std::string> evaluate_child_argv(const AdmissionLimits& limits) {
  return {"buoyplan", kEvaluateRequestCommand, limits_json(limits).dump()};
}

Json limits_json(const AdmissionLimits& l) {
  return {{"max_buoys", l.max_buoys},
          {"max_slots", l.max_slots},
          {"max_laps", l.max_laps},
          {"max_risk_samples", l.max_risk_samples},
          {"job_time_limit_s", l.job_time_limit_s},
          {"max_memory_bytes", l.max_memory_bytes},
          {"max_string_chars", l.max_string_chars},
          {"max_json_values", l.max_json_values}};
}

AdmissionLimits limits_from_json(const Json& j) {
  AdmissionLimits l;
  l.max_buoys = j.at("max_buoys").get<int>();
  l.max_slots = j.at("max_slots").get<int>();
  l.max_laps = j.at("max_laps").get<int>();
  l.max_risk_samples = j.at("max_risk_samples").get<int>();
  l.job_time_limit_s = j.at("job_time_limit_s").get<double>();
  l.max_memory_bytes = j.at("max_memory_bytes").get<double>();
  l.max_string_chars = j.at("max_string_chars").get<std::size_t>();
  l.max_json_values = j.at("max_json_values").get<std::size_t>();
  return l;
}

// Never throws on invalid UTF-8 (a phase name is ours, but a line must not kill a solve).
std::string progress_line(const IterationSummary& progress) {
  return api::progress_to_json(progress).dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::optional<JobProgress> parse_progress_line(std::string_view line) {
  if (line.empty() || line.front() != '{') return std::nullopt;
  const Json j = Json::parse(line.begin(), line.end(), nullptr, false);
  if (!j.is_object() || !j.contains("phase") || !j["phase"].is_string()) return std::nullopt;
  JobProgress p;
  p.phase = j["phase"].get<std::string>();
  if (j.contains("iteration") && j["iteration"].is_number_integer())
    p.iteration = j["iteration"].get<int>();
  if (j.contains("best_energy_J") && j["best_energy_J"].is_number())
    p.best_energy_J = j["best_energy_J"].get<double>();
  if (j.contains("elapsed_s") && j["elapsed_s"].is_number())
    p.elapsed_s = j["elapsed_s"].get<double>();
  return p;
}

int stop_signal(StopReason why) { return why == StopReason::kLeaseLost ? SIGKILL : kStopSignal; }

const char* to_string(StopReason why) {
  switch (why) {
    case StopReason::kCancel: return "cancel";
    case StopReason::kShutdown: return "shutdown";
    case StopReason::kLeaseLost: return "lease_lost";
    case StopReason::kTimeLimit: return "time_limit";
    case StopReason::kNone: break;
  }
  return "none";
}

}  // namespace buoyplan::service
