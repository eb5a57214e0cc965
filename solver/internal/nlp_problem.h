// Problem (P) itself, exact and non-convex, for Ipopt: the `nlp` method.
//   min  sum_n T (s+[n] + s-[n]) + penalty * e
//   s.t. s+[n] - s-[n] = signed power P(v[n], a[n])      (|P| = s+ + s- at the optimum)
//        the dynamics, airspeed and acceleration limits, TDMA, and
//        sum_n tau_k[n] R_k(q[n]) / Q_k + e >= 1          (e: elastic data shortfall)
// The slot length T is a variable: bounds slot_lo < slot_hi let Ipopt choose the flight
// time (one extra variable, still one solve); equal bounds fix it.
#pragma once

#include "solver/internal/flight_setup.h"
#include "solver/internal/sparse_nlp.h"

namespace buoyplan::internal {

class NlpProblem final : public SparseNlp {
 public:
  explicit NlpProblem(FlightSetup setup);

  int num_variables() const override { return e_index() + 1; }
  int num_constraints() const override;
  void bounds(double* xl, double* xu, double* gl, double* gu) const override;
  void starting_point(double* x) const override;
  void variable_scaling(double* s) const override;
  double objective_scaling() const override;
  void constraint_scaling(double* c) const override;
  double objective(const double* x) const override;
  void gradient(const double* x, double* g) const override;
  void constraints(const double* x, double* g) const override;
  void jacobian(const double* x, TripletSink& jac) const override;
  void hessian(const double* x, double sigma, const double* lambda,
               TripletSink& hess) const override;

  Trajectory trajectory_of(const std::vector<double>& x) const;
  Schedule schedule_of(const std::vector<double>& x) const;

 private:
  int points() const { return S_ + 1; }
  int q(int n) const { return 4 * n; }
  int v(int n) const { return 4 * n + 2; }
  int slot_base(int n) const { return 4 * points() + n * (4 + K_); }
  int a(int n) const { return slot_base(n); }
  int s_plus(int n) const { return slot_base(n) + 2; }
  int s_minus(int n) const { return slot_base(n) + 3; }
  int tau(int n, int k) const { return slot_base(n) + 4 + k; }
  int h_index() const { return slot_base(S_); }
  int e_index() const { return h_index() + 1; }
  // Rows: 7 per slot (velocity 2, position 2, power, TDMA, acceleration), one airspeed row
  // per point, one data row per buoy with data, closure rows: q for a closed lap, v when the
  // boundary ties the end velocities.
  int speed_row(int n) const { return 7 * S_ + n; }
  int data_row(int j) const { return 7 * S_ + points() + j; }
  int closure_row() const { return data_row(static_cast<int>(with_data_.size())); }
  int closure_q_row() const { return closure_row(); }  // only for a closed lap
  int closure_v_row() const { return closure_row() + (s_.boundary.closed ? 2 : 0); }

  FlightSetup s_;
  int S_, K_;
  std::vector<int> with_data_;
};

}  // namespace buoyplan::internal
