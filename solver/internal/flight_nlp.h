// What both trajectory problems (NlpProblem, ScaSubproblem) are, written once: a SparseNlp
// over a FlightSetup whose x holds the points and slots (flight_layout.h), then the slot
// length h and the data shortfall e, and whose rows are, in this order:
//   per slot: the dynamics, then the problem's own rows, the acceleration row among them,
//     v[n+1] - v[n] - a[n] h = 0                                    (x, y)
//     q[n+1] - q[n] - (v[n] + v_w) h - a[n] h^2 / 2 = 0              (x, y)
//     |a[n]|^2 <= a_max^2
//   per point: the problem's own rows;
//   one data row per buoy with data: collected / Q_k + e >= 1 (each problem its own estimate);
//   the closure rows (flight_layout.h).
// Bounds, starting point, scalings and row values are written here for the shared part, and
// the problem adds its own through the own_* hooks. The Jacobian and the Hessian stay the
// problem's, which emits the shared entries with dynamics_jacobian / dynamics_hessian in its
// own order: the order of the entries is the sparsity structure Ipopt and MUMPS see.
#pragma once

#include <vector>

#include "solver/internal/flight_layout.h"
#include "solver/internal/flight_setup.h"
#include "solver/internal/sparse_nlp.h"

namespace buoyplan::internal {

// Where a problem puts its own variables and rows among the shared ones.
struct FlightShape {
  int point_variables;          // per point: q, v and the problem's own
  int slot_variables;           // per slot: a and the problem's own, then
  int slot_variables_per_buoy;  //   this many more per buoy
  int slot_rows;                // per slot: the 4 dynamics rows, then the problem's own
  int acceleration_row;         // the acceleration row's place among a slot's rows
  int point_rows;               // per point: the problem's own
};

class FlightNlp : public SparseNlp, protected PointIndex {
 public:
  int num_variables() const final { return e_index() + 1; }
  int num_constraints() const final { return closure_row() + closure_.count(); }
  void bounds(double* xl, double* xu, double* gl, double* gu) const final;
  void starting_point(double* x) const final;
  void variable_scaling(double* s) const final;
  double objective_scaling() const final;
  void constraint_scaling(double* c) const final;
  void constraints(const double* x, double* g) const final;

  Trajectory trajectory_of(const std::vector<double>& x) const;

 protected:
  FlightNlp(FlightSetup setup, const FlightShape& shape);

  int points() const { return S_ + 1; }
  int h_index() const { return a(S_); }
  int e_index() const { return h_index() + 1; }
  int row(int n, int slot_row) const { return slot_rows_ * n + slot_row; }
  int point_row(int n) const { return slot_rows_ * S_ + point_rows_ * n; }
  int data_row(int j) const { return point_row(points()) + j; }

  // Slot n's dynamics entries; hh gathers the (h, h) entry, which every slot adds to.
  void dynamics_jacobian(const double* x, int n, TripletSink& jac) const;
  void dynamics_hessian(const double* x, int n, const double* lambda, TripletSink& hess,
                        double& hh) const;
  void acceleration_jacobian(const double* x, int n, TripletSink& jac) const;
  void closure_jacobian(TripletSink& jac) const { closure_.jacobian(*this, jac); }

  FlightSetup s_;
  int S_, K_;
  std::vector<int> with_data_;

 private:
  int closure_row() const { return data_row(static_cast<int>(with_data_.size())); }

  // The problem's own part of each call above; the shared part is written first.
  virtual void own_bounds(double* xl, double* xu, double* gl, double* gu) const = 0;
  virtual void own_starting_point(double* x) const = 0;
  virtual double starting_bits(int k) const = 0;  // buoy k collects at the starting point
  virtual void own_variable_scaling(double* s) const = 0;
  virtual void own_constraint_scaling(double* c) const = 0;
  virtual void own_constraints(const double* x, double* g) const = 0;  // data rows included

  int slot_rows_, acceleration_row_, point_rows_;
  ClosureRows closure_;
};

}  // namespace buoyplan::internal
