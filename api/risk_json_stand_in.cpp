// A stand-in for H1's risk_to_json (api/plan_json.cpp, issue 24 step 1), in the same form,
// so `check` and /v1/evaluate can report risk before it lands. Delete this file when
// merging it.
#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

nlohmann::json probability_json(const Probability& p) {
  return {{"value", number_or_null(p.value)},
          {"ci95", nlohmann::json::array({number_or_null(p.ci95_low), number_or_null(p.ci95_high)})}};
}

nlohmann::json spread_json(const Spread& s) {
  return {{"mean", number_or_null(s.mean)},
          {"p50", number_or_null(s.p50)},
          {"p95", number_or_null(s.p95)},
          {"max", number_or_null(s.max)}};
}

}  // namespace

nlohmann::json risk_to_json(const Risk& risk) {
  const nlohmann::json battery = risk.battery ? probability_json(*risk.battery) : nullptr;
  return {{"samples", risk.samples},
          {"seed", risk.seed},
          {"out_of_sample", risk.out_of_sample},
          {"probability",
           {{"any", probability_json(risk.any)},
            {"data_shortfall", probability_json(risk.data_shortfall)},
            {"envelope", probability_json(risk.envelope)},
            {"battery", battery}}},
          {"energy_J", spread_json(risk.energy_J)},
          {"duration_s", spread_json(risk.duration_s)},
          {"worst_buoy_fraction",
           {{"p5", number_or_null(risk.worst_fraction_p5)},
            {"min", number_or_null(risk.worst_fraction_min)}}}};
}

}  // namespace buoyplan::api
