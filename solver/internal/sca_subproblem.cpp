#include "solver/internal/sca_subproblem.h"

#include <algorithm>
#include <cmath>

#include "solver/internal/jet.h"

namespace buoyplan::internal {
namespace {

using Jet5 = Jet2<5>;  // (vx, vy, y, ax, ay)

// U = A |v|^3 + C / y + C |a|^2 / (g^2 y): convex for y > 0.
template <class S>
S power_bound(const Parameters& p, const S& vx, const S& vy, const S& y, const S& ax, const S& ay) {
  using std::sqrt;
  const S v2 = vx * vx + vy * vy;
  return p.A * v2 * sqrt(v2) + p.C / y + p.C * (ax * ax + ay * ay) / (p.g * p.g * y);
}

Jet5 power_bound_jet(const Parameters& p, const double* v, double y, const double* a) {
  return power_bound(p, Jet5::variable(v[0], 0), Jet5::variable(v[1], 1), Jet5::variable(y, 2),
                     Jet5::variable(a[0], 3), Jet5::variable(a[1], 4));
}

double kinetic(const Parameters& p, const Vec2& v) { return 0.5 * p.mass_kg * v.squaredNorm(); }

// Level-flight power at airspeed s, A s^3 + C / s (convex in s), and its slope.
double level_power(const Parameters& p, double s) { return p.A * s * s * s + p.C / s; }
double level_power_slope(const Parameters& p, double s) { return 3 * p.A * s * s - p.C / (s * s); }

// The braking excess at the tight point: max(0, -P T - (K[n+1] - K[n])), P the level-flight
// power at v (a lower bound of the aerodynamic power, so the excess is an upper bound).
double braking(const Parameters& p, double slot, const Vec2& v, const Vec2& v_next) {
  return std::max(0.0, -level_power(p, v.norm()) * slot + kinetic(p, v) - kinetic(p, v_next));
}

}  // namespace

double sca_energy_bound(const Parameters& p, const Trajectory& t) {
  double sum = kinetic(p, t.v.back()) - kinetic(p, t.v.front());
  for (int n = 0; n < t.num_slots(); ++n) {
    const Vec2& v = t.v[n];
    sum += t.slot_s * power_bound(p, v.x(), v.y(), v.norm(), t.a[n].x(), t.a[n].y()) +
           2 * braking(p, t.slot_s, v, t.v[n + 1]);
  }
  return sum;
}

ScaSubproblem::ScaSubproblem(FlightSetup setup)
    : FlightNlp(std::move(setup), FlightShape{/*point_variables=*/5, /*slot_variables=*/3,
                                              /*slot_variables_per_buoy=*/0, kRowsPerSlot,
                                              kAccelerationRow, /*point_rows=*/2}),
      T_(s_.initial.slot_s) {
  const Parameters& p = s_.params;
  const double h2 = p.altitude_m * p.altitude_m, g0 = p.snr_ref_linear();
  d2_ref_.resize(S_ * K_), beta_.resize(S_ * K_), r_ref_.resize(S_ * K_);
  for (int n = 0; n < S_; ++n)
    for (int k = 0; k < K_; ++k) {
      const double d2 = (s_.initial.q[n] - s_.buoys[k].position).squaredNorm();
      d2_ref_[n * K_ + k] = d2;
      beta_[n * K_ + k] = g0 / (std::log(2.0) * (h2 + d2) * (h2 + d2 + g0));
      r_ref_[n * K_ + k] = rate_at_squared_distance(p, d2) / p.bandwidth_hz;
    }
  // A start below V* (a first path may be) gets the tangent at V*: still a lower bound.
  const double v_min = min_airspeed(p, s_.wind);
  power_tangents_.resize(S_);
  for (int n = 0; n < S_; ++n) {
    const Vec2& vj = s_.initial.v[n];
    PowerTangent& l = power_tangents_[n];
    const double speed = std::max(vj.norm(), v_min);
    l.slope = level_power_slope(p, speed);
    l.offset = level_power(p, speed) - l.slope * speed;
    l.along_norm = l.slope < 0;
    l.direction = vj.norm() > 0 ? Vec2(vj.normalized()) : Vec2::UnitX();
  }
}

double ScaSubproblem::kinetic_tangent(int n, const Vec2& v) const {
  const Vec2& vj = s_.initial.v[n];
  return 0.5 * s_.params.mass_kg * (vj.squaredNorm() + 2 * vj.dot(v - vj));
}

void ScaSubproblem::own_bounds(double* xl, double* xu, double* gl, double* gu) const {
  const Parameters& p = s_.params;
  const double v_min = min_airspeed(p, s_.wind);
  auto set = [&](int i, double lo, double hi) {
    xl[i] = lo;
    xu[i] = hi;
  };
  for (int n = 0; n < points(); ++n) set(y(n), v_min, p.v_max);
  for (int n = 0; n < S_; ++n) set(r(n), 0, kInf);
  for (int n = 0; n < S_; ++n) gu[row(n, kBrakingRow)] = kInf;
  for (int n = 0; n < points(); ++n) {
    gl[slack_row(n)] = -kInf;
    gl[max_speed_row(n)] = -kInf, gu[max_speed_row(n)] = p.v_max * p.v_max;
  }
}

double ScaSubproblem::starting_bits(int k) const {
  double bits = 0;
  for (int n = 0; n < S_; ++n)
    bits += share(n, k) * T_ * r_ref_[n * K_ + k] * s_.params.bandwidth_hz;
  return bits;
}

void ScaSubproblem::own_starting_point(double* x) const {
  const Trajectory& t = s_.initial;
  const double v_min = min_airspeed(s_.params, s_.wind);
  for (int n = 0; n < points(); ++n) x[y(n)] = std::clamp(t.v[n].norm(), v_min, s_.params.v_max);
  for (int n = 0; n < S_; ++n) x[r(n)] = braking(s_.params, T_, t.v[n], t.v[n + 1]);
}

void ScaSubproblem::own_variable_scaling(double* sc) const {
  for (int n = 0; n < points(); ++n) sc[y(n)] = 1 / FlightSetup::kSpeed;
  for (int n = 0; n < S_; ++n) sc[r(n)] = 1 / (FlightSetup::kPower * T_);
}

void ScaSubproblem::own_constraint_scaling(double* c) const {
  for (int n = 0; n < S_; ++n) c[row(n, kBrakingRow)] = 1 / (FlightSetup::kPower * T_);
  for (int n = 0; n < points(); ++n) c[slack_row(n)] = c[max_speed_row(n)] = 1e-3;
}

double ScaSubproblem::objective(const double* x) const {
  const Parameters& p = s_.params;
  const double h = x[h_index()];
  double sum = 0;
  for (int n = 0; n < S_; ++n)
    sum += h * power_bound(p, x[v(n)], x[v(n) + 1], x[y(n)], x[a(n)], x[a(n) + 1]) + 2 * x[r(n)];
  const Vec2 v0(x[v(0)], x[v(0) + 1]), vend(x[v(S_)], x[v(S_) + 1]);
  return sum + kinetic(p, vend) - kinetic_tangent(0, v0) + s_.penalty_J * x[e_index()];
}

void ScaSubproblem::gradient(const double* x, double* g) const {
  std::fill(g, g + num_variables(), 0.0);
  const double h = x[h_index()];
  for (int n = 0; n < S_; ++n) {
    const Jet5 f = power_bound_jet(s_.params, x + v(n), x[y(n)], x + a(n));
    g[v(n)] += h * f.g[0], g[v(n) + 1] += h * f.g[1], g[y(n)] += h * f.g[2];
    g[a(n)] += h * f.g[3], g[a(n) + 1] += h * f.g[4];
    g[h_index()] += f.v;
    g[r(n)] = 2;
  }
  const double m = s_.params.mass_kg;
  const Vec2& vj = s_.initial.v.front();
  g[v(0)] -= m * vj.x(), g[v(0) + 1] -= m * vj.y();
  g[v(S_)] += m * x[v(S_)], g[v(S_) + 1] += m * x[v(S_) + 1];
  g[e_index()] = s_.penalty_J;
}

void ScaSubproblem::own_constraints(const double* x, double* g) const {
  const Parameters& p = s_.params;
  const double h = x[h_index()];
  for (int n = 0; n < S_; ++n) {
    const Vec2 vn(x[v(n)], x[v(n) + 1]), vnext(x[v(n + 1)], x[v(n + 1) + 1]);
    g[row(n, kBrakingRow)] =
        x[r(n)] + power_tangent(n, vn) * h - kinetic(p, vn) + kinetic_tangent(n + 1, vnext);
  }
  for (int n = 0; n < points(); ++n) {
    const Vec2 vn(x[v(n)], x[v(n) + 1]), vj = s_.initial.v[n];
    g[slack_row(n)] = x[y(n)] * x[y(n)] - vj.squaredNorm() - 2 * vj.dot(vn - vj);
    g[max_speed_row(n)] = vn.squaredNorm();
  }
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    double ratio = 0;
    for (int n = 0; n < S_; ++n) {
      const int i = n * K_ + k;
      const double d2 = (Vec2(x[q(n)], x[q(n) + 1]) - s_.buoys[k].position).squaredNorm();
      ratio += share(n, k) * (r_ref_[i] - beta_[i] * (d2 - d2_ref_[i]));
    }
    g[data_row(j)] = h * ratio * p.bandwidth_hz / s_.buoys[k].data_bits + x[e_index()];
  }
}

void ScaSubproblem::jacobian(const double* x, TripletSink& jac) const {
  const double m = s_.params.mass_kg;
  const double h = x[h_index()];
  const int hi = h_index();
  for (int n = 0; n < S_; ++n) {
    dynamics_jacobian(x, n, jac);
    acceleration_jacobian(x, n, jac);
    const int rb = row(n, kBrakingRow);
    const Vec2& vj_next = s_.initial.v[n + 1];
    const Vec2 vn(x[v(n)], x[v(n) + 1]);
    const Vec2 dl = h * power_tangent_gradient(n, vn);
    jac.add(rb, r(n), 1), jac.add(rb, hi, power_tangent(n, vn));
    jac.add(rb, v(n), dl.x() - m * vn.x()), jac.add(rb, v(n) + 1, dl.y() - m * vn.y());
    jac.add(rb, v(n + 1), m * vj_next.x()), jac.add(rb, v(n + 1) + 1, m * vj_next.y());
  }
  for (int n = 0; n < points(); ++n) {
    const Vec2& vj = s_.initial.v[n];
    jac.add(slack_row(n), y(n), 2 * x[y(n)]);
    jac.add(slack_row(n), v(n), -2 * vj.x()), jac.add(slack_row(n), v(n) + 1, -2 * vj.y());
    jac.add(max_speed_row(n), v(n), 2 * x[v(n)]);
    jac.add(max_speed_row(n), v(n) + 1, 2 * x[v(n) + 1]);
  }
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    const double scale = s_.params.bandwidth_hz / s_.buoys[k].data_bits;
    const Vec2& b = s_.buoys[k].position;
    double ratio = 0;
    for (int n = 0; n < S_; ++n) {
      const int i = n * K_ + k;
      const Vec2 d = Vec2(x[q(n)], x[q(n) + 1]) - b;
      ratio += share(n, k) * (r_ref_[i] - beta_[i] * (d.squaredNorm() - d2_ref_[i]));
      const double c = -2 * scale * h * share(n, k) * beta_[i];
      jac.add(data_row(j), q(n), c * d.x());
      jac.add(data_row(j), q(n) + 1, c * d.y());
    }
    jac.add(data_row(j), hi, scale * ratio);
    jac.add(data_row(j), e_index(), 1);
  }
  closure_jacobian(jac);
}

void ScaSubproblem::hessian(const double* x, double sigma, const double* lambda,
                            TripletSink& hess) const {
  const double m = s_.params.mass_kg;
  const double h = x[h_index()];
  const int hi = h_index();
  double hh = 0;  // the (h, h) entry gathers the position rows of every slot
  for (int n = 0; n < S_; ++n) {
    const Jet5 f = power_bound_jet(s_.params, x + v(n), x[y(n)], x + a(n));
    const int vars[5] = {v(n), v(n) + 1, y(n), a(n), a(n) + 1};
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col <= row; ++col)
        hess.add(vars[row], vars[col], sigma * h * f.h(row, col));
      hess.add(hi, vars[row], sigma * f.g[row]);
    }
    dynamics_hessian(x, n, lambda, hess, hh);
    const double lb = lambda[row(n, kBrakingRow)];
    const Vec2 vn(x[v(n)], x[v(n) + 1]);
    const Vec2 dl = lb * power_tangent_gradient(n, vn);  // the row's h L(v[n])
    hess.add(hi, v(n), dl.x()), hess.add(hi, v(n) + 1, dl.y());
    for (int i = 0; i < 2; ++i) {
      hess.add(a(n) + i, a(n) + i, 2 * lambda[row(n, kAccelerationRow)]);
      hess.add(v(n) + i, v(n) + i, -m * lb);  // -K(v[n])
    }
    if (power_tangents_[n].along_norm) {  // slope x |v|: slope (I - u u^T) / |v|
      const double c = lb * h * power_tangents_[n].slope / vn.norm();
      const Vec2 u = vn.normalized();
      hess.add(v(n), v(n), c * (1 - u.x() * u.x()));
      hess.add(v(n) + 1, v(n), -c * u.x() * u.y());
      hess.add(v(n) + 1, v(n) + 1, c * (1 - u.y() * u.y()));
    }
  }
  hess.add(hi, hi, hh);
  hess.add(v(S_), v(S_), sigma * m), hess.add(v(S_) + 1, v(S_) + 1, sigma * m);
  for (int n = 0; n < points(); ++n) {
    hess.add(y(n), y(n), 2 * lambda[slack_row(n)]);
    const double l = lambda[max_speed_row(n)];
    hess.add(v(n), v(n), 2 * l), hess.add(v(n) + 1, v(n) + 1, 2 * l);
  }
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    const double scale = lambda[data_row(j)] * s_.params.bandwidth_hz / s_.buoys[k].data_bits;
    const Vec2& b = s_.buoys[k].position;
    for (int n = 0; n < S_; ++n) {
      const double c = -2 * scale * share(n, k) * beta_[n * K_ + k];
      hess.add(q(n), q(n), c * h), hess.add(q(n) + 1, q(n) + 1, c * h);
      hess.add(hi, q(n), c * (x[q(n)] - b.x())), hess.add(hi, q(n) + 1, c * (x[q(n) + 1] - b.y()));
    }
  }
}

double ScaSubproblem::power_tangent(int n, const Vec2& v) const {
  const PowerTangent& l = power_tangents_[n];
  return l.offset + l.slope * (l.along_norm ? v.norm() : l.direction.dot(v));
}

Vec2 ScaSubproblem::power_tangent_gradient(int n, const Vec2& v) const {
  const PowerTangent& l = power_tangents_[n];
  return l.slope * (l.along_norm ? Vec2(v.normalized()) : l.direction);
}

}  // namespace buoyplan::internal
