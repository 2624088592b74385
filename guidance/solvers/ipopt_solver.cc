// The Ipopt backend. The TNLP adapter stays in this file so that no Ipopt
// header reaches a public header.
#include "guidance/solvers/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::guidance {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Forwards Ipopt's callbacks to an NmpcProblem. One instance lives as long as
// the solver, because ReOptimizeTNLP insists on the same TNLP object.
class NmpcTnlp : public Ipopt::TNLP {
 public:
  void Bind(const NmpcProblem* problem, const Iterate* start, SolveResult* result,
            std::chrono::steady_clock::time_point deadline) {
    problem_ = problem;
    start_ = start;
    result_ = result;
    deadline_ = deadline;
    timed_out_ = false;
  }
  bool timed_out() const { return timed_out_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = problem_->num_variables();
    m = problem_->num_constraints();
    nnz_jac = static_cast<Index>(problem_->jacobian_rows().size());
    nnz_h = static_cast<Index>(problem_->hessian_rows().size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    problem_->VariableBounds(x_l, x_u);
    problem_->ConstraintBounds(g_l, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) std::copy_n(start_->z.data(), n, x);
    if (init_z) {
      std::copy_n(start_->z_lower.data(), n, z_l);
      std::copy_n(start_->z_upper.data(), n, z_u);
    }
    if (init_lambda) std::copy_n(start_->lambda.data(), m, lambda);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = problem_->Objective(x);
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    problem_->ObjectiveGradient(x, grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    problem_->Constraints(x, g);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      std::copy_n(problem_->jacobian_rows().data(), nele, rows);
      std::copy_n(problem_->jacobian_cols().data(), nele, cols);
    } else {
      problem_->JacobianValues(x, values);
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy_n(problem_->hessian_rows().data(), nele, rows);
      std::copy_n(problem_->hessian_cols().data(), nele, cols);
    } else {
      problem_->HessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }

  // Ipopt 3.11's max_cpu_time counts from the first OptimizeTNLP, not from
  // each ReOptimizeTNLP, so the wall-clock limit is enforced here.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    timed_out_ = std::chrono::steady_clock::now() > deadline_;
    return !timed_out_;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    Iterate& out = result_->iterate;
    std::copy_n(x, n, out.z.data());
    std::copy_n(z_l, n, out.z_lower.data());
    std::copy_n(z_u, n, out.z_upper.data());
    std::copy_n(lambda, m, out.lambda.data());
    out.has_duals = true;
    result_->objective = obj;
  }

 private:
  const NmpcProblem* problem_ = nullptr;
  const Iterate* start_ = nullptr;
  SolveResult* result_ = nullptr;
  std::chrono::steady_clock::time_point deadline_;
  bool timed_out_ = false;
};

SolveStatus FromIpopt(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return SolveStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level: return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveStatus::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    case Ipopt::Restoration_Failed:
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
    case Ipopt::Diverging_Iterates: return SolveStatus::kNumericalFailure;
    default: return SolveStatus::kSolverError;
  }
}

void SetOption(Ipopt::OptionsList& o, const std::string& name, const std::string& value) {
  if (name == "linear_solver" && value != "mumps") {
    throw std::invalid_argument("Ipopt option linear_solver=" + value +
                                " is not available: Debian's Ipopt has only mumps");
  }
  char* end = nullptr;
  const long as_int = std::strtol(value.c_str(), &end, 10);
  bool ok;
  if (!value.empty() && *end == '\0') {
    ok = o.SetIntegerValue(name, static_cast<Index>(as_int));
  } else {
    const double as_number = std::strtod(value.c_str(), &end);
    ok = !value.empty() && *end == '\0' ? o.SetNumericValue(name, as_number)
                                        : o.SetStringValue(name, value);
  }
  if (!ok) throw std::invalid_argument("Ipopt option " + name + "=" + value + " was refused");
}

class IpoptSolver : public NmpcSolver {
 public:
  explicit IpoptSolver(const IpoptSettings& settings)
      : settings_(settings), app_(IpoptApplicationFactory()), tnlp_(new NmpcTnlp) {
    Ipopt::SmartPtr<Ipopt::OptionsList> o = app_->Options();
    // Only MUMPS is in Debian's Ipopt; naming an HSL solver would make Ipopt
    // load a library that is not there.
    o->SetStringValue("linear_solver", "mumps");
    o->SetStringValue("hessian_approximation", "exact");
    o->SetIntegerValue("mumps_pivot_order", settings.mumps_pivot_order);
    o->SetIntegerValue("mumps_mem_percent", settings.mumps_mem_percent);
    o->SetNumericValue("tol", settings.tol);
    o->SetNumericValue("acceptable_tol", settings.acceptable_tol);
    o->SetIntegerValue("acceptable_iter", settings.acceptable_iter);
    o->SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
    o->SetIntegerValue("print_level", settings.print_level);
    o->SetStringValue("sb", "yes");  // no banner on stdout
    if (!settings.output_file.empty()) {
      o->SetStringValue("output_file", settings.output_file);
      o->SetIntegerValue("file_print_level", 5);
    }
    if (settings.derivative_test) {
      o->SetStringValue("derivative_test", "second-order");
      o->SetNumericValue("derivative_test_tol", 1e-5);
      // The default step (1e-8) on an objective of hundreds leaves rounding
      // noise above the tolerance at N = 40.
      o->SetNumericValue("derivative_test_perturbation", 1e-6);
      o->SetStringValue("derivative_test_print_all", "no");
    }
    for (const auto& [name, value] : settings.options) SetOption(*o, name, value);
    initialized_ = app_->Initialize() == Ipopt::Solve_Succeeded;
  }

  const char* name() const override { return "ipopt"; }

  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    const auto t0 = std::chrono::steady_clock::now();
    result->iterations = 0;
    result->status = Run(problem, start, result);
    result->solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    result->ExtractTrajectory(problem);
  }

 private:
  SolveStatus Run(const NmpcProblem& problem, const Iterate& start, SolveResult* result) {
    if (!initialized_) return SolveStatus::kSolverError;
    Ipopt::SmartPtr<Ipopt::OptionsList> o = app_->Options();
    if (start.has_duals) {
      o->SetStringValue("warm_start_init_point", "yes");
      o->SetIntegerValue("max_iter", settings_.warm_max_iter);
      o->SetNumericValue("mu_init", settings_.warm_mu_init);
      o->SetNumericValue("warm_start_bound_push", settings_.warm_bound_push);
      o->SetNumericValue("warm_start_bound_frac", settings_.warm_bound_push);
      o->SetNumericValue("warm_start_slack_bound_push", settings_.warm_bound_push);
      o->SetNumericValue("warm_start_slack_bound_frac", settings_.warm_bound_push);
      o->SetNumericValue("warm_start_mult_bound_push", settings_.warm_bound_push);
    } else {
      o->SetStringValue("warm_start_init_point", "no");
      o->SetIntegerValue("max_iter", settings_.max_iter);
      o->SetNumericValue("mu_init", 0.1);
    }
    // An infinite limit is none: simulated runs use it, so that a result does
    // not depend on the machine's load.
    const auto deadline = std::isfinite(settings_.max_wall_s)
                              ? std::chrono::steady_clock::now() +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(settings_.max_wall_s))
                              : std::chrono::steady_clock::time_point::max();
    tnlp_->Bind(&problem, &start, result, deadline);
    // The structure (sizes, patterns) is fixed per problem, so after the first
    // solve Ipopt re-uses its NLP objects instead of building them anew.
    const bool same_structure = structured_for_ == &problem && n_ == problem.num_variables() &&
                                m_ == problem.num_constraints();
    Ipopt::ApplicationReturnStatus status;
    try {
      status = same_structure ? app_->ReOptimizeTNLP(tnlp_) : app_->OptimizeTNLP(tnlp_);
    } catch (const std::exception&) {
      structured_for_ = nullptr;
      return SolveStatus::kSolverError;
    }
    structured_for_ = &problem;
    n_ = problem.num_variables();
    m_ = problem.num_constraints();
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics(); IsValid(stats)) {
      result->iterations = stats->IterationCount();
    }
    if (status == Ipopt::User_Requested_Stop && tnlp_->timed_out()) return SolveStatus::kTimeLimit;
    return FromIpopt(status);
  }

  IpoptSettings settings_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<NmpcTnlp> tnlp_;
  bool initialized_ = false;
  const NmpcProblem* structured_for_ = nullptr;
  int n_ = 0, m_ = 0;
};

}  // namespace

std::unique_ptr<NmpcSolver> MakeIpoptSolver(const IpoptSettings& settings) {
  return std::make_unique<IpoptSolver>(settings);
}

}  // namespace evacsim::guidance
