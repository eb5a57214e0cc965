// The layout of variables and rows the two trajectory optimisers share (FlightNlp, their
// base): where the points are in x, their bounds, the closure rows of a lap and reading a
// trajectory back from x.
#pragma once

#include <vector>

#include "solver/internal/flight_setup.h"
#include "solver/internal/sparse_nlp.h"

namespace buoyplan::internal {

// A bound beyond Ipopt's infinity (1e19): no bound.
inline constexpr double kInf = 2e19;

// Where a problem keeps point n's position and airspeed and slot n's acceleration in x
// (each the index of the x component; y follows it). x holds, per point, q, v and then the
// problem's own variables (per_point in all), then, per slot, a and its own (per_slot).
struct PointIndex {
  int per_point, per_slot, slots;

  int q(int n) const { return per_point * n; }
  int v(int n) const { return per_point * n + 2; }
  int a(int n) const { return per_point * (slots + 1) + per_slot * n; }
};

// The indices of the buoys that need data: only they get a data row.
std::vector<int> buoys_with_data(const std::vector<Buoy>& buoys);

// Bounds of the points and accelerations: q free, |v_x|, |v_y| <= V_max, |a_x|, |a_y| <=
// a_max, and the boundary's fixed points and velocities.
void point_bounds(const PointIndex& at, const FlightSetup& setup, double* xl, double* xu);

// The trajectory held by x: points 0..slots, slots accelerations, slot length slot_s.
Trajectory trajectory_in(const std::vector<double>& x, const PointIndex& at, int slots,
                         double slot_s);

// The rows after every other row of a problem: q[N+1] - q[0] = 0 for a closed lap (2 rows),
// then v[N+1] - v[0] = 0 when the boundary ties the end velocities (2 rows).
class ClosureRows {
 public:
  ClosureRows(const Boundary& boundary, int first_row, int last_point);

  int count() const { return (closes_ ? 2 : 0) + (ties_ ? 2 : 0); }
  void scaling(double* c) const;
  void values(const double* x, const PointIndex& at, double* g) const;
  void jacobian(const PointIndex& at, TripletSink& jac) const;

 private:
  int position_row() const { return first_; }
  int velocity_row() const { return first_ + (closes_ ? 2 : 0); }

  bool closes_, ties_;
  int first_, last_;
};

}  // namespace buoyplan::internal
