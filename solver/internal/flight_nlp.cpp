#include "solver/internal/flight_nlp.h"

#include <algorithm>

namespace buoyplan::internal {
namespace {

enum DynamicsRow { kVelocityRow = 0, kPositionRow = 2 };

}  // namespace

FlightNlp::FlightNlp(FlightSetup setup, const FlightShape& shape)
    : PointIndex{shape.point_variables,
                 shape.slot_variables + shape.slot_variables_per_buoy * setup.num_buoys(),
                 setup.slots()},
      s_(std::move(setup)),
      S_(s_.slots()),
      K_(s_.num_buoys()),
      with_data_(buoys_with_data(s_.buoys)),
      slot_rows_(shape.slot_rows),
      acceleration_row_(shape.acceleration_row),
      point_rows_(shape.point_rows),
      closure_(s_.boundary, closure_row(), S_) {}

void FlightNlp::bounds(double* xl, double* xu, double* gl, double* gu) const {
  const Parameters& p = s_.params;
  point_bounds(*this, s_, xl, xu);
  xl[h_index()] = s_.slot_lo, xu[h_index()] = s_.slot_hi;
  xl[e_index()] = 0, xu[e_index()] = 1;
  for (int r = 0; r < num_constraints(); ++r) gl[r] = gu[r] = 0;
  for (int n = 0; n < S_; ++n)
    gl[row(n, acceleration_row_)] = -kInf, gu[row(n, acceleration_row_)] = p.a_max * p.a_max;
  for (std::size_t j = 0; j < with_data_.size(); ++j) gl[data_row(j)] = 1, gu[data_row(j)] = kInf;
  own_bounds(xl, xu, gl, gu);
}

void FlightNlp::starting_point(double* x) const {
  const Trajectory& t = s_.initial;
  for (int n = 0; n < points(); ++n) {
    x[q(n)] = t.q[n].x(), x[q(n) + 1] = t.q[n].y();
    x[v(n)] = t.v[n].x(), x[v(n) + 1] = t.v[n].y();
  }
  for (int n = 0; n < S_; ++n) x[a(n)] = t.a[n].x(), x[a(n) + 1] = t.a[n].y();
  x[h_index()] = t.slot_s;
  double min_ratio = 1;
  for (int k : with_data_)
    min_ratio = std::min(min_ratio, starting_bits(k) / s_.buoys[k].data_bits);
  x[e_index()] = std::clamp(1.0 - min_ratio, 0.0, 1.0);
  own_starting_point(x);
}

void FlightNlp::variable_scaling(double* sc) const {
  for (int n = 0; n < points(); ++n) {
    sc[q(n)] = sc[q(n) + 1] = 1 / FlightSetup::kPosition;
    sc[v(n)] = sc[v(n) + 1] = 1 / FlightSetup::kSpeed;
  }
  for (int n = 0; n < S_; ++n) sc[a(n)] = sc[a(n) + 1] = 1;
  sc[h_index()] = 1 / s_.initial.slot_s;
  sc[e_index()] = 1;
  own_variable_scaling(sc);
}

double FlightNlp::objective_scaling() const {
  return 1 / (FlightSetup::kPower * s_.initial.duration_s());
}

void FlightNlp::constraint_scaling(double* c) const {
  for (int n = 0; n < S_; ++n) {
    c[row(n, kVelocityRow)] = c[row(n, kVelocityRow) + 1] = 1 / FlightSetup::kSpeed;
    c[row(n, kPositionRow)] = c[row(n, kPositionRow) + 1] = 1 / FlightSetup::kPosition;
    c[row(n, acceleration_row_)] = 1 / (s_.params.a_max * s_.params.a_max);
  }
  for (std::size_t j = 0; j < with_data_.size(); ++j) c[data_row(j)] = 1;
  closure_.scaling(c);
  own_constraint_scaling(c);
}

void FlightNlp::constraints(const double* x, double* g) const {
  const double h = x[h_index()];
  const Vec2& w = s_.wind;
  for (int n = 0; n < S_; ++n) {
    const double* an = x + a(n);
    for (int i = 0; i < 2; ++i) {
      g[row(n, kVelocityRow) + i] = x[v(n + 1) + i] - x[v(n) + i] - an[i] * h;
      g[row(n, kPositionRow) + i] =
          x[q(n + 1) + i] - x[q(n) + i] - (x[v(n) + i] + w[i]) * h - 0.5 * an[i] * h * h;
    }
    g[row(n, acceleration_row_)] = an[0] * an[0] + an[1] * an[1];
  }
  closure_.values(x, *this, g);
  own_constraints(x, g);
}

Trajectory FlightNlp::trajectory_of(const std::vector<double>& x) const {
  return trajectory_in(x, *this, S_, x[h_index()]);
}

void FlightNlp::dynamics_jacobian(const double* x, int n, TripletSink& jac) const {
  const double h = x[h_index()];
  const double* an = x + a(n);
  for (int i = 0; i < 2; ++i) {
    const int rv = row(n, kVelocityRow) + i, rq = row(n, kPositionRow) + i;
    jac.add(rv, v(n + 1) + i, 1), jac.add(rv, v(n) + i, -1);
    jac.add(rv, a(n) + i, -h), jac.add(rv, h_index(), -an[i]);
    jac.add(rq, q(n + 1) + i, 1), jac.add(rq, q(n) + i, -1), jac.add(rq, v(n) + i, -h);
    jac.add(rq, a(n) + i, -0.5 * h * h);
    jac.add(rq, h_index(), -(x[v(n) + i] + s_.wind[i]) - an[i] * h);
  }
}

void FlightNlp::dynamics_hessian(const double* x, int n, const double* lambda, TripletSink& hess,
                                 double& hh) const {
  const double h = x[h_index()];
  const double* lv = lambda + row(n, kVelocityRow);
  const double* lq = lambda + row(n, kPositionRow);
  for (int i = 0; i < 2; ++i) {
    hess.add(h_index(), a(n) + i, -lv[i] - lq[i] * h);
    hess.add(h_index(), v(n) + i, -lq[i]);
    hh -= lq[i] * x[a(n) + i];
  }
}

void FlightNlp::acceleration_jacobian(const double* x, int n, TripletSink& jac) const {
  const int ra = row(n, acceleration_row_);
  jac.add(ra, a(n), 2 * x[a(n)]), jac.add(ra, a(n) + 1, 2 * x[a(n) + 1]);
}

}  // namespace buoyplan::internal
