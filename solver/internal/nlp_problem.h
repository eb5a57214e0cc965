// Problem (P) itself, exact and non-convex, for Ipopt: the `nlp` method.
//   min  sum_n T (s+[n] + s-[n]) + penalty * e  (+ the share term, below, with a fixed slot)
//   s.t. s+[n] - s-[n] = signed power P(v[n], a[n])      (|P| = s+ + s- at the optimum)
//        the dynamics, airspeed and acceleration limits, TDMA, and
//        sum_n tau_k[n] R_k(q[n]) / Q_k + e >= 1          (e: elastic data shortfall)
// The slot length T is a variable: bounds slot_lo < slot_hi let Ipopt choose the flight
// time (one extra variable, still one solve); equal bounds fix it.
//
// TDMA times cost no energy, so wherever no data row binds they are not determined: Ipopt's
// only curvature in them is the barrier's mu / tau^2, and as mu -> 0 its KKT matrix turns
// singular in each of them. So a buoy that needs no data gets no time, and with a fixed slot
// every slot's time goes to the buoys (the TDMA row an equality: idle time collects nothing,
// and the data rows are lower bounds), which fixes one buoy's tau at T. Measured (issue 21),
// one buoy, 4.5 Gbit in a fixed 1500 s, rows as inequalities: the tau drifted inside (0, T),
// and at mu = 1e-11 MUMPS delayed their pivots into the front of the dense data row; the
// factor outgrew its workspace four times (INFO(1) = -9, refactored with twice the memory:
// 0.8, 2.0, 5.5, 17.9, then 46 s CPU) and ended at 41.5 M doubles, where every other
// factorisation needed at most 0.55 M: one Ipopt iteration of 72 s. As equalities: 28
// iterations in 4.1 s. The equality alone, with a buoy without data beside (800 s): its tau
// took up to 0.24 s of each 0.5 s slot and the solve stalled again. A free slot keeps the
// inequality: as equalities the free 6 Gbit flight took 75 Ipopt iterations, not 31.
// Between two or more buoys with data the equality still leaves each slot's split free
// wherever no data row binds (two buoys of 2 Gbit, 1500 s: one iteration of 79 s, then
// time_limit). So with a fixed slot the objective also has a share term, a small strictly
// convex w sum_n sum_k tau_k[n]^2 over the buoys with data: under sum_k tau_k = T it is least
// at equal shares, so a split no data row binds is equal shares, and its curvature 2 w keeps
// those pivots off zero. w is 1e-5 kPower / T (nlp_problem.cpp): the term can move the
// optimum's energy by at most 1e-5 of kPower times the duration. That flight now: 28
// iterations in 7.9 s, the longest 0.27 s; three buoys, 34 in 10.8 s; in a 5 m/s wind, 44.
#pragma once

#include "solver/internal/flight_nlp.h"

namespace buoyplan::internal {

class NlpProblem final : public FlightNlp {
 public:
  explicit NlpProblem(FlightSetup setup);

  double objective(const double* x) const override;
  void gradient(const double* x, double* g) const override;
  void jacobian(const double* x, TripletSink& jac) const override;
  void hessian(const double* x, double sigma, const double* lambda,
               TripletSink& hess) const override;

  Schedule schedule_of(const std::vector<double>& x) const;

 private:
  // Per slot after a: s+, s-, then one tau per buoy.
  int s_plus(int n) const { return a(n) + 2; }
  int s_minus(int n) const { return a(n) + 3; }
  int tau(int n, int k) const { return a(n) + 4 + k; }
  // Each slot's own rows after its dynamics; per point, the airspeed row.
  enum SlotRow {
    kPowerRow = 4,         // s+[n] - s-[n] - P(v[n], a[n]) = 0
    kTdmaRow = 5,          // sum_k tau_k[n] - T <= 0 (= 0 with a fixed slot)
    kAccelerationRow = 6,  // |a[n]|^2 <= a_max^2
    kRowsPerSlot = 7,
  };
  int speed_row(int n) const { return point_row(n); }  // V*^2 <= |v[n]|^2 <= v_max^2
  bool needs_data(int k) const { return s_.buoys[k].data_bits > 0; }
  // Every slot's time goes to the buoys (see the head of this file).
  bool fills_slots() const { return s_.slot_lo == s_.slot_hi && !with_data_.empty(); }

  void own_bounds(double* xl, double* xu, double* gl, double* gu) const override;
  void own_starting_point(double* x) const override;
  double starting_bits(int k) const override;
  void own_variable_scaling(double* s) const override;
  void own_constraint_scaling(double* c) const override;
  void own_constraints(const double* x, double* g) const override;

  double share_weight_;  // of sum_n sum_k tau_k[n]^2 in the objective; 0 with a free slot
};

}  // namespace buoyplan::internal
