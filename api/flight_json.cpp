#include "api/flight_json.h"

#include "api/plan_json.h"

namespace buoyplan::api {
namespace {

using Json = nlohmann::json;

Json buoys_collected_json(const FlightResult& flight, const std::vector<Buoy>& buoys) {
  Json out = Json::array();
  for (std::size_t k = 0; k < buoys.size(); ++k) {
    const double got = k < flight.collected_bits.size() ? flight.collected_bits[k] : 0.0;
    out.push_back({{"id", buoys[k].id},
                   {"data_bits", number_or_null(buoys[k].data_bits)},
                   {"collected_bits", number_or_null(got)},
                   {"fraction", buoys[k].data_bits > 0 ? number_or_null(got / buoys[k].data_bits)
                                                       : Json(nullptr)}});
  }
  return out;
}

Json breaches_json(const std::vector<Breach>& breaches) {
  Json out = Json::array();
  for (const Breach& b : breaches)
    out.push_back({{"kind", to_string(b.kind)},
                   {"steps", b.steps},
                   {"worst_excess", number_or_null(b.worst_excess)},
                   {"time_s", number_or_null(b.time_s)},
                   {"x", number_or_null(b.position.x())},
                   {"y", number_or_null(b.position.y())}});
  return out;
}

}  // namespace

Json flight_to_json(const FlightResult& flight, const FlightOutcome& outcome,
                    const std::vector<Buoy>& buoys, const Vec2& mean_wind,
                    const std::string& wind_source) {
  return {{"wind", {{"mean", vec2_json(mean_wind)}, {"source", wind_source}}},
          {"completed", flight.completed},
          {"energy_J", number_or_null(flight.energy_J)},
          {"duration_s", number_or_null(flight.duration_s)},
          {"buoys", buoys_collected_json(flight, buoys)},
          {"outcome",
           {{"data_shortfall", outcome.data_shortfall},
            {"envelope", outcome.envelope},
            {"battery", outcome.battery},
            {"worst_fraction", number_or_null(outcome.worst_fraction)}}},
          {"breaches", breaches_json(flight.breaches)},
          {"trajectory", trajectory_json(flight.trajectory)}};
}

Json episodes_to_json(Policy policy, std::uint64_t seed, const std::vector<Episode>& episodes,
                      const Risk& summary) {
  Json rows = Json::array();
  for (const Episode& e : episodes)
    rows.push_back({{"draw", e.draw},
                    {"mean_wind", vec2_json(e.mean_wind)},
                    {"replans", e.replans},
                    {"energy_J", number_or_null(e.outcome.energy_J)},
                    {"duration_s", number_or_null(e.outcome.duration_s)},
                    {"worst_fraction", number_or_null(e.outcome.worst_fraction)},
                    {"data_in", !e.outcome.data_shortfall},
                    {"envelope", e.outcome.envelope},
                    {"battery", e.outcome.battery},
                    {"breaches", breaches_json(e.breaches)}});
  Json out_summary = risk_to_json(summary);
  // The complement of a shortfall, its interval mirrored.
  const Probability& short_of = summary.data_shortfall;
  out_summary["data_in"] = {
      {"value", number_or_null(1 - short_of.value)},
      {"ci95", Json::array({number_or_null(1 - short_of.ci95_high),
                            number_or_null(1 - short_of.ci95_low)})}};
  return {{"policy", to_string(policy)},
          {"seed", seed},
          {"episodes", rows},
          {"summary", out_summary}};
}

}  // namespace buoyplan::api
