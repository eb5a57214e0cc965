// What a request body must pass before the service accepts it: valid JSON, a valid scenario
// (api::parse_scenario, every bad field named), and this server's limits (buoys, slots,
// laps, time limit). No HTTP here, and no Eigen in this header: the HTTP layer includes it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace buoyplan {
struct Scenario;
}

namespace buoyplan::service {

struct AdmissionLimits {
  int max_buoys = 100;
  int max_slots = 20000;
  int max_laps = 50;
  double job_time_limit_s = 600;
  // The most seeded draws of a plan's risk (solver.risk.samples): each flies the whole plan
  // once, about 1 ms for a 6 Gbit 8-shape, more for longer plans.
  int max_risk_samples = 100000;
  // The solver's memory estimate of one optimisation (resources.h); 0: not checked.
  double max_memory_bytes = 0;
  // Every string and key of the scenario (buoy ids): checked before anything else, so
  // that no error message repeats an overlong one.
  std::size_t max_string_chars = 64;
  // Values and keys of a request body (--max-json-values); 0: json_values_limit's default.
  std::size_t max_json_values = 0;
};

// The most values and keys a body may hold: max_json_values, or by default more than any
// valid scenario of max_buoys buoys holds.
std::size_t json_values_limit(const AdmissionLimits& limits);

struct AdmittedScenario {
  std::string canonical;   // the scenario the worker gets: compact JSON, keys sorted
  std::uint64_t hash = 0;  // fingerprint(canonical)
  std::shared_ptr<const Scenario> scenario;  // as parsed, with this server's time limit
};

// Parses a request body. Throws ProblemError malformed-json (pointer "").
nlohmann::json parse_body(const std::string& text);

// parse_body, after a streaming pass that refuses, without building the document, a body
// holding more than json_values_limit values and keys or an array longer than any of a
// valid scenario (/buoys: max_buoys): 422 validation-failed at that pointer. Malformed text
// is still 400 malformed-json, whatever it holds.
nlohmann::json parse_scenario_body(const std::string& text, const AdmissionLimits& limits);

// One path: parse -> validate -> estimate the resources -> admit. Throws ProblemError
// validation-failed listing every problem, each at its JSON pointer (prefix is put in front
// of every pointer: "/scenario" for POST /v1/evaluate).
AdmittedScenario admit_scenario(const nlohmann::json& scenario, const AdmissionLimits& limits,
                                const std::string& prefix = "");

}  // namespace buoyplan::service
