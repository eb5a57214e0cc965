#include "solver/internal/ipopt_run.h"

#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <new>

namespace buoyplan::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Keeps Ipopt's printout in a string (for the derivative checker's verdict in tests).
class StringJournal : public Ipopt::Journal {
 public:
  explicit StringJournal(std::string* out) : Journal("buoyplan", Ipopt::J_ITERSUMMARY), out_(out) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    out_->append(str);
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[4096];
    std::vsnprintf(buffer, sizeof buffer, format, ap);
    out_->append(buffer);
  }
  void FlushBufferImpl() override {}

 private:
  std::string* out_;
};

// Ipopt's primal infeasibility (of the scaled rows, where 1 is 100 m or 10 m/s:
// FlightSetup's scales) above which a position row is off by more than the evaluator's
// 1e-3 m: no plan worth evaluating.
constexpr double kNearlyFeasible = 1e-5;

bool warm_start_fits(const SparseNlp& p, const Multipliers* warm) {
  const std::size_t n = p.num_variables(), m = p.num_constraints();
  return warm && warm->z_lower.size() == n && warm->z_upper.size() == n && warm->lambda.size() == m;
}

// The adapter lives for one solve and forwards everything to the SparseNlp.
class Adapter : public Ipopt::TNLP {
 public:
  Adapter(const SparseNlp& p, const IpoptSettings& s, IpoptOutcome& out)
      : p_(p), s_(s), out_(out), jac_(false), hess_(true) {
    n_ = p.num_variables();
    m_ = p.num_constraints();
    std::vector<double> x0(n_), lambda(m_, 1.0);
    p.starting_point(x0.data());
    p.jacobian(x0.data(), jac_);
    p.hessian(x0.data(), 1.0, lambda.data(), hess_);
  }

  bool stopped_by_deadline() const { return deadline_hit_; }

  // Whether to evaluate the current iterate's plan now. The restoration phase is left out:
  // its inf_pr is not the problem's. The objective check makes sure the kept x is the
  // iterate Ipopt reports (obj is f there), whatever Ipopt's caches did.
  bool probe_due(double obj, double inf_pr) const {
    if (!s_.probe_plan || iterate_.empty() || inf_pr > kNearlyFeasible) return false;
    if (probed_ && seconds_since(last_probe_) < s_.probe_interval_s) return false;
    return std::abs(p_.objective(iterate_.data()) - obj) <= 1e-10 * std::max(1.0, std::abs(obj));
  }

  // The evaluated energy of the current iterate's plan; keeps the least feasible one.
  double probe() {
    probed_ = true;
    last_probe_ = Clock::now();
    const ProbedPlan plan = s_.probe_plan(iterate_);
    if (plan.feasible) best_energy_J_ = std::fmin(best_energy_J_, plan.energy_J);
    return plan.energy_J;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = jac_.nonzeros();
    nnz_h = hess_.nonzeros();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    p_.bounds(xl, xu, gl, gu);
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index, bool init_lambda, Number* lambda) override {
    const Multipliers* warm = warm_start_fits(p_, s_.warm_start) ? s_.warm_start : nullptr;
    if ((init_z || init_lambda) && !warm) return false;
    if (init_x) p_.starting_point(x);
    if (init_z) std::copy(warm->z_lower.begin(), warm->z_lower.end(), z_l);
    if (init_z) std::copy(warm->z_upper.begin(), warm->z_upper.end(), z_u);
    if (init_lambda) std::copy(warm->lambda.begin(), warm->lambda.end(), lambda);
    return true;
  }
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index, Number* x_scaling,
                              bool& use_g_scaling, Index, Number* g_scaling) override {
    obj_scaling = p_.objective_scaling();
    use_x_scaling = true;
    p_.variable_scaling(x_scaling);
    use_g_scaling = true;
    p_.constraint_scaling(g_scaling);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    // Ipopt asks for the gradient at the current iterate before each intermediate_callback
    // (trial points mostly get f and g only): keep x for the probe, which checks it is that
    // iterate.
    if (s_.probe_plan) iterate_.assign(x, x + n_);
    p_.gradient(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    p_.constraints(x, g);
    return std::all_of(g, g + m_, [](double v) { return std::isfinite(v); });
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      std::copy(jac_.rows().begin(), jac_.rows().end(), rows);
      std::copy(jac_.cols().begin(), jac_.cols().end(), cols);
    } else {
      jac_.begin_values(values);
      p_.jacobian(x, jac_);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy(hess_.rows().begin(), hess_.rows().end(), rows);
      std::copy(hess_.cols().begin(), hess_.cols().end(), cols);
    } else {
      hess_.begin_values(values);
      p_.hessian(x, obj_factor, lambda, hess_);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr,
                             Number, Number, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.iterations = iter;
    if (Clock::now() > s_.deadline) {
      deadline_hit_ = true;
      return false;
    }
    if (!s_.on_iteration) return true;
    IterationSummary it;
    it.iteration = iter;
    it.objective = obj;
    it.infeasibility = inf_pr;
    if (mode == Ipopt::RegularMode && probe_due(obj, inf_pr)) it.energy_J = probe();
    it.best_energy_J = best_energy_J_;
    return s_.on_iteration(it);
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.x.assign(x, x + n);
    out_.multipliers.z_lower.assign(z_l, z_l + n);
    out_.multipliers.z_upper.assign(z_u, z_u + n);
    out_.multipliers.lambda.assign(lambda, lambda + m);
    out_.objective = obj;
  }

 private:
  const SparseNlp& p_;
  const IpoptSettings& s_;
  IpoptOutcome& out_;
  int n_ = 0, m_ = 0;
  TripletSink jac_, hess_;
  bool deadline_hit_ = false;
  std::vector<double> iterate_;  // x of the last gradient, when probing
  bool probed_ = false;
  Clock::time_point last_probe_;
  double best_energy_J_ = IterationSummary::kUnknown;
};

std::string status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

Termination termination_of(Ipopt::ApplicationReturnStatus status, bool deadline_hit) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found: return Termination::kConverged;
    case Ipopt::Infeasible_Problem_Detected: return Termination::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded: return Termination::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return Termination::kTimeLimit;
    case Ipopt::User_Requested_Stop:
      return deadline_hit ? Termination::kTimeLimit : Termination::kCancelled;
    default: return Termination::kFailure;
  }
}

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

IpoptOutcome run_ipopt(const SparseNlp& problem, const IpoptSettings& settings) {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  IpoptOutcome out;
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(problem, settings, out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  auto& o = *app->Options();
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetStringValue("nlp_scaling_method", "user-scaling");
  o.SetStringValue("hessian_approximation", "exact");
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("tol", settings.tol);
  o.SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
  o.SetIntegerValue("acceptable_iter", settings.acceptable.iterations);
  o.SetNumericValue("acceptable_tol", settings.acceptable.tol);
  o.SetNumericValue("acceptable_constr_viol_tol", settings.acceptable.constr_viol_tol);
  o.SetNumericValue("acceptable_dual_inf_tol", settings.acceptable.dual_inf_tol);
  o.SetNumericValue("acceptable_compl_inf_tol", settings.acceptable.compl_inf_tol);
  // QAMD ordering: the data rows are dense (one per buoy, over every slot). MUMPS's automatic
  // choice (METIS on larger systems) never finished the first factorisation of a 3200-slot
  // two-buoy LP; QAMD detects quasi-dense rows and takes 0.8 s.
  o.SetIntegerValue("mumps_pivot_order", 6);
  if (warm_start_fits(problem, settings.warm_start)) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-9);
    o.SetNumericValue("warm_start_bound_frac", 1e-9);
    o.SetNumericValue("warm_start_slack_bound_push", 1e-9);
    o.SetNumericValue("warm_start_slack_bound_frac", 1e-9);
    // Measured on the 600 Mbit chain flight's SCA run (48 subproblems): mu_init 1e-6 and a
    // multiplier push of 1e-9 took 713 Ipopt iterations in all, these 693 (mu_strategy
    // adaptive took more, mehrotra_algorithm failed).
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    o.SetStringValue("mu_strategy", "monotone");
    o.SetNumericValue("mu_init", 1e-8);
  }
  if (settings.derivative_test) {
    o.SetStringValue("derivative_test", "second-order");
    o.SetNumericValue("derivative_test_perturbation", 1e-7);
    o.SetNumericValue("point_perturbation_radius", 0.0);
    o.SetIntegerValue("max_iter", 0);
  }
  if (settings.capture_output) {
    Ipopt::SmartPtr<Ipopt::Journal> journal = new StringJournal(&out.output);
    journal->SetAllPrintLevels(Ipopt::J_ITERSUMMARY);
    app->Jnlst()->AddJournal(journal);
  }
  // Initialize("") so that a stray ./ipopt.opt never overrides these options.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    out.raw_status = "Initialize_Failed";
    return out;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  // Ipopt caught a failed allocation: the process is out of memory, not the problem wrong.
  if (status == Ipopt::Insufficient_Memory) throw std::bad_alloc();
  out.raw_status = status_name(status);
  out.termination = termination_of(status, adapter->stopped_by_deadline());
  return out;
}

}  // namespace buoyplan::internal
