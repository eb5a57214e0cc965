#include "api/geo.h"

#include <string>

namespace buoyplan::api {
namespace {

constexpr Presence kRequired = Presence::kRequired;
const NumberRange kLatitude{-90.0, 90.0, false};
const NumberRange kLongitude{-180.0, 180.0, false};

// Where a scenario may hold a position: every buoy's, and the mission's points.
std::vector<Pointer> position_pointers(const Json& scenario) {
  std::vector<Pointer> pointers;
  const Field root{&scenario, Pointer()};
  const Field buoys = member(root, "buoys");
  if (buoys.value && buoys.value->is_array())
    for (std::size_t i = 0; i < buoys.value->size(); ++i)
      pointers.push_back(buoys.at / i / "position");
  for (const char* key : {"start", "end", "center"}) pointers.push_back(Pointer("/mission") / key);
  const Json* uavs = scenario.contains(Pointer("/mission/uavs"))
                         ? &scenario.at(Pointer("/mission/uavs"))
                         : nullptr;
  if (uavs && uavs->is_array())
    for (std::size_t i = 0; i < uavs->size(); ++i)
      for (const char* key : {"start", "end"})
        pointers.push_back(Pointer("/mission/uavs") / i / key);
  return pointers;
}

// The value at `at` when it is an object: a position meant as {"lat", "lon"}. Anything
// else (absent, [x, y], or wrong) is the scenario reader's to check.
Json* geo_position(Json& document, const Pointer& at) {
  if (!document.contains(at)) return nullptr;
  Json& value = document.at(at);
  return value.is_object() ? &value : nullptr;
}

void localize(JsonReader& r, const std::optional<GeoFrame>& frame, bool origin_failed,
              Json& position, const Pointer& at) {
  const std::optional<LatLon> p = read_lat_lon(r, Field{&position, at}, kRequired);
  // A bad origin is reported once, at /origin, not again at every position.
  if (!frame && !origin_failed)
    r.fail(at, "is given as {lat, lon}: the scenario needs \"origin\": {\"lat\", \"lon\"}");
  const Vec2 q = p && frame ? frame->to_local(*p) : Vec2::Zero();
  position = Json::array({q.x(), q.y()});
}

}  // namespace

GeoFrame::GeoFrame(const GeoOrigin& origin)
    : origin_(origin), projection_(origin.lat, origin.lon, 0.0) {}

Vec2 GeoFrame::to_local(const LatLon& p) const {
  double x = 0, y = 0, z = 0;
  projection_.Forward(p.lat, p.lon, 0.0, x, y, z);
  return Vec2(x, y);
}

LatLon GeoFrame::to_geo(const Vec2& q) const {
  // Fixed point on the height below the tangent plane: z changes by ~(|q|/R)^2 per step,
  // so three steps leave a sub-millimetre error at 100 km from the origin.
  double z = 0, lat = 0, lon = 0, h = 0, x = 0, y = 0;
  for (int step = 0; step < 3; ++step) {
    projection_.Reverse(q.x(), q.y(), z, lat, lon, h);
    projection_.Forward(lat, lon, 0.0, x, y, z);
  }
  projection_.Reverse(q.x(), q.y(), z, lat, lon, h);
  return {lat, lon};
}

std::optional<LatLon> read_lat_lon(JsonReader& r, const Field& f, Presence presence) {
  if (!r.object(f, {"lat", "lon"}, presence)) return std::nullopt;
  const auto lat = r.number(member(f, "lat"), kLatitude, kRequired);
  const auto lon = r.number(member(f, "lon"), kLongitude, kRequired);
  if (!lat || !lon) return std::nullopt;
  return LatLon{*lat, *lon};
}

std::optional<GeoOrigin> parse_origin(const Json& document) {
  JsonReader r;
  const std::optional<GeoOrigin> origin =
      read_lat_lon(r, member(Field{&document, Pointer()}, "origin"));
  r.throw_if_failed();
  return origin;
}

Json with_local_positions(JsonReader& r, const Json& scenario) {
  Json local = scenario;
  const std::optional<GeoOrigin> origin =
      read_lat_lon(r, member(Field{&scenario, Pointer()}, "origin"));
  const bool origin_failed = r.failed_under("/origin");
  std::optional<GeoFrame> frame;
  if (origin) frame.emplace(*origin);
  for (const Pointer& at : position_pointers(scenario))
    if (Json* position = geo_position(local, at)) localize(r, frame, origin_failed, *position, at);
  return local;
}

Json origin_to_json(const GeoOrigin& origin) { return {{"lat", origin.lat}, {"lon", origin.lon}}; }

}  // namespace buoyplan::api
