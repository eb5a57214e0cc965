// A smooth NLP as Ipopt sees it, in physical units, with exact sparse derivatives.
// Problems emit Jacobian and Hessian entries through a TripletSink in a fixed order; the
// same code then serves the sparsity structure and the values, so they cannot drift apart.
#pragma once

#include <unordered_map>
#include <vector>

namespace buoyplan::internal {

// Collects (row, col, value) triplets. The first pass (structure) merges duplicate
// positions; later passes (values) add each emitted value into its merged position.
class TripletSink {
 public:
  explicit TripletSink(bool lower_triangle) : lower_triangle_(lower_triangle) {}

  void begin_values(double* values) {
    values_ = values;
    cursor_ = 0;
    for (std::size_t i = 0; i < rows_.size(); ++i) values_[i] = 0.0;
  }
  void add(int row, int col, double value) {
    if (lower_triangle_ && col > row) std::swap(row, col);
    if (values_ == nullptr) {
      const long long key = (static_cast<long long>(row) << 32) | static_cast<unsigned>(col);
      auto [it, inserted] = index_.emplace(key, static_cast<int>(rows_.size()));
      if (inserted) {
        rows_.push_back(row);
        cols_.push_back(col);
      }
      slot_of_emission_.push_back(it->second);
    } else {
      values_[slot_of_emission_[cursor_++]] += value;
    }
  }
  int nonzeros() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }

 private:
  bool lower_triangle_;
  double* values_ = nullptr;
  std::size_t cursor_ = 0;
  std::vector<int> rows_, cols_, slot_of_emission_;
  std::unordered_map<long long, int> index_;
};

class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(double* x_lower, double* x_upper, double* g_lower, double* g_upper) const = 0;
  virtual void starting_point(double* x) const = 0;
  // Ipopt works on x * x_scale and objective * objective_scale: both of order one.
  virtual void variable_scaling(double* x_scale) const = 0;
  virtual double objective_scaling() const = 0;
  // Ipopt works on g * g_scale; its constr_viol_tol still applies to the unscaled g.
  virtual void constraint_scaling(double* g_scale) const = 0;
  virtual double objective(const double* x) const = 0;
  virtual void gradient(const double* x, double* grad) const = 0;
  virtual void constraints(const double* x, double* g) const = 0;
  virtual void jacobian(const double* x, TripletSink& jac) const = 0;
  // Hessian of obj_factor * f + sum lambda_i g_i. Either triangle may be emitted.
  virtual void hessian(const double* x, double obj_factor, const double* lambda,
                       TripletSink& hess) const = 0;
};

}  // namespace buoyplan::internal
