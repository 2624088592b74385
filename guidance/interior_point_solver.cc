// The structured backend: a primal-dual interior-point method in the manner
// of Ipopt (Wachter and Biegler 2006), on the NmpcProblem as it stands.
//
//   min f(z) - mu sum log(bound gaps) - mu sum log s
//   s.t. c_E(z) = 0,  g_I(z) + s - 1 = 0,  s > 0,  l < z < u
//
// Each Newton step solves the condensed KKT system with StageKkt, which
// factors it stage by stage in O(N); the rest is what a nonconvex NLP needs:
// inertia control by primal regularisation, an l1 exact-penalty merit line
// search with fraction-to-the-boundary, a monotone barrier update, primal and
// dual warm starts, and statuses that only call a point a success when it
// meets the tolerances.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "guidance/nmpc_solver.h"
#include "guidance/stage_kkt.h"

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
constexpr double kArmijo = 1e-4;          // sufficient decrease of the merit
constexpr double kPenaltyRho = 0.1;       // share of the decrease owed to feasibility
constexpr int kMaxBacktracks = 40;
constexpr double kFirstHessianPerturbation = 1e-4;  // [first_hessian_perturbation]
constexpr double kMaxHessianPerturbation = 1e20;
constexpr double kJacobianPerturbation = 1e-8;      // [jacobian_regularization_value]

class InteriorPointSolver : public NmpcSolver {
 public:
  explicit InteriorPointSolver(const StructuredSettings& settings) : settings_(settings) {}
  const char* name() const override { return "structured"; }

  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    const auto t0 = std::chrono::steady_clock::now();
    Prepare(problem);
    result->iterations = 0;
    result->status = Run(problem, start, t0, result);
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
  void Prepare(const NmpcProblem& problem);
  void Initialize(const NmpcProblem& problem, const Iterate& start);
  SolveStatus Run(const NmpcProblem& problem, const Iterate& start,
                  std::chrono::steady_clock::time_point t0, SolveResult* result);
  // Fills rd_ (the dual residual, mu = 0) and returns the errors at the
  // current point.
  struct Errors {
    double primal, dual, complementarity, scaled, barrier;
  };
  Errors Measure(double mu);
  bool FactorWithInertiaControl(double mu);
  void ComputeStep(double mu);
  double Merit(const double* z, const double* s, const double* g, double mu, double nu) const;
  double BarrierGap(int j, const double* z, bool upper) const {
    return upper ? hi_[j] - z[j] : z[j] - lo_[j];
  }

  StructuredSettings settings_;
  const NmpcProblem* prepared_for_ = nullptr;
  std::unique_ptr<StageKkt> kkt_;
  int n_ = 0, m_ = 0, m_eq_ = 0, m_in_ = 0;
  VectorXd lo_, hi_;
  std::vector<int> lower_, upper_;  // indices with a finite lower / upper bound

  // Iterate: primal z, slacks s of the inequality rows, multipliers.
  VectorXd z_, s_, lambda_, zl_, zu_, v_;
  // Evaluations at z_.
  double f_ = 0.0;
  VectorXd g_, grad_, jac_, hess_, rd_;
  // Newton step and line search.
  VectorXd primal_diag_, row_diag_, step_, residual_, correction_;
  VectorXd ds_, dv_, dzl_, dzu_, z_trial_, s_trial_, g_trial_;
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
  for (VectorXd* v : {&z_, &zl_, &zu_, &grad_, &rd_, &primal_diag_, &dzl_, &dzu_, &z_trial_}) {
    v->setZero(n_);
  }
  for (VectorXd* v : {&lambda_, &g_, &row_diag_, &g_trial_}) v->setZero(m_);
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
    lambda_.setZero();
    for (int j : lower_) zl_[j] = 1.0;
    for (int j : upper_) zu_[j] = 1.0;
    v_.setOnes();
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
    for (int i = 0; i < m_in_; ++i) row_diag_[m_eq_ + i] = -1.0 / (v_[i] / s_[i] + delta_w) - delta_c;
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
      delta_w = last_delta_w_ == 0.0 ? kFirstHessianPerturbation : std::max(1e-20, last_delta_w_ / 3);
    } else {
      delta_w *= last_delta_w_ == 0.0 ? 100.0 : 8.0;
    }
    if (delta_w > kMaxHessianPerturbation) return false;
  }
  delta_w_ = delta_w;
  if (delta_w > 0.0) last_delta_w_ = delta_w;
  return true;
}

// The Newton step of the barrier problem at mu: step_ = (dz, dlambda), then
// the slack and bound-multiplier steps that were eliminated from it.
void InteriorPointSolver::ComputeStep(double mu) {
  auto dz = step_.head(n_);
  dz = -rd_;
  // -rd_ holds the bound multipliers; the barrier gradient replaces them.
  for (int j : lower_) dz[j] += mu / BarrierGap(j, z_.data(), false) - zl_[j];
  for (int j : upper_) dz[j] += zu_[j] - mu / BarrierGap(j, z_.data(), true);
  for (int i = 0; i < m_eq_; ++i) step_[n_ + i] = -g_[i];
  for (int i = 0; i < m_in_; ++i) {
    const int r = m_eq_ + i;
    const double sigma = v_[i] / s_[i] + delta_w_;
    step_[n_ + r] = -(g_[r] + s_[i] - 1.0) + (lambda_[r] - mu / s_[i]) / sigma;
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
    dv_[i] = mu / s_[i] - v_[i] - v_[i] / s_[i] * ds_[i];
  }
  dzl_.setZero();
  dzu_.setZero();
  for (int j : lower_) {
    const double gap = BarrierGap(j, z_.data(), false);
    dzl_[j] = mu / gap - zl_[j] - zl_[j] / gap * step_[j];
  }
  for (int j : upper_) {
    const double gap = BarrierGap(j, z_.data(), true);
    dzu_[j] = mu / gap - zu_[j] + zu_[j] / gap * step_[j];
  }
}

double InteriorPointSolver::Merit(const double* z, const double* s, const double* g, double mu,
                                  double nu) const {
  double phi = prepared_for_->Objective(z), theta = 0.0;
  for (int j : lower_) phi -= mu * std::log(BarrierGap(j, z, false));
  for (int j : upper_) phi -= mu * std::log(BarrierGap(j, z, true));
  for (int i = 0; i < m_in_; ++i) phi -= mu * std::log(s[i]);
  for (int i = 0; i < m_eq_; ++i) theta += std::abs(g[i]);
  for (int i = 0; i < m_in_; ++i) theta += std::abs(g[m_eq_ + i] + s[i] - 1.0);
  return phi + nu * theta;
}

SolveStatus InteriorPointSolver::Run(const NmpcProblem& problem, const Iterate& start,
                                     std::chrono::steady_clock::time_point t0,
                                     SolveResult* result) {
  Initialize(problem, start);
  const bool warm = start.has_duals;
  const int max_iter = warm ? settings_.warm_max_iter : settings_.max_iter;
  double mu = warm ? settings_.warm_mu_init : kColdMu;
  const double mu_min = std::min(settings_.tol, kCompInfTol) / (kBarrierTolFactor + 1.0);
  double nu = 1.0;  // l1 penalty of the merit, raised as the steps need
  last_delta_w_ = 0.0;
  const auto& hr = problem.hessian_rows();
  const auto& hc = problem.hessian_cols();

  for (int iter = 0;; ++iter) {
    result->iterations = iter;
    f_ = problem.Objective(z_.data());
    problem.ObjectiveGradient(z_.data(), grad_.data());
    problem.JacobianValues(z_.data(), jac_.data());
    if (!std::isfinite(f_) || !grad_.allFinite() || !jac_.allFinite() || !g_.allFinite()) {
      return SolveStatus::kNumericalFailure;
    }
    Errors e = Measure(mu);
    const bool acceptable =
        e.scaled <= settings_.acceptable_tol && e.primal <= kAcceptableViol;
    if (e.scaled <= settings_.tol && e.primal <= settings_.constr_viol_tol &&
        e.dual <= kDualInfTol && e.complementarity <= kCompInfTol) {
      return SolveStatus::kSuccess;
    }
    if (iter >= max_iter) return acceptable ? SolveStatus::kAcceptable : SolveStatus::kMaxIterations;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
        settings_.max_wall_s) {
      return SolveStatus::kTimeLimit;
    }
    // Monotone barrier update: mu falls once its subproblem is solved.
    while (mu > mu_min && e.barrier <= kBarrierTolFactor * mu) {
      mu = std::max(mu_min, std::min(kMuLinear * mu, std::pow(mu, kMuPower)));
      e = Measure(mu);
    }

    problem.HessianValues(z_.data(), 1.0, lambda_.data(), hess_.data());
    if (!hess_.allFinite()) return SolveStatus::kNumericalFailure;
    if (!FactorWithInertiaControl(mu)) {
      return acceptable ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;
    }
    ComputeStep(mu);
    const auto dz = step_.head(n_);
    if (!step_.allFinite()) return acceptable ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;

    // Fraction to the boundary.
    const double tau = std::max(kTauMin, 1.0 - mu);
    double alpha_p = 1.0, alpha_d = 1.0;
    auto limit = [tau](double gap, double d, double& alpha) {
      if (d < 0.0) alpha = std::min(alpha, -tau * gap / d);
    };
    for (int j : lower_) {
      limit(BarrierGap(j, z_.data(), false), dz[j], alpha_p);
      limit(zl_[j], dzl_[j], alpha_d);
    }
    for (int j : upper_) {
      limit(BarrierGap(j, z_.data(), true), -dz[j], alpha_p);
      limit(zu_[j], dzu_[j], alpha_d);
    }
    for (int i = 0; i < m_in_; ++i) {
      limit(s_[i], ds_[i], alpha_p);
      limit(v_[i], dv_[i], alpha_d);
    }

    // The merit's directional derivative and its penalty (Nocedal and
    // Wright, 18.36): nu makes the step a descent direction of the merit.
    double slope = grad_.dot(dz), curvature = 0.0, theta = 0.0;
    for (int j : lower_) slope -= mu * dz[j] / BarrierGap(j, z_.data(), false);
    for (int j : upper_) slope += mu * dz[j] / BarrierGap(j, z_.data(), true);
    for (int i = 0; i < m_in_; ++i) slope -= mu * ds_[i] / s_[i];
    for (size_t t = 0; t < hr.size(); ++t) {
      curvature += (hr[t] == hc[t] ? 1.0 : 2.0) * hess_[t] * dz[hr[t]] * dz[hc[t]];
    }
    for (int j = 0; j < n_; ++j) curvature += primal_diag_[j] * dz[j] * dz[j];
    for (int i = 0; i < m_in_; ++i) curvature += (v_[i] / s_[i] + delta_w_) * ds_[i] * ds_[i];
    for (int i = 0; i < m_eq_; ++i) theta += std::abs(g_[i]);
    for (int i = 0; i < m_in_; ++i) theta += std::abs(g_[m_eq_ + i] + s_[i] - 1.0);
    if (theta > 0.0) {
      const double needed = (slope + 0.5 * std::max(0.0, curvature)) / ((1.0 - kPenaltyRho) * theta);
      if (nu < needed) nu = needed + 1.0;
    }
    const double merit0 = Merit(z_.data(), s_.data(), g_.data(), mu, nu);
    const double descent = slope - nu * theta;

    double alpha = alpha_p;
    bool accepted = false;
    for (int b = 0; b < kMaxBacktracks; ++b, alpha *= 0.5) {
      z_trial_ = z_ + alpha * dz;
      s_trial_ = s_ + alpha * ds_;
      problem.Constraints(z_trial_.data(), g_trial_.data());
      const double merit = Merit(z_trial_.data(), s_trial_.data(), g_trial_.data(), mu, nu);
      if (std::isfinite(merit) && merit <= merit0 + kArmijo * alpha * std::min(0.0, descent)) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return acceptable ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;

    z_.swap(z_trial_);
    s_.swap(s_trial_);
    g_.swap(g_trial_);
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
}

}  // namespace

std::unique_ptr<NmpcSolver> MakeStructuredSolver(const StructuredSettings& settings) {
  return std::make_unique<InteriorPointSolver>(settings);
}

}  // namespace evacsim::guidance
