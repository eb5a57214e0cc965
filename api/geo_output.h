// What every map and mission format does with a plan's positions: find its geographic frame
// (the scenario's "origin", echoed by the plan) and write degrees to a fixed precision.
// No HTTP here.
#pragma once

#include <string>

#include "api/geo.h"
#include "api/plan_view.h"

namespace buoyplan::api {

// The frame of the plan's origin. Throws InvalidInput at "/origin" when it has none (its
// scenario gave positions in metres only): "<format> needs the scenario's origin".
GeoFrame plan_frame(const PlanView& view, const std::string& format);

// The point at local q, its degrees rounded to 1e-7 (about 1 cm: RFC 7946 11.2 asks for no
// more precision than is meaningful). Every format writes these same numbers.
LatLon output_lat_lon(const GeoFrame& frame, const Vec2& q);

}  // namespace buoyplan::api
