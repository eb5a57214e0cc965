#include "solver/internal/nlp_problem.h"

#include <algorithm>
#include <cmath>

#include "solver/internal/jet.h"

namespace buoyplan::internal {
namespace {

using Jet5 = Jet2<5>;   // (vx, vy, ax, ay, T)
using Jet2d = Jet2<2>;  // (x, y)

Jet5 power_jet(const Parameters& p, const double* v, const double* a, double h) {
  return signed_power(p, Jet5::variable(v[0], 0), Jet5::variable(v[1], 1), Jet5::variable(a[0], 2),
                      Jet5::variable(a[1], 3), Jet5::variable(h, 4));
}

Jet2d rate_jet(const Parameters& p, const double* q, const Vec2& b) {
  const Jet2d dx = Jet2d::variable(q[0], 0) - b.x(), dy = Jet2d::variable(q[1], 1) - b.y();
  return rate_at_squared_distance(p, dx * dx + dy * dy);
}

}  // namespace

// The share term, kShareWeight kPower T sum_n sum_k (tau_k[n] / T)^2 (see the head of
// nlp_problem.h): with a fixed slot sum_k tau_k^2 / T^2 lies within [1/K, 1] in every slot, so
// the term can move the optimum's energy by at most kShareWeight times kPower times the
// duration, the energy's own scale. Measured (two buoys of 2 Gbit, 1500 s): 1e-6 still
// stalled (one Ipopt iteration of 23 s), 1e-5 did not (0.27 s); from 1e-9 to 1e-5 the energy
// of two buoys of 533 Mbit in 400 s, whose data rows bind, moved by 0.013 J of 40.17 kJ.
constexpr double kShareWeight = 1e-5;

NlpProblem::NlpProblem(FlightSetup setup)
    : FlightNlp(std::move(setup), FlightShape{/*point_variables=*/4, /*slot_variables=*/4,
                                              /*slot_variables_per_buoy=*/1, kRowsPerSlot,
                                              kAccelerationRow, /*point_rows=*/1}),
      share_weight_(fills_slots() ? kShareWeight * FlightSetup::kPower / s_.slot_hi : 0) {}

void NlpProblem::own_bounds(double* xl, double* xu, double* gl, double* gu) const {
  const Parameters& p = s_.params;
  auto set = [&](int i, double lo, double hi) {
    xl[i] = lo;
    xu[i] = hi;
  };
  for (int n = 0; n < S_; ++n) {
    set(s_plus(n), 0, kInf), set(s_minus(n), 0, kInf);
    for (int k = 0; k < K_; ++k) set(tau(n, k), 0, needs_data(k) ? s_.slot_hi : 0);
  }
  const double v_min = min_airspeed(p, s_.wind);
  for (int n = 0; n < S_; ++n) gl[row(n, kTdmaRow)] = fills_slots() ? 0 : -kInf;
  for (int n = 0; n < points(); ++n)
    gl[speed_row(n)] = v_min * v_min, gu[speed_row(n)] = p.v_max * p.v_max;
}

double NlpProblem::starting_bits(int k) const {
  double bits = 0;
  for (int n = 0; n < S_; ++n)
    bits += s_.schedule.tau(n, k) * rate(s_.params, s_.initial.q[n], s_.buoys[k].position);
  return bits;
}

void NlpProblem::own_starting_point(double* x) const {
  const Trajectory& t = s_.initial;
  for (int n = 0; n < S_; ++n) {
    const double p =
        signed_power(s_.params, t.v[n].x(), t.v[n].y(), t.a[n].x(), t.a[n].y(), t.slot_s);
    x[s_plus(n)] = std::max(p, 0.0);
    x[s_minus(n)] = std::max(-p, 0.0);
    for (int k = 0; k < K_; ++k) x[tau(n, k)] = needs_data(k) ? s_.schedule.tau(n, k) : 0;
  }
}

void NlpProblem::own_variable_scaling(double* sc) const {
  const double slot = s_.initial.slot_s;
  for (int n = 0; n < S_; ++n) {
    sc[s_plus(n)] = sc[s_minus(n)] = 1 / FlightSetup::kPower;
    for (int k = 0; k < K_; ++k) sc[tau(n, k)] = 1 / slot;
  }
}

void NlpProblem::own_constraint_scaling(double* c) const {
  const double slot = s_.initial.slot_s;
  for (int n = 0; n < S_; ++n) {
    c[row(n, kPowerRow)] = 1 / FlightSetup::kPower;
    c[row(n, kTdmaRow)] = 1 / slot;
  }
  for (int n = 0; n < points(); ++n) c[speed_row(n)] = 1e-3;
}

double NlpProblem::objective(const double* x) const {
  double sum = 0;
  double shares = 0;
  for (int n = 0; n < S_; ++n) {
    sum += x[s_plus(n)] + x[s_minus(n)];
    for (int k : with_data_) shares += x[tau(n, k)] * x[tau(n, k)];
  }
  return x[h_index()] * sum + s_.penalty_J * x[e_index()] + share_weight_ * shares;
}

void NlpProblem::gradient(const double* x, double* g) const {
  std::fill(g, g + num_variables(), 0.0);
  double sum = 0;
  for (int n = 0; n < S_; ++n) {
    g[s_plus(n)] = g[s_minus(n)] = x[h_index()];
    sum += x[s_plus(n)] + x[s_minus(n)];
    for (int k : with_data_) g[tau(n, k)] = 2 * share_weight_ * x[tau(n, k)];
  }
  g[h_index()] = sum;
  g[e_index()] = s_.penalty_J;
}

void NlpProblem::own_constraints(const double* x, double* g) const {
  const double h = x[h_index()];
  for (int n = 0; n < S_; ++n) {
    const double* an = x + a(n);
    g[row(n, kPowerRow)] = x[s_plus(n)] - x[s_minus(n)] -
                           signed_power(s_.params, x[v(n)], x[v(n) + 1], an[0], an[1], h);
    double used = -h;
    for (int k = 0; k < K_; ++k) used += x[tau(n, k)];
    g[row(n, kTdmaRow)] = used;
  }
  for (int n = 0; n < points(); ++n)
    g[speed_row(n)] = x[v(n)] * x[v(n)] + x[v(n) + 1] * x[v(n) + 1];
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    double bits = 0;
    for (int n = 0; n < S_; ++n)
      bits += x[tau(n, k)] * rate(s_.params, Vec2(x[q(n)], x[q(n) + 1]), s_.buoys[k].position);
    g[data_row(j)] = bits / s_.buoys[k].data_bits + x[e_index()];
  }
}

void NlpProblem::jacobian(const double* x, TripletSink& jac) const {
  const double h = x[h_index()];
  for (int n = 0; n < S_; ++n) {
    const double* an = x + a(n);
    dynamics_jacobian(x, n, jac);
    const Jet5 p = power_jet(s_.params, x + v(n), an, h);
    const int rp = row(n, kPowerRow);
    jac.add(rp, s_plus(n), 1), jac.add(rp, s_minus(n), -1);
    jac.add(rp, v(n), -p.g[0]), jac.add(rp, v(n) + 1, -p.g[1]);
    jac.add(rp, a(n), -p.g[2]), jac.add(rp, a(n) + 1, -p.g[3]), jac.add(rp, h_index(), -p.g[4]);
    const int rt = row(n, kTdmaRow);
    for (int k = 0; k < K_; ++k) jac.add(rt, tau(n, k), 1);
    jac.add(rt, h_index(), -1);
    acceleration_jacobian(x, n, jac);
  }
  for (int n = 0; n < points(); ++n)
    jac.add(speed_row(n), v(n), 2 * x[v(n)]), jac.add(speed_row(n), v(n) + 1, 2 * x[v(n) + 1]);
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    const double inv_q = 1 / s_.buoys[k].data_bits;
    for (int n = 0; n < S_; ++n) {
      const Jet2d r = rate_jet(s_.params, x + q(n), s_.buoys[k].position);
      jac.add(data_row(j), tau(n, k), r.v * inv_q);
      jac.add(data_row(j), q(n), x[tau(n, k)] * r.g[0] * inv_q);
      jac.add(data_row(j), q(n) + 1, x[tau(n, k)] * r.g[1] * inv_q);
    }
    jac.add(data_row(j), e_index(), 1);
  }
  closure_jacobian(jac);
}

void NlpProblem::hessian(const double* x, double sigma, const double* lambda,
                         TripletSink& hess) const {
  const double h = x[h_index()];
  const int hi = h_index();
  double hh = 0;  // the (T, T) entry gathers terms from every slot
  for (int n = 0; n < S_; ++n) {
    const double* an = x + a(n);
    const double l_power = lambda[row(n, kPowerRow)];
    const double l_acceleration = lambda[row(n, kAccelerationRow)];
    hess.add(hi, s_plus(n), sigma), hess.add(hi, s_minus(n), sigma);
    dynamics_hessian(x, n, lambda, hess, hh);
    const Jet5 p = power_jet(s_.params, x + v(n), an, h);
    const int vars[5] = {v(n), v(n) + 1, a(n), a(n) + 1, hi};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c <= r; ++c) hess.add(vars[r], vars[c], -l_power * p.h(r, c));
    for (int c = 0; c < 4; ++c) hess.add(hi, vars[c], -l_power * p.h(4, c));
    hh -= l_power * p.h(4, 4);
    hess.add(a(n), a(n), 2 * l_acceleration), hess.add(a(n) + 1, a(n) + 1, 2 * l_acceleration);
    for (int k : with_data_) hess.add(tau(n, k), tau(n, k), 2 * sigma * share_weight_);
  }
  hess.add(hi, hi, hh);
  for (int n = 0; n < points(); ++n) {
    const double ls = lambda[speed_row(n)];
    hess.add(v(n), v(n), 2 * ls), hess.add(v(n) + 1, v(n) + 1, 2 * ls);
  }
  for (std::size_t j = 0; j < with_data_.size(); ++j) {
    const int k = with_data_[j];
    const double scale = lambda[data_row(j)] / s_.buoys[k].data_bits;
    for (int n = 0; n < S_; ++n) {
      const Jet2d r = rate_jet(s_.params, x + q(n), s_.buoys[k].position);
      const double t = x[tau(n, k)];
      hess.add(q(n), q(n), scale * t * r.h(0, 0));
      hess.add(q(n) + 1, q(n), scale * t * r.h(1, 0));
      hess.add(q(n) + 1, q(n) + 1, scale * t * r.h(1, 1));
      hess.add(tau(n, k), q(n), scale * r.g[0]);
      hess.add(tau(n, k), q(n) + 1, scale * r.g[1]);
    }
  }
}

Schedule NlpProblem::schedule_of(const std::vector<double>& x) const {
  Schedule s;
  s.tau = Eigen::MatrixXd::Zero(S_, K_);
  for (int n = 0; n < S_; ++n)
    for (int k = 0; k < K_; ++k) s.tau(n, k) = x[tau(n, k)];
  return s;
}

}  // namespace buoyplan::internal
