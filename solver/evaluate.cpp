#include "solver/evaluate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace buoyplan {
namespace {

void raise(double& worst, double value) { worst = std::max(worst, value); }

// The data each buoy lacks, in bits and relative to its data (buoys needing none excluded).
void raise_throughput(const std::vector<Buoy>& buoys, const std::vector<double>& collected,
                      Violations& x) {
  for (std::size_t k = 0; k < buoys.size(); ++k) {
    const double shortfall = buoys[k].data_bits - collected[k];
    raise(x.throughput_bits, shortfall);
    if (buoys[k].data_bits > 0) raise(x.throughput_relative, shortfall / buoys[k].data_bits);
  }
}

bool all_finite(const std::vector<Vec2>& xs) {
  return std::all_of(xs.begin(), xs.end(), [](const Vec2& x) { return x.allFinite(); });
}

// Strictly, and every one finite: each slot lasts a positive, finite time.
bool increasing(const std::vector<double>& ts) {
  if (!std::all_of(ts.begin(), ts.end(), [](double x) { return std::isfinite(x); })) return false;
  return std::adjacent_find(ts.begin(), ts.end(), std::greater_equal<>()) == ts.end();
}

}  // namespace

std::string check_shapes(const Trajectory& t, const Schedule& s, std::size_t num_buoys) {
  const std::size_t slots = t.a.size();
  if (slots < 1) return "trajectory needs at least one slot";
  if (t.q.size() != slots + 1 || t.v.size() != slots + 1)
    return "trajectory needs one more point than slots (q, v: N+2 points; a: N+1 slots)";
  if (t.uniform() && !(std::isfinite(t.slot_s) && t.slot_s > 0))
    return "slot_s must be positive and finite";
  if (!t.uniform() && t.t.size() != slots + 1) return "trajectory needs one time per point";
  if (!t.uniform() && !increasing(t.t)) return "point times must increase, finite";
  if (static_cast<std::size_t>(s.tau.rows()) != slots ||
      static_cast<std::size_t>(s.tau.cols()) != num_buoys)
    return "schedule needs one row per slot and one column per buoy";
  if (!all_finite(t.q) || !all_finite(t.v) || !all_finite(t.a) || !s.tau.allFinite())
    return "trajectory and schedule must be finite numbers";
  return {};
}

Evaluation evaluate(const std::vector<Buoy>& buoys, const Vec2& wind, const Parameters& params,
                    const Boundary& boundary, const Trajectory& t, const Schedule& s,
                    const Tolerances& tolerances) {
  if (const std::string shape = check_shapes(t, s, buoys.size()); !shape.empty())
    throw std::invalid_argument(shape);

  const int slots = t.num_slots();
  const double v_min = min_airspeed(params, wind);
  Evaluation e;
  Violations& x = e.violations;
  e.duration_s = t.duration_s();
  e.collected_bits.assign(buoys.size(), 0.0);

  e.power_W.resize(slots);
  for (int n = 0; n < slots; ++n) {
    const double T = t.slot_length(n);
    e.power_W[n] = power(params, t.v[n], t.a[n], T);
    e.energy_J += e.power_W[n] * T;
    const Vec2 q_next = t.q[n] + (t.v[n] + wind) * T + 0.5 * t.a[n] * T * T;
    raise(x.position_dynamics_m, (t.q[n + 1] - q_next).norm());
    raise(x.velocity_dynamics_mps, (t.v[n + 1] - t.v[n] - t.a[n] * T).norm());
    raise(x.max_acceleration_mps2, t.a[n].norm() - params.a_max);
    // Summed here, not by tau.row(n): a row of a plan with no buoys is a null pointer offset.
    double shared_s = 0;
    for (std::size_t k = 0; k < buoys.size(); ++k) {
      raise(x.negative_tau_s, -s.tau(n, k));
      shared_s += s.tau(n, k);
      e.collected_bits[k] += s.tau(n, k) * rate(params, t.q[n], buoys[k].position);
    }
    raise(x.tdma_s, shared_s - T);
  }
  // Airspeed limits hold at every point, the last one included: the UAV still flies there.
  for (const Vec2& v : t.v) {
    raise(x.min_airspeed_mps, v_min - v.norm());
    raise(x.max_airspeed_mps, v.norm() - params.v_max);
  }
  raise_throughput(buoys, e.collected_bits, x);
  if (boundary.start) raise(x.boundary_m, (t.q.front() - *boundary.start).norm());
  if (boundary.end) raise(x.boundary_m, (t.q.back() - *boundary.end).norm());
  if (boundary.start_velocity)
    raise(x.boundary_mps, (t.v.front() - *boundary.start_velocity).norm());
  if (boundary.end_velocity) raise(x.boundary_mps, (t.v.back() - *boundary.end_velocity).norm());
  if (boundary.closed) raise(x.boundary_m, (t.q.back() - t.q.front()).norm());
  if (boundary.ties_velocities()) raise(x.boundary_mps, (t.v.back() - t.v.front()).norm());

  // |P| >= A v^3 + C / v + m a.v_mid, and the last term sums to the kinetic-energy change.
  const double kinetic_change =
      0.5 * params.mass_kg * (t.v.back().squaredNorm() - t.v.front().squaredNorm());
  e.lower_bound_J =
      min_level_flight_power(params, v_min, params.v_max) * e.duration_s + kinetic_change;
  e.feasible = worst_scaled_violation(x, tolerances) <= 1.0;
  return e;
}

Evaluation sum_of_parts(const std::vector<Buoy>& buoys, const std::vector<FlownPart>& parts,
                        const Tolerances& tolerances) {
  Evaluation total;
  total.collected_bits.assign(buoys.size(), 0.0);
  Violations& x = total.violations;
  for (const auto& [e, times] : parts) {
    total.energy_J += times * e.energy_J;
    total.duration_s += times * e.duration_s;
    total.lower_bound_J += times * e.lower_bound_J;
    for (std::size_t k = 0; k < buoys.size() && k < e.collected_bits.size(); ++k)
      total.collected_bits[k] += times * e.collected_bits[k];
    const Violations& v = e.violations;
    raise(x.position_dynamics_m, v.position_dynamics_m);
    raise(x.velocity_dynamics_mps, v.velocity_dynamics_mps);
    raise(x.min_airspeed_mps, v.min_airspeed_mps);
    raise(x.max_airspeed_mps, v.max_airspeed_mps);
    raise(x.max_acceleration_mps2, v.max_acceleration_mps2);
    raise(x.tdma_s, v.tdma_s);
    raise(x.negative_tau_s, v.negative_tau_s);
    raise(x.boundary_m, v.boundary_m);
    raise(x.boundary_mps, v.boundary_mps);
  }
  // A part's own data shortfall is against its share; the mission's is against the whole.
  raise_throughput(buoys, total.collected_bits, x);
  total.feasible = worst_scaled_violation(x, tolerances) <= 1.0;
  return total;
}

double worst_scaled_violation(const Violations& v, const Tolerances& tol) {
  const double scaled[] = {
      v.position_dynamics_m / tol.position_m,
      v.velocity_dynamics_mps / tol.velocity_mps,
      v.min_airspeed_mps / tol.velocity_mps,
      v.max_airspeed_mps / tol.velocity_mps,
      v.max_acceleration_mps2 / tol.acceleration_mps2,
      v.tdma_s / tol.time_s,
      v.negative_tau_s / tol.time_s,
      v.throughput_relative / tol.throughput_relative,
      v.boundary_m / tol.position_m,
      v.boundary_mps / tol.velocity_mps,
  };
  return *std::max_element(std::begin(scaled), std::end(scaled));
}

}  // namespace buoyplan
