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

}  // namespace buoyplan::api
