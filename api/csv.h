// A plan as CSV (RFC 4180: CRLF line ends, quoted fields where needed): a header, then one
// row per slot n = 0..N with t, x, y, vx, vy, speed, ax, ay, power_W and the TDMA seconds
// tau_<buoy id> of every buoy. A plan of several legs (plan_view.h) starts each row with the
// leg's index and kind; t starts from 0 in each leg, and a leg flown several times is there once.
// A plan with an origin ends each row with the point's lat and lon (degrees as GeoJSON's), and
// one with a start time then with time_utc, the point's clock time (RFC 3339, UTC, in ms; a
// leg flown several times, in its first flight).
// Numbers are the plan's own, in their shortest exact form; a null one is an empty field.
// No HTTP here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace buoyplan::api {

// Throws InvalidInput when the plan document has the wrong shape.
std::string render_csv(const nlohmann::json& plan);

}  // namespace buoyplan::api
