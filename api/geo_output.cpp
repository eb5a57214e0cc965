#include "api/geo_output.h"

#include <cmath>
#include <vector>

namespace buoyplan::api {
namespace {

double round_degrees(double degrees) { return std::round(degrees * 1e7) / 1e7; }

}  // namespace

GeoFrame plan_frame(const PlanView& view, const std::string& format) {
  if (!view.origin)
    throw InvalidInput(
        std::vector<InputError>{{"/origin", format + " needs the scenario's origin {lat, lon}"}});
  return GeoFrame(*view.origin);
}

LatLon output_lat_lon(const GeoFrame& frame, const Vec2& q) {
  const LatLon p = frame.to_geo(q);
  return {round_degrees(p.lat), round_degrees(p.lon)};
}

}  // namespace buoyplan::api
