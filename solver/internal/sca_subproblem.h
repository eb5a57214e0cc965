// The subproblem of one SCA step around a local point (q_j, v_j), TDMA shares fixed.
//
// Flight time: the slot length h is a variable within [slot_lo, slot_hi], as in `nlp`, so one
// SCA run also chooses the duration (no outer search on T, each point a whole SCA run). The
// LP's tau enter as shares of the slot (tau = share x h). With h fixed (slot_lo = slot_hi)
// the subproblem is convex; with h free the dynamics and data rows are bilinear in h, so
// run_sca accepts a step only when it lowers the bound (and falls back to a fixed h).
//
// Scheduling: the paper and its cited SCA work alternate (block coordinate descent). Each
// SCA step first re-solves the TDMA LP on the current trajectory (max-min data ratio), then
// solves this subproblem with those tau fixed. With tau (and h) fixed, the data rows are
// concave in q, so the subproblem is convex and one Ipopt solve finds its global optimum; the
// current point stays feasible, so the upper bound below can only fall from step to step.
//
// Energy upper bound. Zeng & Zhang (2017) bound the aerodynamic power with a speed slack
// y[n] <= |v[n]| and drop the -(a.v)^2 term:
//   U[n] = A |v|^3 + C / y + C |a|^2 / (g^2 y),   y^2 <= |v_j|^2 + 2 v_j.(v - v_j), V* <= y,
// and let the kinetic terms telescope: sum_n m a.v_mid T = K[N+1] - K[0], K = m |v|^2 / 2.
// That ignores the paper's absolute value: braking would look free, and SCA plans brake
// hard (measured: 10.3 kJ bound, 16.4 kJ exact). So we add what |.| costs, using
// |P| = P + 2 max(0, -P) and, per slot, the exact identity m a.v_mid T = K[n+1] - K[n]:
//   minimise  sum_n (U[n] T + 2 r[n]) + K[N+1] - lin K[0]
//   r[n] >= 0,  r[n] >= -L(v[n]) T + K[n] - lin K[n+1]   (>= max(0, -P[n] T); P_aero >= L)
// where lin K is the tangent of K at v_j (K is convex, so -lin K >= -K) and L is a concave
// lower bound of the level-flight power A|v|^3 + C/|v| <= P_aero, tight in value and gradient
// at v_j (PowerTangent below; docs/model-notes.md, decision 3: the constant P_min there left
// SCA 1.4 % above nlp on the 600 Mbit chain flight, L 0.36 %). The braking rows
// only bind where the UAV brakes harder than drag alone would slow it; elsewhere r = 0 and
// the kinetic terms telescope as in the cited work. (A per-slot epigraph of |P| everywhere
// would add m/2 |v - v_j|^2 to every slot: a proximal term that made SCA crawl.)
// Every bound is tight or conservative: the objective >= the exact energy at every iterate.
// Rate lower bound (docs/model.md, "Problem (P)"):
// R >= B [log2(1 + g0/(H^2 + d_j^2)) - beta_j (|q-b|^2 - d_j^2)].
#pragma once

#include "solver/internal/flight_nlp.h"

namespace buoyplan::internal {

// The SCA objective at a trajectory, with y = |v| (the bound's tight value), no penalty.
double sca_energy_bound(const Parameters& p, const Trajectory& t);

class ScaSubproblem final : public FlightNlp {
 public:
  explicit ScaSubproblem(FlightSetup setup);

  double objective(const double* x) const override;
  void gradient(const double* x, double* g) const override;
  void jacobian(const double* x, TripletSink& jac) const override;
  void hessian(const double* x, double sigma, const double* lambda,
               TripletSink& hess) const override;

  double shortfall_of(const std::vector<double>& x) const { return x[e_index()]; }

 private:
  int y(int n) const { return q(n) + 4; }  // per point after q, v: the speed slack
  int r(int n) const { return a(n) + 2; }  // per slot after a: the braking excess
  // Each slot's own rows after its dynamics; per point, the speed slack's and V_max's rows.
  enum SlotRow {
    kAccelerationRow = 4,  // |a[n]|^2 <= a_max^2
    kBrakingRow = 5,       // r[n] + L(v[n]) T - K[n] + lin K[n+1] >= 0
    kRowsPerSlot = 6,
  };
  int slack_row(int n) const { return point_row(n); }          // y^2 <= lin |v|^2
  int max_speed_row(int n) const { return slack_row(n) + 1; }  // |v|^2 <= V_max^2

  void own_bounds(double* xl, double* xu, double* gl, double* gu) const override;
  void own_starting_point(double* x) const override;
  double starting_bits(int k) const override;
  void own_variable_scaling(double* s) const override;
  void own_constraint_scaling(double* c) const override;
  void own_constraints(const double* x, double* g) const override;

  double kinetic_tangent(int n, const Vec2& v) const;  // tangent of K at v_j[n]
  double power_tangent(int n, const Vec2& v) const;    // L(v[n]) <= A|v|^3 + C/|v|
  Vec2 power_tangent_gradient(int n, const Vec2& v) const;
  // The LP's share of slot n given to buoy k: tau is share x h, so it scales with the slot.
  double share(int n, int k) const { return s_.schedule.tau(n, k) / T_; }

  double T_;
  // Per slot, a concave lower bound of the level-flight power A|v|^3 + C/|v| at v[n], tight
  // (value and gradient) at v_j[n]: the tangent of the convex A s^3 + C/s at s_j = |v_j|,
  // offset + slope x sigma(v), with sigma(v) = u_j.v (<= |v|) where the slope is >= 0 and
  // sigma(v) = |v| where it is < 0 (slope x |v| is then concave).
  struct PowerTangent {
    double offset = 0, slope = 0;
    bool along_norm = false;
    Vec2 direction = Vec2::Zero();  // u_j = v_j / |v_j|
  };
  std::vector<PowerTangent> power_tangents_;
  std::vector<double> d2_ref_, beta_, r_ref_;  // per (n, k): d_j^2, beta_j, R(d_j^2) / B
};

}  // namespace buoyplan::internal
