#include "solver/internal/flight_layout.h"

namespace buoyplan::internal {

std::vector<int> buoys_with_data(const std::vector<Buoy>& buoys) {
  std::vector<int> with_data;
  for (std::size_t k = 0; k < buoys.size(); ++k)
    if (buoys[k].data_bits > 0) with_data.push_back(static_cast<int>(k));
  return with_data;
}

void point_bounds(const PointIndex& at, const FlightSetup& setup, double* xl, double* xu) {
  const Parameters& p = setup.params;
  const int slots = setup.slots();
  auto set = [&](int i, double lo, double hi) { xl[i] = lo, xu[i] = hi; };
  auto fix2 = [&](int i, const Vec2& x) { set(i, x.x(), x.x()), set(i + 1, x.y(), x.y()); };
  for (int n = 0; n <= slots; ++n) {
    set(at.q(n), -kInf, kInf), set(at.q(n) + 1, -kInf, kInf);
    set(at.v(n), -p.v_max, p.v_max), set(at.v(n) + 1, -p.v_max, p.v_max);
  }
  for (int n = 0; n < slots; ++n)
    set(at.a(n), -p.a_max, p.a_max), set(at.a(n) + 1, -p.a_max, p.a_max);
  const Boundary& b = setup.boundary;
  if (b.start) fix2(at.q(0), *b.start);
  if (b.end) fix2(at.q(slots), *b.end);
  if (b.start_velocity) fix2(at.v(0), *b.start_velocity);
  if (b.end_velocity) fix2(at.v(slots), *b.end_velocity);
}

Trajectory trajectory_in(const std::vector<double>& x, const PointIndex& at, int slots,
                         double slot_s) {
  Trajectory t;
  t.slot_s = slot_s;
  for (int n = 0; n <= slots; ++n) {
    t.q.emplace_back(x[at.q(n)], x[at.q(n) + 1]);
    t.v.emplace_back(x[at.v(n)], x[at.v(n) + 1]);
  }
  for (int n = 0; n < slots; ++n) t.a.emplace_back(x[at.a(n)], x[at.a(n) + 1]);
  return t;
}

ClosureRows::ClosureRows(const Boundary& boundary, int first_row, int last_point)
    : closes_(boundary.closed),
      ties_(boundary.ties_velocities()),
      first_(first_row),
      last_(last_point) {}

void ClosureRows::scaling(double* c) const {
  for (int i = 0; i < 2; ++i) {
    if (closes_) c[position_row() + i] = 1 / FlightSetup::kPosition;
    if (ties_) c[velocity_row() + i] = 1 / FlightSetup::kSpeed;
  }
}

void ClosureRows::values(const double* x, const PointIndex& at, double* g) const {
  for (int i = 0; i < 2; ++i) {
    if (closes_) g[position_row() + i] = x[at.q(last_) + i] - x[at.q(0) + i];
    if (ties_) g[velocity_row() + i] = x[at.v(last_) + i] - x[at.v(0) + i];
  }
}

void ClosureRows::jacobian(const PointIndex& at, TripletSink& jac) const {
  for (int i = 0; i < 2; ++i) {
    const int rq = position_row() + i, rv = velocity_row() + i;
    if (closes_) jac.add(rq, at.q(last_) + i, 1), jac.add(rq, at.q(0) + i, -1);
    if (ties_) jac.add(rv, at.v(last_) + i, 1), jac.add(rv, at.v(0) + i, -1);
  }
}

}  // namespace buoyplan::internal
