// Forward-mode automatic differentiation to second order, for the few small dense
// functions of the model (power of one slot: 5 inputs; rate at one point: 2 inputs).
// The model is written once as a template (solver/model.h) and evaluated both with double
// (the evaluator) and with Jet2 (exact gradients and Hessians for Ipopt).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace buoyplan::internal {

template <int N>
struct Jet2 {
  using Grad = Eigen::Matrix<double, N, 1>;
  using Hess = Eigen::Matrix<double, N, N>;
  double v = 0;
  Grad g = Grad::Zero();
  Hess h = Hess::Zero();

  Jet2() = default;
  Jet2(double value) : v(value) {}  // NOLINT: constants mix freely with jets
  static Jet2 variable(double value, int index) {
    Jet2 x(value);
    x.g[index] = 1.0;
    return x;
  }
};

// A scalar function f applied to x, given f(x), f'(x), f''(x).
template <int N>
Jet2<N> chain(const Jet2<N>& x, double f, double df, double d2f) {
  Jet2<N> r(f);
  r.g = df * x.g;
  r.h = df * x.h + d2f * x.g * x.g.transpose();
  return r;
}

template <int N>
Jet2<N> operator+(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r(a.v + b.v);
  r.g = a.g + b.g;
  r.h = a.h + b.h;
  return r;
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r(a.v - b.v);
  r.g = a.g - b.g;
  r.h = a.h - b.h;
  return r;
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a) {
  return Jet2<N>(0.0) - a;
}
template <int N>
Jet2<N> operator*(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r(a.v * b.v);
  r.g = a.g * b.v + b.g * a.v;
  r.h = a.h * b.v + b.h * a.v + a.g * b.g.transpose() + b.g * a.g.transpose();
  return r;
}
template <int N>
Jet2<N> inverse(const Jet2<N>& b) {
  return chain(b, 1.0 / b.v, -1.0 / (b.v * b.v), 2.0 / (b.v * b.v * b.v));
}
template <int N>
Jet2<N> operator/(const Jet2<N>& a, const Jet2<N>& b) {
  return a * inverse(b);
}
template <int N>
Jet2<N> operator+(const Jet2<N>& a, double b) {
  return a + Jet2<N>(b);
}
template <int N>
Jet2<N> operator+(double a, const Jet2<N>& b) {
  return Jet2<N>(a) + b;
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a, double b) {
  return a - Jet2<N>(b);
}
template <int N>
Jet2<N> operator-(double a, const Jet2<N>& b) {
  return Jet2<N>(a) - b;
}
template <int N>
Jet2<N> operator*(const Jet2<N>& a, double b) {
  Jet2<N> r(a.v * b);
  r.g = a.g * b;
  r.h = a.h * b;
  return r;
}
template <int N>
Jet2<N> operator*(double a, const Jet2<N>& b) {
  return b * a;
}
template <int N>
Jet2<N> operator/(const Jet2<N>& a, double b) {
  return a * (1.0 / b);
}
template <int N>
Jet2<N> operator/(double a, const Jet2<N>& b) {
  return a * inverse(b);
}

template <int N>
Jet2<N> sqrt(const Jet2<N>& x) {
  const double s = std::sqrt(x.v);
  return chain(x, s, 0.5 / s, -0.25 / (s * x.v));
}
template <int N>
Jet2<N> log(const Jet2<N>& x) {
  return chain(x, std::log(x.v), 1.0 / x.v, -1.0 / (x.v * x.v));
}

}  // namespace buoyplan::internal
