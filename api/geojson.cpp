#include "api/geojson.h"

#include <cmath>
#include <optional>

#include "api/fleet_plan.h"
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

Json point(const GeoFrame& frame, const Vec2& q) {
  return {{"type", "Point"}, {"coordinates", lon_lat(frame, q.x(), q.y())}};
}

Json buoy_properties(const PlanBuoy& buoy) {
  return {{"kind", "buoy"},
          {"id", buoy.id},
          {"data_bits", number_or_null(buoy.data_bits)},
          {"collected_bits", number_or_null(buoy.collected_bits)}};
}

Json buoy_feature(const GeoFrame& frame, const PlanBuoy& buoy) {
  return feature(point(frame, buoy.position), buoy_properties(buoy));
}

// A fleet's buoy: which aircraft collects its data (null: none does).
Json fleet_buoy_feature(const GeoFrame& frame, const FleetView& fleet, const PlanBuoy& buoy) {
  Json properties = buoy_properties(buoy);
  const std::size_t uav = fleet.served_by(buoy.id);
  properties["uav"] = uav == std::string::npos ? Json(nullptr) : Json(fleet.aircraft[uav].uav);
  return feature(point(frame, buoy.position), std::move(properties));
}

Json aircraft_properties(const FleetFlight& a) {
  return {{"uav", a.uav},
          {"buoys", a.buoys},
          {"energy_J", number_or_null(a.energy_J)},
          {"battery_J", number_or_null(a.battery_J)},
          {"battery_used", number_or_null(a.energy_J / a.battery_J)},
          {"within_battery", a.within_battery},
          {"duration_s", number_or_null(a.duration_s)}};
}

// Its ground track, each leg's points once (a loiter's lap drawn once).
Json track_coordinates(const GeoFrame& frame, const PlanView& view) {
  Json coordinates = Json::array();
  for (const PlanLeg& leg : view.legs)
    for (const PlanPoint& p : leg.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) {
        Json position = lon_lat(frame, p.x, p.y);
        if (coordinates.empty() || coordinates.back() != position)
          coordinates.push_back(std::move(position));
      }
  return coordinates;
}

// One aircraft's whole flight as a LineString; an aircraft with nothing to fly (nothing to
// do, or a tour that failed without a trajectory) is the Point where it stays, with the
// reason (none when the plan does not say where that is: RFC 7946 has no empty geometry).
std::optional<Json> aircraft_feature(const GeoFrame& frame, const FleetFlight& a) {
  Json properties = aircraft_properties(a);
  Json coordinates = a.plan ? track_coordinates(frame, *a.plan) : Json::array();
  if (a.plan) properties["status"] = a.plan->status;
  if (coordinates.size() < 2) {  // a LineString has two positions at least
    if (!a.start) return std::nullopt;
    properties["kind"] = "idle";
    properties["message"] =
        a.plan ? "its " + a.plan->status + " tour has nothing to fly" : a.message;
    return feature(point(frame, *a.start), std::move(properties));
  }
  const PlanView& view = *a.plan;
  properties["kind"] = "flight";
  if (view.start_time) {
    const std::size_t last = view.legs.size() - 1;
    properties["start_time"] = rfc3339(*view.start_time);
    properties["end_time"] =
        rfc3339(later(*view.start_time, view.leg_start_s(last) + view.leg_flown_s(last)));
  }
  return feature({{"type", "LineString"}, {"coordinates", std::move(coordinates)}},
                 std::move(properties));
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

std::string render_fleet_geojson(const Json& plan) {
  const FleetView fleet = read_fleet_view(plan);
  const GeoFrame frame = plan_frame(fleet.totals, "geojson");
  Json features = Json::array();
  for (const FleetFlight& a : fleet.aircraft)
    if (std::optional<Json> f = aircraft_feature(frame, a)) features.push_back(std::move(*f));
  for (const PlanBuoy& buoy : fleet.totals.buoys)
    features.push_back(fleet_buoy_feature(frame, fleet, buoy));
  return Json{{"type", "FeatureCollection"}, {"features", std::move(features)}}.dump();
}

}  // namespace buoyplan::api
