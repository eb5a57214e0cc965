// Ipopt's own second-order derivative checker on the exact NLP and on an SCA subproblem.
#include <doctest/doctest.h>

#include "solver/benchmark.h"
#include "solver/internal/ipopt_run.h"
#include "solver/internal/nlp_problem.h"
#include "solver/internal/sca_subproblem.h"
#include "solver/schedule_lp.h"

using namespace buoyplan;
using namespace buoyplan::internal;

namespace {

// A curved, accelerating trajectory in wind with two buoys: every derivative term is live.
FlightSetup curved_setup() {
  FlightSetup s;
  s.buoys = {{"b1", Vec2(30, 40), 2e7}, {"b2", Vec2(-80, 10), 1e7}};
  s.wind = Vec2(3, -4);
  s.boundary.start = Vec2(-100, 0);
  Trajectory& t = s.initial;
  t.slot_s = 0.5;
  Vec2 q(-100, 0), v(20, 5);
  for (int n = 0; n < 12; ++n) {
    const Vec2 a(std::sin(0.7 * n), std::cos(0.3 * n));
    t.q.push_back(q), t.v.push_back(v), t.a.push_back(a);
    q += (v + s.wind) * t.slot_s + 0.5 * a * t.slot_s * t.slot_s;
    v += a * t.slot_s;
  }
  t.q.push_back(q), t.v.push_back(v);
  s.boundary.end = q;
  s.schedule.tau = Eigen::MatrixXd::Constant(12, 2, 0.2);
  s.schedule.tau(3, 1) = 0.05;
  s.slot_lo = 0.3, s.slot_hi = 0.8;
  s.penalty_J = 1e4;
  return s;
}

void check_derivatives(const SparseNlp& problem) {
  IpoptSettings settings;
  settings.derivative_test = true;
  settings.capture_output = true;
  const IpoptOutcome out = run_ipopt(problem, settings);
  INFO(out.output.substr(0, 4000));
  CHECK(out.output.find("Starting derivative checker") != std::string::npos);
  CHECK(out.output.find("No errors detected by derivative checker") != std::string::npos);
}

}  // namespace

TEST_CASE("the exact NLP's first and second derivatives pass Ipopt's checker") {
  check_derivatives(NlpProblem(curved_setup()));
}

TEST_CASE("the exact NLP with a fixed slot passes the checker, its share term too") {
  FlightSetup s = curved_setup();
  s.slot_lo = s.slot_hi = s.initial.slot_s;
  check_derivatives(NlpProblem(s));
}

TEST_CASE("the exact NLP of a closed lap passes the checker too") {
  FlightSetup s = curved_setup();
  s.boundary = Boundary{};
  s.boundary.closed = true;
  check_derivatives(NlpProblem(s));
}

TEST_CASE("an SCA subproblem's derivatives pass Ipopt's checker, slot length free or fixed") {
  FlightSetup s = curved_setup();  // slot in [0.3, 0.8] s: h is a live variable
  check_derivatives(ScaSubproblem(s));
  s.slot_hi = s.slot_lo = s.initial.slot_s;
  check_derivatives(ScaSubproblem(s));
}

TEST_CASE("the derivative checker catches a wrong derivative (it is not a test that cannot fail)") {
  // Perturb the model the problem differentiates but not the one it evaluates: a 1 %
  // error in C inside the Jacobian shows up as a detected error.
  class Wrong final : public SparseNlp {
   public:
    explicit Wrong(const NlpProblem& p) : p_(p) {}
    int num_variables() const override { return p_.num_variables(); }
    int num_constraints() const override { return p_.num_constraints(); }
    void bounds(double* a, double* b, double* c, double* d) const override {
      p_.bounds(a, b, c, d);
    }
    void starting_point(double* x) const override { p_.starting_point(x); }
    void variable_scaling(double* s) const override { p_.variable_scaling(s); }
    double objective_scaling() const override { return p_.objective_scaling(); }
    void constraint_scaling(double* c) const override { p_.constraint_scaling(c); }
    double objective(const double* x) const override { return p_.objective(x); }
    void gradient(const double* x, double* g) const override {
      p_.gradient(x, g);
      g[0] += 0.05;  // q[0].x has no objective term: any gradient there is wrong
    }
    void constraints(const double* x, double* g) const override { p_.constraints(x, g); }
    void jacobian(const double* x, TripletSink& j) const override { p_.jacobian(x, j); }
    void hessian(const double* x, double s, const double* l, TripletSink& h) const override {
      p_.hessian(x, s, l, h);
    }

   private:
    const NlpProblem& p_;
  };
  FlightSetup s = curved_setup();
  s.boundary.start.reset();  // q[0] free so its gradient is checked
  const NlpProblem p(s);
  IpoptSettings settings;
  settings.derivative_test = true;
  settings.capture_output = true;
  const IpoptOutcome out = run_ipopt(Wrong(p), settings);
  CHECK(out.output.find("Derivative checker detected") != std::string::npos);
}
