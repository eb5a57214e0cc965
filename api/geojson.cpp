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

Json plan_summary(const PlanView& view) {
  return {{"status", view.status},
          {"energy_J", number_or_null(view.energy_J)},
          {"duration_s", number_or_null(view.duration_s)}};
}

// Points with a null coordinate cannot be placed and are left out.
Json leg_feature(const GeoFrame& frame, const PlanView& view, std::size_t leg) {
  Json coordinates = Json::array();
  for (const PlanPoint& p : view.legs[leg].points)
    if (std::isfinite(p.x) && std::isfinite(p.y)) coordinates.push_back(lon_lat(frame, p.x, p.y));
  Json properties = plan_summary(view);
  properties["kind"] = view.legs[leg].kind;
  properties["leg"] = leg;
  properties["laps"] = view.legs[leg].laps;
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
  Json properties = plan_summary(view);
  properties["origin"] = origin_to_json(*view.origin);
  return Json{{"type", "FeatureCollection"},
              {"features", std::move(features)},
              {"properties", std::move(properties)}}
      .dump();
}

}  // namespace buoyplan::api
