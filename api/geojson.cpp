#include "api/geojson.h"

#include <cmath>

#include "api/geo_output.h"
#include "api/plan_json.h"
#include "api/plan_view.h"

namespace buoyplan::api {
namespace {

Json lon_lat(const GeoFrame& frame, double x, double y) {
  const LatLon p = output_lat_lon(frame, Vec2(x, y));
  return Json::array({p.lon, p.lat});
}

Json feature(Json geometry, Json properties) {
  return {{"type", "Feature"},
          {"geometry", std::move(geometry)},
          {"properties", std::move(properties)}};
}

// Points with a null coordinate cannot be placed and are left out. A leg's energy and
// duration are its own, all its laps together; one lap's are beside them.
Json leg_feature(const GeoFrame& frame, const PlanView& view, std::size_t leg) {
  const PlanLeg& l = view.legs[leg];
  Json coordinates = Json::array();
  for (const PlanPoint& p : l.points)
    if (std::isfinite(p.x) && std::isfinite(p.y)) coordinates.push_back(lon_lat(frame, p.x, p.y));
  Json properties = {{"status", view.status},
                     {"kind", l.kind},
                     {"leg", leg},
                     {"laps", l.laps},
                     {"energy_J", number_or_null(l.laps * l.energy_J)},
                     {"duration_s", number_or_null(l.laps * l.duration_s)},
                     {"lap_energy_J", number_or_null(l.energy_J)},
                     {"lap_duration_s", number_or_null(l.duration_s)}};
  if (view.start_time) {  // when the leg is flown, all its laps
    const UtcTime start = later(*view.start_time, view.leg_start_s(leg));
    properties["start_time"] = rfc3339(start);
    properties["end_time"] = rfc3339(later(start, view.leg_flown_s(leg)));
  }
  return feature({{"type", "LineString"}, {"coordinates", std::move(coordinates)}},
                 std::move(properties));
}

Json buoy_feature(const GeoFrame& frame, const PlanBuoy& buoy) {
  return feature(
      {{"type", "Point"}, {"coordinates", lon_lat(frame, buoy.position.x(), buoy.position.y())}},
      {{"kind", "buoy"},
       {"id", buoy.id},
       {"data_bits", number_or_null(buoy.data_bits)},
       {"collected_bits", number_or_null(buoy.collected_bits)}});
}

}  // namespace

std::string render_geojson(const Json& plan) {
  const PlanView view = read_plan_view(plan);
  const GeoFrame frame = plan_frame(view, "geojson");
  Json features = Json::array();
  for (std::size_t leg = 0; leg < view.legs.size(); ++leg)
    features.push_back(leg_feature(frame, view, leg));
  for (const PlanBuoy& buoy : view.buoys) features.push_back(buoy_feature(frame, buoy));
  // RFC 7946 gives a FeatureCollection no "properties": the plan's figures are its legs'.
  return Json{{"type", "FeatureCollection"}, {"features", std::move(features)}}.dump();
}

}  // namespace buoyplan::api
