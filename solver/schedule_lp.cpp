#include "solver/schedule_lp.h"

#include <cmath>
#include <optional>

#include "solver/golden_section.h"
#include "solver/internal/ipopt_run.h"

namespace buoyplan {
namespace {

using internal::SparseNlp;
using internal::TripletSink;

// Variables: tau(n, k) at n * K + k, then the ratio t. Minimise -t subject to
//   sum_k tau(n, k) <= T            (one row per slot)
//   sum_n tau(n, k) R_k[n] / Q_k >= t   (one row per buoy with data)
class ScheduleLp final : public SparseNlp {
 public:
  ScheduleLp(const std::vector<Buoy>& buoys, const Parameters& params,
             const std::vector<Vec2>& points, double slot)
      : slots_(static_cast<int>(points.size())), K_(static_cast<int>(buoys.size())), T_(slot) {
    for (int k = 0; k < K_; ++k)
      if (buoys[k].data_bits > 0) with_data_.push_back(k);
    // Normalised rates: R_k[n] / Q_k, in 1/s.
    rate_over_q_.resize(slots_ * K_);
    for (int n = 0; n < slots_; ++n)
      for (int k = 0; k < K_; ++k)
        rate_over_q_[n * K_ + k] =
            buoys[k].data_bits > 0 ? rate(params, points[n], buoys[k].position) / buoys[k].data_bits
                                   : 0.0;
  }

  int num_variables() const override { return slots_ * K_ + 1; }
  int num_constraints() const override { return slots_ + static_cast<int>(with_data_.size()); }
  int ratio_index() const { return slots_ * K_; }

  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    for (int i = 0; i < slots_ * K_; ++i) {
      xl[i] = 0.0;
      xu[i] = T_;
    }
    xl[ratio_index()] = 0.0;
    xu[ratio_index()] = kMaxRatio;
    for (int n = 0; n < slots_; ++n) {
      gl[n] = -kInf;
      gu[n] = T_;
    }
    for (std::size_t j = 0; j < with_data_.size(); ++j) {
      gl[slots_ + j] = 0.0;
      gu[slots_ + j] = kInf;
    }
  }
  void starting_point(double* x) const override {
    for (int i = 0; i < slots_ * K_; ++i) x[i] = T_ / (K_ + 1.0);
    x[ratio_index()] = 0.0;
  }
  void variable_scaling(double* s) const override {
    for (int i = 0; i < slots_ * K_; ++i) s[i] = 1.0 / T_;
    s[ratio_index()] = 1.0;
  }
  double objective_scaling() const override { return 1.0; }
  void constraint_scaling(double* c) const override {
    for (int n = 0; n < slots_; ++n) c[n] = 1.0 / T_;
    for (std::size_t j = 0; j < with_data_.size(); ++j) c[slots_ + j] = 1.0;
  }
  double objective(const double* x) const override { return -x[ratio_index()]; }
  void gradient(const double*, double* g) const override {
    for (int i = 0; i < num_variables(); ++i) g[i] = 0.0;
    g[ratio_index()] = -1.0;
  }
  void constraints(const double* x, double* g) const override {
    for (int n = 0; n < slots_; ++n) {
      g[n] = 0.0;
      for (int k = 0; k < K_; ++k) g[n] += x[n * K_ + k];
    }
    for (std::size_t j = 0; j < with_data_.size(); ++j) {
      const int k = with_data_[j];
      double sum = -x[ratio_index()];
      for (int n = 0; n < slots_; ++n) sum += x[n * K_ + k] * rate_over_q_[n * K_ + k];
      g[slots_ + j] = sum;
    }
  }
  void jacobian(const double*, TripletSink& jac) const override {
    for (int n = 0; n < slots_; ++n)
      for (int k = 0; k < K_; ++k) jac.add(n, n * K_ + k, 1.0);
    for (std::size_t j = 0; j < with_data_.size(); ++j) {
      const int k = with_data_[j];
      const int row = slots_ + static_cast<int>(j);
      for (int n = 0; n < slots_; ++n) jac.add(row, n * K_ + k, rate_over_q_[n * K_ + k]);
      jac.add(row, ratio_index(), -1.0);
    }
  }
  void hessian(const double*, double, const double*, TripletSink&) const override {}

 private:
  static constexpr double kInf = 2e19;
  static constexpr double kMaxRatio = 1e6;  // bounds t when no buoy needs data
  int slots_, K_;
  double T_;
  std::vector<int> with_data_;
  std::vector<double> rate_over_q_;
};

// The index of the one buoy that needs data, when exactly one does.
std::optional<int> only_buoy_with_data(const std::vector<Buoy>& buoys) {
  std::optional<int> only;
  for (int k = 0; k < static_cast<int>(buoys.size()); ++k) {
    if (!(buoys[k].data_bits > 0)) continue;
    if (only) return std::nullopt;
    only = k;
  }
  return only;
}

}  // namespace

ScheduleResult schedule_lp(const std::vector<Buoy>& buoys, const Parameters& params,
                           const std::vector<Vec2>& points, double slot_s,
                           Deadline deadline) {
  ScheduleResult result;
  const int slots = static_cast<int>(points.size());
  const int K = static_cast<int>(buoys.size());
  result.schedule.tau = Eigen::MatrixXd::Zero(slots, K);
  if (const std::optional<int> k = only_buoy_with_data(buoys)) {
    // The LP's optimum in closed form: every slot to the one buoy that needs data (the
    // pattern search rates hundreds of laps, and an Ipopt solve each dominated it).
    result.schedule.tau.col(*k).setConstant(slot_s);
    result.raw_status = "closed_form";
  } else {
    const ScheduleLp lp(buoys, params, points, slot_s);
    internal::IpoptSettings settings;
    settings.tol = 1e-9;
    settings.deadline = deadline;
    const internal::IpoptOutcome out = internal::run_ipopt(lp, settings);
    result.raw_status = out.raw_status;
    if (out.x.empty()) return result;
    // Clip Ipopt's interior-point round-off: tau >= 0 and each slot sums to <= T exactly.
    for (int n = 0; n < slots; ++n) {
      for (int k = 0; k < K; ++k) result.schedule.tau(n, k) = std::max(0.0, out.x[n * K + k]);
      const double used = result.schedule.tau.row(n).sum();
      if (used > slot_s) result.schedule.tau.row(n) *= slot_s / used;
    }
  }
  // The ratio reached, recomputed from the clipped schedule rather than taken from Ipopt.
  result.min_ratio = std::numeric_limits<double>::infinity();
  for (int k = 0; k < K; ++k) {
    if (buoys[k].data_bits <= 0) continue;
    double bits = 0;
    for (int n = 0; n < slots; ++n)
      bits += result.schedule.tau(n, k) * rate(params, points[n], buoys[k].position);
    result.min_ratio = std::min(result.min_ratio, bits / buoys[k].data_bits);
  }
  result.feasible = result.min_ratio >= 1.0 - 1e-9;
  return result;
}

ScheduleResult schedule_lp(const std::vector<Buoy>& buoys, const Parameters& params,
                           const Trajectory& trajectory, Deadline deadline) {
  const std::vector<Vec2> slot_points(trajectory.q.begin(), trajectory.q.end() - 1);
  return schedule_lp(buoys, params, slot_points, trajectory.slot_s, deadline);
}

namespace {

constexpr int kDualSteps = 45;  // golden steps per weight: the interval shrinks to 4e-10

// T sum_n max_k mu_k r[k][n]: the dual's objective at the weights mu.
double dual_objective(const std::vector<std::vector<double>>& r, const std::vector<double>& mu,
                      double slot_s) {
  double sum = 0;
  for (std::size_t n = 0; n < r.front().size(); ++n) {
    double most = 0;
    for (std::size_t k = 0; k < r.size(); ++k) most = std::max(most, mu[k] * r[k][n]);
    sum += most;
  }
  return slot_s * sum;
}

// The least dual objective over the weights mu[from..] that share what mu[0..from) leave,
// given those: the last weight takes the rest; each other one is a golden section (a partial
// minimum of a convex function is convex).
double least_dual(const std::vector<std::vector<double>>& r, std::vector<double>& mu,
                  std::size_t from, double slot_s) {
  double left = 1;
  for (std::size_t k = 0; k < from; ++k) left -= mu[k];
  if (from + 1 == r.size()) {
    mu[from] = std::max(0.0, left);
    return dual_objective(r, mu, slot_s);
  }
  const auto at = [&](double share) {
    mu[from] = share * left;
    return least_dual(r, mu, from + 1, slot_s);
  };
  const auto [a, b] = golden_section(at, 0.0, 1.0, kDualSteps);
  return at(0.5 * (a + b));
}

}  // namespace

double max_min_ratio(const std::vector<Buoy>& buoys, const Parameters& params,
                     const Trajectory& trajectory, Deadline deadline) {
  std::vector<std::vector<double>> r;  // R_k[n] / Q_k of each buoy that needs data
  for (const Buoy& b : buoys) {
    if (!(b.data_bits > 0)) continue;
    std::vector<double>& row = r.emplace_back();
    for (int n = 0; n < trajectory.num_slots(); ++n)
      row.push_back(rate(params, trajectory.q[n], b.position) / b.data_bits);
  }
  if (r.empty() || r.size() > kDualBuoys || trajectory.num_slots() == 0)
    return schedule_lp(buoys, params, trajectory, deadline).min_ratio;
  std::vector<double> mu(r.size(), 0.0);
  return least_dual(r, mu, 0, trajectory.slot_s);
}

}  // namespace buoyplan
