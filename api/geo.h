// Geographic input and output: latitude/longitude (WGS84, degrees) <-> the local frame of
// docs/model.md, "Units and frame" (x east, y north, metres) on the plane tangent to the
// ellipsoid at the scenario's "origin". The solver never sees an origin: it lives in this
// layer, and in the plan's echo. No HTTP here.
#pragma once

#include <optional>

#include <GeographicLib/LocalCartesian.hpp>
#include <nlohmann/json.hpp>

#include "api/scenario_json.h"
#include "solver/model.h"

namespace buoyplan::api {

struct LatLon {
  double lat = 0;  // degrees north, in [-90, 90]
  double lon = 0;  // degrees east, in [-180, 180]
};
// The point of the ellipsoid (height 0) where the local frame has its (0, 0).
using GeoOrigin = LatLon;

// GeographicLib::LocalCartesian at the origin, height 0. Only the horizontal map matters:
// the UAV's altitude (params.altitude_m) is above every buoy, whatever the frame.
class GeoFrame {
 public:
  explicit GeoFrame(const GeoOrigin& origin);

  const GeoOrigin& origin() const { return origin_; }
  // East and north of the origin, metres: the tangent-plane coordinates of p.
  Vec2 to_local(const LatLon& p) const;
  // The point of the ellipsoid that to_local maps to q (its exact inverse, not the point of
  // the tangent plane, which lies above the ellipsoid by about |q|^2 / 2R).
  LatLon to_geo(const Vec2& q) const;

 private:
  GeoOrigin origin_;
  GeographicLib::LocalCartesian projection_;
};

// {"lat", "lon"} at f, checked (each in range, no other keys); nullopt when absent or bad.
std::optional<LatLon> read_lat_lon(JsonReader& r, const Field& f,
                                   Presence presence = Presence::kOptional);

// The document's "origin" (a scenario's or a plan's echo of it); nullopt when it has none.
// Throws InvalidInput naming /origin, /origin/lat, ... when it is bad.
std::optional<GeoOrigin> parse_origin(const Json& document);

// A copy of the scenario in which every position given as {"lat", "lon"} (buoy positions,
// mission start, end and center) is [x, y] metres in the frame of its "origin". Errors are
// recorded in r at the position's pointer, e.g. /buoys/1/position: lat/lon without an
// origin; /buoys/1/position/lat: out of range. A bad position becomes [0, 0], so that the
// scenario reader, which reports only [x, y] problems, does not report it twice.
Json with_local_positions(JsonReader& r, const Json& scenario);

// {"lat": .., "lon": ..}, as a scenario gives it.
Json origin_to_json(const GeoOrigin& origin);

}  // namespace buoyplan::api
