// The structured backend: a primal-dual interior-point method in the manner
// of Ipopt (Wachter and Biegler 2006), on the NmpcProblem as it stands.
//
//   min f(z) - mu sum log(bound gaps) - mu sum log s
//   s.t. c_E(z) = 0,  g_I(z) + s - 1 = 0,  s > 0,  l < z < u
//
// Each Newton step solves the condensed KKT system with StageKkt, which
// factors it stage by stage in O(N); the rest is what a nonconvex NLP needs:
// inertia control by primal regularisation, Ipopt's filter line search with
// second-order corrections and fraction-to-the-boundary, a monotone barrier
// update, least-squares multipliers for a cold start, primal and dual warm
// starts, and statuses that only call a point a success when it meets the
// tolerances. Where the line search fails, a feasibility restoration phase
// (feasibility_restoration.h) looks for a point the filter accepts, as
// Ipopt's does.
#include "guidance/solvers/interior_point_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/nmpc/warm_start.h"
#include "guidance/solvers/feasibility_restoration.h"
#include "guidance/solvers/slack_residuals.h"
#include "guidance/solvers/stage_kkt.h"

namespace evacsim::guidance {
namespace {

using Eigen::VectorXd;

// Ipopt's constants where it has one (its option names in brackets).
constexpr double kBoundless = 1e19;       // |bound| at or above: none
constexpr double kCompInfTol = 1e-4;      // [compl_inf_tol]
constexpr double kDualInfTol = 1.0;       // [dual_inf_tol]
constexpr double kAcceptableViol = 1e-4;  // ours; Ipopt's 1e-2 is too loose to fly
constexpr double kScaleMax = 100.0;       // [s_max] of the scaled NLP error
constexpr double kBarrierTolFactor = 10;  // [barrier_tol_factor]
constexpr double kMuLinear = 0.2;         // [mu_linear_decrease_factor]
constexpr double kMuPower = 1.5;          // [mu_superlinear_decrease_power]
constexpr double kColdMu = 0.1;           // [mu_init]
constexpr double kColdPush = 1e-2;        // [bound_push], [bound_frac]
constexpr double kTauMin = 0.99;          // [tau_min]
constexpr double kSigmaSafeguard = 1e10;  // [kappa_sigma]
// The filter line search (Wachter and Biegler 2006, Sec. 2.3).
constexpr double kGammaTheta = 1e-5;                // [filter_margin_fact] of theta
constexpr double kGammaPhi = 1e-8;                  // of the barrier objective
constexpr double kSwitchDelta = 1.0;                // [delta]
constexpr double kSwitchTheta = 1.1;                // [s_theta]
constexpr double kSwitchPhi = 2.3;                  // [s_phi]
constexpr double kArmijo = 1e-8;                    // [eta_phi]
constexpr double kAlphaMinFrac = 0.05;              // [alpha_min_frac]
constexpr double kSocKappa = 0.99;                  // [kappa_soc]
constexpr int kMaxSoc = 4;                          // [max_soc]
constexpr double kMaxLsMultiplier = 1e3;            // [constr_mult_init_max]
constexpr double kFirstHessianPerturbation = 1e-4;  // [first_hessian_perturbation]
constexpr double kMaxHessianPerturbation = 1e20;
constexpr double kJacobianPerturbation = 1e-8;  // [jacobian_regularization_value]
constexpr double kRestoredTheta = 0.9;          // [required_infeasibility_reduction]

class InteriorPointSolver : public NmpcSolver {
 public:
  explicit InteriorPointSolver(const StructuredSettings& settings) : settings_(settings) {}
  const char* name() const override { return "structured"; }

  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    const auto t0 = std::chrono::steady_clock::now();
    Prepare(problem);
    result->iterations = 0;
    result->status = Run(
        problem, start, start.has_duals ? settings_.warm_max_iter : settings_.max_iter, t0, result);
    if (start.has_duals && !IsUsable(result->status)) {
      // A warm start far from the new solution (after a switch of ellipses,
      // a turn of the person) stalls where a cold start converges (Ipopt
      // from the same warm start mostly stalls too): the rest of a cold
      // solve's budget goes to one.
      const int warm_iterations = result->iterations;
      ColdStart(problem, problem.input().initial, &cold_start_);
      result->status = Run(problem, cold_start_, settings_.max_iter - warm_iterations, t0, result);
      result->iterations += warm_iterations;
    }
    Iterate& out = result->iterate;
    out.z = z_;
    out.lambda = lambda_;
    out.z_lower = zl_;
    out.z_upper = zu_;
    out.has_duals = true;
    result->objective = problem.Objective(z_.data());
    result->solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    result->ExtractTrajectory(problem);
  }

 private:
  // Fills rd_ (the dual residual, mu = 0) and returns the errors at the
  // current point.
  struct Errors {
    double primal, dual, complementarity, scaled, barrier;
  };
  // What the trial points of one line search are judged against: theta,
  // phi and phi's slope along the step at the current point.
  struct LineSearchBase {
    double theta = 0.0, phi = 0.0, slope = 0.0;
    bool switching_possible = false;  // the Armijo case may decide
  };

  void Prepare(const NmpcProblem& problem);
  void Initialize(const NmpcProblem& problem, const Iterate& start);
  // The iterations, and their steps in order.
  SolveStatus Run(const NmpcProblem& problem, const Iterate& start, int max_iter,
                  std::chrono::steady_clock::time_point t0, SolveResult* result);
  void StartFilter(double mu);
  bool Evaluate(const NmpcProblem& problem);
  Errors Measure(double mu);
  bool Converged(const Errors& e) const;
  void UpdateBarrier(double mu_min, double* mu, Errors* e);
  bool FactorWithInertiaControl(double mu);
  // The Newton step of the barrier problem at mu, for constraint residuals
  // c (g(z) with the inequality rows as g_I + s - 1): step_ = (dz, dlambda)
  // and ds_ (Ipopt's second-order correction solves it again with other c).
  void ComputeStep(double mu, const VectorXd& c);
  // The bound-multiplier steps and the largest fraction-to-the-boundary
  // step sizes for the current step.
  void DualSteps(double mu, double tau, double* alpha_primal, double* alpha_dual);
  // phi, the barrier objective at (z, s).
  double Phi(const VectorXd& z, const VectorXd& s, double mu) const;
  void LeastSquaresMultipliers();
  double Slope(double mu) const;
  double MinStepSize(const LineSearchBase& base) const;
  bool AcceptablePoint(const LineSearchBase& base, double theta_t, double phi_t, double a,
                       bool* phi_type) const;
  bool FilterAccepts(double theta, double phi) const;
  // The restoration phase from the current point, whose line search failed;
  // kSuccess when the main iterations may go on (its iterations are added
  // to *iter), else the status to return.
  SolveStatus Restore(const NmpcProblem& problem, double mu, double phi, int max_iter, int* iter);
  std::pair<double, double> TryPoint(const NmpcProblem& problem, double mu, double a);
  bool LineSearch(const NmpcProblem& problem, double mu, double tau, double phi, double alpha_p,
                  double* alpha, double* alpha_d, double* phi_accepted);
  bool SecondOrderCorrection(const NmpcProblem& problem, double mu, double tau,
                             const LineSearchBase& base, double theta_t, double* a,
                             double* phi_accepted, bool* phi_type);
  void TakeStep(double mu, double alpha, double alpha_d);
  double BarrierGap(int j, const double* z, bool upper) const {
    return upper ? hi_[j] - z[j] : z[j] - lo_[j];
  }

  StructuredSettings settings_;
  const NmpcProblem* prepared_for_ = nullptr;
  std::unique_ptr<StageKkt> kkt_;
  std::unique_ptr<FeasibilityRestoration> restoration_;
  Iterate cold_start_;  // of a warm start that failed
  int n_ = 0, m_ = 0, m_eq_ = 0, m_in_ = 0;
  VectorXd lo_, hi_;
  std::vector<int> lower_, upper_;  // indices with a finite lower / upper bound

  // Iterate: primal z, slacks s of the inequality rows, multipliers.
  VectorXd z_, s_, lambda_, zl_, zu_, v_;
  // Evaluations at z_.
  VectorXd g_, grad_, jac_, hess_, rd_;
  // Newton step and line search.
  VectorXd primal_diag_, row_diag_, step_, residual_, correction_;
  VectorXd ds_, dv_, dzl_, dzu_, z_trial_, s_trial_, g_trial_, c_, c_soc_, c_trial_;
  std::vector<std::pair<double, double>> filter_;  // (theta, phi) pairs a trial must beat
  double filter_mu_ = 0.0;                         // the barrier parameter of filter_
  double theta_max_ = 0.0, theta_min_ = 0.0;       // the filter's envelope, per solve
  double delta_w_ = 0.0, last_delta_w_ = 0.0;
};

void InteriorPointSolver::Prepare(const NmpcProblem& problem) {
  if (prepared_for_ == &problem && n_ == problem.num_variables() &&
      m_ == problem.num_constraints()) {
    return;
  }
  prepared_for_ = &problem;
  n_ = problem.num_variables();
  m_ = problem.num_constraints();
  m_eq_ = unicycle::kNx * (problem.steps() + 1);
  m_in_ = m_ - m_eq_;
  kkt_ = std::make_unique<StageKkt>(problem);
  lo_.resize(n_);
  hi_.resize(n_);
  problem.VariableBounds(lo_.data(), hi_.data());
  lower_.clear();
  upper_.clear();
  for (int j = 0; j < n_; ++j) {
    if (lo_[j] > -kBoundless) lower_.push_back(j);
    if (hi_[j] < kBoundless) upper_.push_back(j);
  }
  cold_start_.Resize(problem);
  restoration_ =
      std::make_unique<FeasibilityRestoration>(problem, kkt_.get(), lo_, hi_, lower_, upper_);
  for (VectorXd* v : {&z_, &zl_, &zu_, &grad_, &rd_, &primal_diag_, &dzl_, &dzu_, &z_trial_}) {
    v->setZero(n_);
  }
  for (VectorXd* v : {&lambda_, &g_, &row_diag_, &g_trial_, &c_, &c_soc_, &c_trial_})
    v->setZero(m_);
  for (VectorXd* v : {&s_, &v_, &ds_, &dv_, &s_trial_}) v->setZero(m_in_);
  for (VectorXd* v : {&step_, &residual_, &correction_}) v->setZero(n_ + m_);
  jac_.setZero(Eigen::Index(problem.jacobian_rows().size()));
  hess_.setZero(Eigen::Index(problem.hessian_rows().size()));
}

void InteriorPointSolver::Initialize(const NmpcProblem& problem, const Iterate& start) {
  const bool warm = start.has_duals;
  const double push = warm ? settings_.warm_bound_push : kColdPush;
  z_ = start.z;
  // Strictly inside the bounds, as Ipopt's bound_push and bound_frac place it.
  for (int j = 0; j < n_; ++j) {
    const bool has_lo = lo_[j] > -kBoundless, has_hi = hi_[j] < kBoundless;
    if (has_lo) {
      double p = push * std::max(1.0, std::abs(lo_[j]));
      if (has_hi) p = std::min(p, push * (hi_[j] - lo_[j]));
      z_[j] = std::max(z_[j], lo_[j] + p);
    }
    if (has_hi) {
      double p = push * std::max(1.0, std::abs(hi_[j]));
      if (has_lo) p = std::min(p, push * (hi_[j] - lo_[j]));
      z_[j] = std::min(z_[j], hi_[j] - p);
    }
  }
  problem.Constraints(z_.data(), g_.data());
  for (int i = 0; i < m_in_; ++i) s_[i] = std::max(1.0 - g_[m_eq_ + i], push);
  zl_.setZero();
  zu_.setZero();
  if (warm) {
    lambda_ = start.lambda;
    for (int j : lower_) zl_[j] = std::max(start.z_lower[j], push);
    for (int j : upper_) zu_[j] = std::max(start.z_upper[j], push);
    for (int i = 0; i < m_in_; ++i) v_[i] = std::max(lambda_[m_eq_ + i], push);
  } else {
    for (int j : lower_) zl_[j] = 1.0;
    for (int j : upper_) zu_[j] = 1.0;
    v_.setOnes();
    LeastSquaresMultipliers();
  }
}

// Ipopt's constraint multipliers for a cold start: those that minimise the
// dual residual, from [I J'; J D] [w; lambda] = [-(grad f - zl + zu); 0; v]
// with D = 0 on the equality rows and -I on the inequality rows (their
// slacks eliminated). Dropped if they come out larger than
// kMaxLsMultiplier, as Ipopt does.
void InteriorPointSolver::LeastSquaresMultipliers() {
  const NmpcProblem& p = *prepared_for_;
  lambda_.setZero();
  p.ObjectiveGradient(z_.data(), grad_.data());
  p.JacobianValues(z_.data(), jac_.data());
  hess_.setZero();
  primal_diag_.setOnes();
  row_diag_.head(m_eq_).setZero();
  row_diag_.tail(m_in_).setConstant(-1.0);
  kkt_->Assemble(hess_.data(), jac_.data(), primal_diag_.data(), row_diag_.data());
  if (!kkt_->Factor()) return;
  step_.head(n_) = -(grad_ - zl_ + zu_);
  step_.segment(n_, m_eq_).setZero();
  step_.tail(m_in_) = v_;
  kkt_->Solve(step_);
  if (step_.tail(m_).allFinite() && step_.tail(m_).lpNorm<Eigen::Infinity>() <= kMaxLsMultiplier) {
    lambda_ = step_.tail(m_);
  }
}

InteriorPointSolver::Errors InteriorPointSolver::Measure(double mu) {
  const auto& rows = prepared_for_->jacobian_rows();
  const auto& cols = prepared_for_->jacobian_cols();
  rd_ = grad_ - zl_ + zu_;
  for (size_t t = 0; t < rows.size(); ++t) rd_[cols[t]] += jac_[t] * lambda_[rows[t]];
  Errors e;
  e.dual = rd_.lpNorm<Eigen::Infinity>();
  e.primal = m_eq_ > 0 ? g_.head(m_eq_).lpNorm<Eigen::Infinity>() : 0.0;
  double comp0 = 0.0, comp_mu = 0.0, dual_sum = lambda_.lpNorm<1>(), bound_sum = 0.0;
  auto complement = [&](double product) {
    comp0 = std::max(comp0, std::abs(product));
    comp_mu = std::max(comp_mu, std::abs(product - mu));
  };
  for (int i = 0; i < m_in_; ++i) {
    e.primal = std::max(e.primal, std::abs(g_[m_eq_ + i] + s_[i] - 1.0));
    e.dual = std::max(e.dual, std::abs(lambda_[m_eq_ + i] - v_[i]));
    complement(s_[i] * v_[i]);
    bound_sum += v_[i];
  }
  for (int j : lower_) complement(BarrierGap(j, z_.data(), false) * zl_[j]), bound_sum += zl_[j];
  for (int j : upper_) complement(BarrierGap(j, z_.data(), true) * zu_[j]), bound_sum += zu_[j];
  // Ipopt's scaling of the error: large multipliers (a degenerate point)
  // loosen the dual and complementarity tests.
  const int bounds = int(lower_.size() + upper_.size()) + m_in_;
  const double sd =
      std::max(kScaleMax, (dual_sum + bound_sum) / std::max(1, m_ + bounds)) / kScaleMax;
  const double sc = std::max(kScaleMax, bound_sum / std::max(1, bounds)) / kScaleMax;
  e.complementarity = comp0;
  e.scaled = std::max({e.dual / sd, e.primal, comp0 / sc});
  e.barrier = std::max({e.dual / sd, e.primal, comp_mu / sc});
  return e;
}

// Factors K(delta_w, delta_c) until its inertia is (n, m, 0): then the step
// is a descent direction of the barrier problem on the constraints' null
// space. Ipopt's rule: start from a third of the last perturbation that
// worked, grow it by 8 (100 the first time) until the inertia is right.
bool InteriorPointSolver::FactorWithInertiaControl(double mu) {
  double delta_w = 0.0, delta_c = 0.0;
  for (;;) {
    for (int j = 0; j < n_; ++j) primal_diag_[j] = delta_w;
    for (int j : lower_) primal_diag_[j] += zl_[j] / BarrierGap(j, z_.data(), false);
    for (int j : upper_) primal_diag_[j] += zu_[j] / BarrierGap(j, z_.data(), true);
    for (int i = 0; i < m_eq_; ++i) row_diag_[i] = -delta_c;
    for (int i = 0; i < m_in_; ++i)
      row_diag_[m_eq_ + i] = -1.0 / (v_[i] / s_[i] + delta_w) - delta_c;
    kkt_->Assemble(hess_.data(), jac_.data(), primal_diag_.data(), row_diag_.data());
    const bool factored = kkt_->Factor();
    const Inertia& in = kkt_->inertia();
    if (factored && in.positive == n_ && in.negative == m_) break;
    if (!factored && delta_c == 0.0) {
      // A singular matrix: the constraints' Jacobian may have lost rank.
      delta_c = kJacobianPerturbation * std::pow(mu, 0.25);
      continue;
    }
    if (delta_w == 0.0) {
      delta_w =
          last_delta_w_ == 0.0 ? kFirstHessianPerturbation : std::max(1e-20, last_delta_w_ / 3);
    } else {
      delta_w *= last_delta_w_ == 0.0 ? 100.0 : 8.0;
    }
    if (delta_w > kMaxHessianPerturbation) return false;
  }
  delta_w_ = delta_w;
  if (delta_w > 0.0) last_delta_w_ = delta_w;
  return true;
}

void InteriorPointSolver::ComputeStep(double mu, const VectorXd& c) {
  auto dz = step_.head(n_);
  dz = -rd_;
  // -rd_ holds the bound multipliers; the barrier gradient replaces them.
  for (int j : lower_) dz[j] += mu / BarrierGap(j, z_.data(), false) - zl_[j];
  for (int j : upper_) dz[j] += zu_[j] - mu / BarrierGap(j, z_.data(), true);
  step_.segment(n_, m_eq_) = -c.head(m_eq_);
  for (int i = 0; i < m_in_; ++i) {
    const int r = m_eq_ + i;
    const double sigma = v_[i] / s_[i] + delta_w_;
    step_[n_ + r] = -c[r] + (lambda_[r] - mu / s_[i]) / sigma;
  }
  residual_ = step_;
  kkt_->Solve(step_);
  // One round of iterative refinement against the matrix that was factored.
  kkt_->Multiply(step_, correction_);
  correction_ = residual_ - correction_;
  if (correction_.lpNorm<Eigen::Infinity>() > 1e-10 * (1.0 + residual_.lpNorm<Eigen::Infinity>())) {
    kkt_->Solve(correction_);
    step_ += correction_;
  }
  for (int i = 0; i < m_in_; ++i) {
    const int r = m_eq_ + i;
    ds_[i] = (mu / s_[i] - lambda_[r] - step_[n_ + r]) / (v_[i] / s_[i] + delta_w_);
  }
}

void InteriorPointSolver::DualSteps(double mu, double tau, double* alpha_primal,
                                    double* alpha_dual) {
  const auto dz = step_.head(n_);
  double alpha_p = 1.0, alpha_d = 1.0;
  auto limit = [tau](double gap, double d, double& alpha) {
    if (d < 0.0) alpha = std::min(alpha, -tau * gap / d);
  };
  for (int j : lower_) {
    const double gap = BarrierGap(j, z_.data(), false);
    dzl_[j] = mu / gap - zl_[j] - zl_[j] / gap * dz[j];
    limit(gap, dz[j], alpha_p);
    limit(zl_[j], dzl_[j], alpha_d);
  }
  for (int j : upper_) {
    const double gap = BarrierGap(j, z_.data(), true);
    dzu_[j] = mu / gap - zu_[j] + zu_[j] / gap * dz[j];
    limit(gap, -dz[j], alpha_p);
    limit(zu_[j], dzu_[j], alpha_d);
  }
  for (int i = 0; i < m_in_; ++i) {
    dv_[i] = mu / s_[i] - v_[i] - v_[i] / s_[i] * ds_[i];
    limit(s_[i], ds_[i], alpha_p);
    limit(v_[i], dv_[i], alpha_d);
  }
  *alpha_primal = alpha_p;
  *alpha_dual = alpha_d;
}

double InteriorPointSolver::Phi(const VectorXd& z, const VectorXd& s, double mu) const {
  double phi = prepared_for_->Objective(z.data());
  for (int j : lower_) phi -= mu * std::log(BarrierGap(j, z.data(), false));
  for (int j : upper_) phi -= mu * std::log(BarrierGap(j, z.data(), true));
  for (int i = 0; i < m_in_; ++i) phi -= mu * std::log(s[i]);
  return phi;
}

SolveStatus InteriorPointSolver::Run(const NmpcProblem& problem, const Iterate& start, int max_iter,
                                     std::chrono::steady_clock::time_point t0,
                                     SolveResult* result) {
  Initialize(problem, start);
  const bool warm = start.has_duals;
  double mu = warm ? settings_.warm_mu_init : kColdMu;
  const double mu_min = std::min(settings_.tol, kCompInfTol) / (kBarrierTolFactor + 1.0);
  last_delta_w_ = 0.0;
  StartFilter(mu);
  double phi_accepted = 0.0, phi_mu = -1.0;  // phi_mu < 0: none yet

  for (int iter = 0;; ++iter) {
    result->iterations = iter;
    if (!Evaluate(problem)) return SolveStatus::kNumericalFailure;
    Errors e = Measure(mu);
    const bool acceptable = e.scaled <= settings_.acceptable_tol && e.primal <= kAcceptableViol;
    if (Converged(e)) return SolveStatus::kSuccess;
    if (iter >= max_iter)
      return acceptable ? SolveStatus::kAcceptable : SolveStatus::kMaxIterations;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
        settings_.max_wall_s) {
      return SolveStatus::kTimeLimit;
    }
    UpdateBarrier(mu_min, &mu, &e);
    // Past this point a failure still returns the point if it is acceptable.
    const SolveStatus failed =
        acceptable ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;

    if (!hess_.allFinite()) return SolveStatus::kNumericalFailure;
    if (!FactorWithInertiaControl(mu)) return failed;
    SlackResiduals(g_, s_, m_eq_, &c_);
    ComputeStep(mu, c_);
    if (!step_.allFinite()) return failed;
    const double tau = std::max(kTauMin, 1.0 - mu);
    double alpha_p, alpha_d;
    DualSteps(mu, tau, &alpha_p, &alpha_d);

    // phi of the point the last line search accepted, unless mu moved since.
    const double phi = phi_mu == mu ? phi_accepted : Phi(z_, s_, mu);
    double alpha;
    if (!LineSearch(problem, mu, tau, phi, alpha_p, &alpha, &alpha_d, &phi_accepted)) {
      if (acceptable) return failed;
      const SolveStatus restored = Restore(problem, mu, phi, max_iter - iter, &iter);
      if (restored != SolveStatus::kSuccess) return restored;
      phi_mu = -1.0;
      continue;
    }
    phi_mu = mu;
    TakeStep(mu, alpha, alpha_d);
  }
}

// The filter's envelope (Ipopt's theta_max and theta_min), from the
// constraint violation at the start.
void InteriorPointSolver::StartFilter(double mu) {
  SlackResiduals(g_, s_, m_eq_, &c_);
  const double theta0 = c_.lpNorm<1>();
  theta_max_ = 1e4 * std::max(1.0, theta0);
  theta_min_ = 1e-4 * std::max(1.0, theta0);
  filter_.clear();
  filter_mu_ = mu;
}

// The objective gradient, the Jacobian and the Hessian at z_; false if the
// gradient, the Jacobian or the constraint values are not finite.
bool InteriorPointSolver::Evaluate(const NmpcProblem& problem) {
  problem.ObjectiveGradient(z_.data(), grad_.data());
  // The Hessian too, though the last iteration does not need it: one pass
  // over the midpoints is cheaper than two.
  problem.JacobianAndHessianValues(z_.data(), 1.0, lambda_.data(), jac_.data(), hess_.data());
  return grad_.allFinite() && jac_.allFinite() && g_.allFinite();
}

bool InteriorPointSolver::Converged(const Errors& e) const {
  return e.scaled <= settings_.tol && e.primal <= settings_.constr_viol_tol &&
         e.dual <= kDualInfTol && e.complementarity <= kCompInfTol;
}

// Monotone barrier update: mu falls once its subproblem is solved, and each
// barrier problem has its own filter.
void InteriorPointSolver::UpdateBarrier(double mu_min, double* mu, Errors* e) {
  while (*mu > mu_min && e->barrier <= kBarrierTolFactor * *mu) {
    *mu = std::max(mu_min, std::min(kMuLinear * *mu, std::pow(*mu, kMuPower)));
    *e = Measure(*mu);
  }
  if (*mu != filter_mu_) filter_.clear(), filter_mu_ = *mu;
}

// The directional derivative of phi along the step.
double InteriorPointSolver::Slope(double mu) const {
  double slope = grad_.dot(step_.head(n_));
  for (int j : lower_) slope -= mu * step_[j] / BarrierGap(j, z_.data(), false);
  for (int j : upper_) slope += mu * step_[j] / BarrierGap(j, z_.data(), true);
  for (int i = 0; i < m_in_; ++i) slope -= mu * ds_[i] / s_[i];
  return slope;
}

// The smallest step size the backtracking tries before it gives up.
double InteriorPointSolver::MinStepSize(const LineSearchBase& base) const {
  double alpha_min = kGammaTheta;
  if (base.slope < 0.0) {
    alpha_min = std::min(
        {kGammaTheta, kGammaPhi * base.theta / -base.slope,
         kSwitchDelta * std::pow(base.theta, kSwitchTheta) / std::pow(-base.slope, kSwitchPhi)});
  }
  return alpha_min * kAlphaMinFrac;
}

// Whether a trial point with (theta_t, phi_t), reached with step size a, is
// acceptable to the filter and makes enough progress; once it passes the
// filter, *phi_type says whether the Armijo case decided it.
bool InteriorPointSolver::AcceptablePoint(const LineSearchBase& base, double theta_t, double phi_t,
                                          double a, bool* phi_type) const {
  if (!FilterAccepts(theta_t, phi_t)) return false;
  *phi_type = base.switching_possible && a * std::pow(-base.slope, kSwitchPhi) >
                                             kSwitchDelta * std::pow(base.theta, kSwitchTheta);
  if (*phi_type) return phi_t <= base.phi + kArmijo * a * base.slope;
  return theta_t <= (1.0 - kGammaTheta) * base.theta || phi_t <= base.phi - kGammaPhi * base.theta;
}

bool InteriorPointSolver::FilterAccepts(double theta, double phi) const {
  if (!std::isfinite(phi) || !std::isfinite(theta) || theta > theta_max_) return false;
  for (const auto& [ft, fp] : filter_) {
    if (theta >= ft && phi >= fp) return false;
  }
  return true;
}

// Ipopt's restoration phase: the current point joins the filter, and the
// restoration iterations run until a point cuts theta by kRestoredTheta and
// is acceptable to the filter. The main iterations go on from there with
// fresh multipliers: bound multipliers on the central path (mu / gap) and
// least-squares constraint multipliers.
SolveStatus InteriorPointSolver::Restore(const NmpcProblem& problem, double mu, double phi,
                                         int max_iter, int* iter) {
  const double theta_r = c_.lpNorm<1>();
  filter_.emplace_back((1.0 - kGammaTheta) * theta_r, phi - kGammaPhi * theta_r);
  const auto accepts = [&](const VectorXd& z, const VectorXd& s, const VectorXd& g) {
    SlackResiduals(g, s, m_eq_, &c_trial_);
    const double theta = c_trial_.lpNorm<1>();
    return theta <= kRestoredTheta * theta_r && FilterAccepts(theta, Phi(z, s, mu));
  };
  int used = 0;
  const RestorationOutcome outcome = restoration_->Restore(mu, max_iter, accepts, &z_, &s_, &used);
  *iter += used;
  if (outcome == RestorationOutcome::kInfeasible) return SolveStatus::kInfeasible;
  if (outcome == RestorationOutcome::kFailed)
    return used >= max_iter ? SolveStatus::kMaxIterations : SolveStatus::kNumericalFailure;
  problem.Constraints(z_.data(), g_.data());
  for (int j : lower_) zl_[j] = mu / BarrierGap(j, z_.data(), false);
  for (int j : upper_) zu_[j] = mu / BarrierGap(j, z_.data(), true);
  v_ = mu * s_.cwiseInverse();
  LeastSquaresMultipliers();
  return SolveStatus::kSuccess;
}

// The point a along the current step (z_trial_, s_trial_, g_trial_, with its
// residuals in c_trial_): its theta and phi.
std::pair<double, double> InteriorPointSolver::TryPoint(const NmpcProblem& problem, double mu,
                                                        double a) {
  z_trial_ = z_ + a * step_.head(n_);
  s_trial_ = s_ + a * ds_;
  problem.Constraints(z_trial_.data(), g_trial_.data());
  SlackResiduals(g_trial_, s_trial_, m_eq_, &c_trial_);
  return std::pair{c_trial_.lpNorm<1>(), Phi(z_trial_, s_trial_, mu)};
}

// Filter line search on theta and phi (Wachter and Biegler 2006, Sec. 2.3),
// backtracking from alpha_p, with second-order corrections of the full step.
// On success the trial point is the one accepted, *alpha its step size,
// *phi_accepted its phi, and *alpha_d the bound multipliers' step size.
bool InteriorPointSolver::LineSearch(const NmpcProblem& problem, double mu, double tau, double phi,
                                     double alpha_p, double* alpha, double* alpha_d,
                                     double* phi_accepted) {
  LineSearchBase base;
  base.theta = c_.lpNorm<1>();
  base.phi = phi;
  base.slope = Slope(mu);
  base.switching_possible = base.slope < 0.0 && base.theta <= theta_min_;
  const double alpha_min = MinStepSize(base);
  bool phi_type = false;
  double a = alpha_p;
  bool accepted = false, corrected = false;  // corrected: a second-order step was solved
  for (bool first = true; a >= alpha_min; a *= 0.5, first = false) {
    const auto [theta_t, phi_t] = TryPoint(problem, mu, a);
    if (AcceptablePoint(base, theta_t, phi_t, a, &phi_type)) {
      accepted = true;
      *phi_accepted = phi_t;
      break;
    }
    if (!first || theta_t < base.theta) continue;
    corrected = true;
    if (SecondOrderCorrection(problem, mu, tau, base, theta_t, &a, phi_accepted, &phi_type)) {
      accepted = true;
      break;
    }
    ComputeStep(mu, c_);  // back to the Newton step for the backtracking
  }
  if (!accepted) return false;
  if (!phi_type)
    filter_.emplace_back((1.0 - kGammaTheta) * base.theta, phi - kGammaPhi * base.theta);
  // The bound-multiplier steps of the step taken: solved again if a
  // second-order correction was (the Newton step is recomputed after a
  // failed one, with the same result).
  if (corrected) DualSteps(mu, tau, &alpha_p, alpha_d);
  *alpha = a;
  return true;
}

// Second-order corrections of the full step a against the Maratos effect:
// the same matrix, with c_soc = a c(x) + c(x_trial) in the rhs, while each
// one cuts theta by kSocKappa. On acceptance *a is the corrected step size.
bool InteriorPointSolver::SecondOrderCorrection(const NmpcProblem& problem, double mu, double tau,
                                                const LineSearchBase& base, double theta_t,
                                                double* a, double* phi_accepted, bool* phi_type) {
  c_soc_ = c_trial_ + *a * c_;
  double theta_before = theta_t;
  for (int p = 0; p < kMaxSoc; ++p) {
    ComputeStep(mu, c_soc_);
    double alpha_soc, unused;
    DualSteps(mu, tau, &alpha_soc, &unused);
    const auto [theta_s, phi_s] = TryPoint(problem, mu, alpha_soc);
    if (AcceptablePoint(base, theta_s, phi_s, *a, phi_type)) {
      *phi_accepted = phi_s;
      *a = alpha_soc;
      return true;
    }
    if (theta_s > kSocKappa * theta_before) break;
    theta_before = theta_s;
    c_soc_ = alpha_soc * c_soc_ + c_trial_;
  }
  return false;
}

// Moves to the accepted trial point, the multipliers along their steps.
void InteriorPointSolver::TakeStep(double mu, double alpha, double alpha_d) {
  z_ = z_trial_;
  s_ = s_trial_;
  g_ = g_trial_;
  lambda_ += alpha * step_.tail(m_);
  zl_ += alpha_d * dzl_;
  zu_ += alpha_d * dzu_;
  v_ += alpha_d * dv_;
  // Ipopt's safeguard: keep each bound multiplier within a factor of
  // kSigmaSafeguard of mu / gap, so that the primal-dual Hessian stays
  // close to the primal one.
  auto safeguard = [mu](double gap, double& mult) {
    mult = std::clamp(mult, mu / (kSigmaSafeguard * gap), kSigmaSafeguard * mu / gap);
  };
  for (int j : lower_) safeguard(BarrierGap(j, z_.data(), false), zl_[j]);
  for (int j : upper_) safeguard(BarrierGap(j, z_.data(), true), zu_[j]);
  for (int i = 0; i < m_in_; ++i) safeguard(s_[i], v_[i]);
}

}  // namespace

std::unique_ptr<NmpcSolver> MakeStructuredSolver(const StructuredSettings& settings) {
  return std::make_unique<InteriorPointSolver>(settings);
}

}  // namespace evacsim::guidance
