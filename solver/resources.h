// What a scenario will ask of the machine, estimated from the parsed scenario before any
// solve, from its data and its geometry. The service checks its limits against this
// (service/jobs/admission.cpp); each mission type estimates its own (estimate_resources, solve.h).
#pragma once

#include <optional>

#include "solver/plan.h"

namespace buoyplan {

struct ResourceEstimate {
  int buoys = 0;
  // The longest grid one optimisation runs over, in slots of params.slot_s, and the field
  // that drives it: {"mission", "duration_s"} when the duration is given, else {"buoys"}.
  double slots = 0;
  FieldPath slots_field;
  double flight_s = 0;      // the flight those slots cover
  double data_bits = 0;     // every buoy's data
  double best_rate = 0;     // bit/s straight above a buoy: no flight collects faster
  double data_s = 0;        // data_bits / best_rate: the least time that collects it all
  double distance_m = 0;    // the longest way one optimisation flies: line, lap, leg
  double memory_bytes = 0;  // a rough peak of that optimisation (Ipopt and MUMPS)
};

// The estimate for a flight of at least max(data_s, distance / top ground speed) seconds
// (or exactly duration_s when given): what the mission types share.
ResourceEstimate flight_estimate(const Scenario& scenario, double distance_m,
                                 std::optional<double> duration_s = std::nullopt);

// Length of the circle about center through the farthest buoy: a lap that reaches every
// buoy is about this long.
double reaching_lap_m(const std::vector<Buoy>& buoys, const Vec2& center);

}  // namespace buoyplan
