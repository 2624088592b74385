#include "guidance/solvers/feasibility_restoration.h"

#include <algorithm>
#include <cmath>

#include "guidance/solvers/slack_residuals.h"

namespace evacsim::guidance {
namespace {

using Eigen::VectorXd;

// Ipopt's constants where it has one (its option names in brackets).
constexpr double kRho = 1000.0;           // [resto_penalty_parameter]
constexpr double kMuFloor = 1e-8;         // the last barrier problem solved
constexpr double kBarrierTolFactor = 10;  // [barrier_tol_factor]
constexpr double kMuLinear = 0.2;         // [mu_linear_decrease_factor]
constexpr double kMuPower = 1.5;          // [mu_superlinear_decrease_power]
constexpr double kTauMin = 0.99;          // [tau_min]
constexpr double kArmijo = 1e-4;
constexpr double kMinStep = 1e-12;
constexpr double kFeasibleTol = 1e-6;  // [constr_viol_tol]: below it, not infeasible

// The barrier-optimal slack pair of a row with residual r: p - n = r, and
// rho - mu/p = mu/n - rho (Ipopt's start of p and n). The larger of the two
// comes from the root that does not cancel, the smaller from p n = mu (p +
// n) / (2 rho).
void SlackPair(double r, double mu, double* p, double* n) {
  auto root = [mu](double x) {
    const double a = (mu + kRho * x) / (2.0 * kRho);
    return a + std::sqrt(a * a - mu * x / (2.0 * kRho));
  };
  const double large = root(std::abs(r));
  const double small = mu * large / (2.0 * kRho * large - mu);
  *p = r >= 0.0 ? large : small;
  *n = r >= 0.0 ? small : large;
}

}  // namespace

FeasibilityRestoration::FeasibilityRestoration(const NmpcProblem& problem, StageKkt* kkt,
                                               const VectorXd& lo, const VectorXd& hi,
                                               const std::vector<int>& lower,
                                               const std::vector<int>& upper)
    : problem_(problem), kkt_(kkt), lo_(lo), hi_(hi), lower_(lower), upper_(upper) {
  n_ = problem.num_variables();
  m_ = problem.num_constraints();
  m_eq_ = unicycle::kNx * (problem.steps() + 1);
  m_in_ = m_ - m_eq_;
  for (VectorXd* v : {&z_ref_, &d_ref_, &grad_z_, &primal_, &z_trial_}) v->setZero(n_);
  for (VectorXd* v : {&g_, &r_, &dpsi_, &ddpsi_, &row_, &g_trial_}) v->setZero(m_);
  for (VectorXd* v : {&grad_s_, &ds_, &s_trial_}) v->setZero(m_in_);
  step_.setZero(n_ + m_);
  jac_.setZero(Eigen::Index(problem.jacobian_rows().size()));
  hess_.setZero(Eigen::Index(problem.hessian_rows().size()));
}

double FeasibilityRestoration::Merit(const VectorXd& z, const VectorXd& s, const VectorXd& g,
                                     bool derivatives) {
  SlackResiduals(g, s, m_eq_, &r_);
  double f = 0.5 * zeta_ * d_ref_.dot((z - z_ref_).cwiseAbs2());
  for (int i = 0; i < m_; ++i) {
    double p, n;
    SlackPair(r_[i], mu_, &p, &n);
    f += kRho * (p + n) - mu_ * (std::log(p) + std::log(n));
    if (derivatives) {
      dpsi_[i] = kRho - mu_ / p;          // the row's multiplier, in (-rho, rho)
      ddpsi_[i] = mu_ / (p * p + n * n);  // its curvature
    }
  }
  for (int j : lower_) f -= mu_ * std::log(z[j] - lo_[j]);
  for (int j : upper_) f -= mu_ * std::log(hi_[j] - z[j]);
  for (int i = 0; i < m_in_; ++i) f -= mu_ * std::log(s[i]);
  return f;
}

void FeasibilityRestoration::Gradient(const VectorXd& z, const VectorXd& s) {
  const auto& rows = problem_.jacobian_rows();
  const auto& cols = problem_.jacobian_cols();
  grad_z_ = zeta_ * d_ref_.cwiseProduct(z - z_ref_);
  for (size_t t = 0; t < rows.size(); ++t) grad_z_[cols[t]] += jac_[t] * dpsi_[rows[t]];
  for (int j : lower_) grad_z_[j] -= mu_ / (z[j] - lo_[j]);
  for (int j : upper_) grad_z_[j] += mu_ / (hi_[j] - z[j]);
  grad_s_ = dpsi_.tail(m_in_) - mu_ * s.cwiseInverse();
}

// The Newton matrix of F with (p, n) and s eliminated, regularised until its
// inertia is (n, m, 0): F's reduced Hessian is then positive definite.
bool FeasibilityRestoration::Factor(const VectorXd& z, const VectorXd& s) {
  double delta_w = 0.0;
  for (;;) {
    primal_ = zeta_ * d_ref_ + VectorXd::Constant(n_, delta_w);
    for (int j : lower_) primal_[j] += mu_ / ((z[j] - lo_[j]) * (z[j] - lo_[j]));
    for (int j : upper_) primal_[j] += mu_ / ((hi_[j] - z[j]) * (hi_[j] - z[j]));
    row_ = -ddpsi_.cwiseInverse();
    for (int i = 0; i < m_in_; ++i) row_[m_eq_ + i] -= 1.0 / (mu_ / (s[i] * s[i]) + delta_w);
    kkt_->Assemble(hess_.data(), jac_.data(), primal_.data(), row_.data());
    const Inertia& in = kkt_->inertia();
    if (kkt_->Factor() && in.positive == n_ && in.negative == m_) break;
    delta_w = delta_w == 0.0 ? (last_delta_w_ == 0.0 ? 1e-4 : last_delta_w_ / 3) : 8 * delta_w;
    if (delta_w > 1e20) return false;
  }
  if (delta_w > 0.0) last_delta_w_ = delta_w;
  // The slacks' step, from their row of the system (their Hessian with delta_w).
  const VectorXd h_s = mu_ * s.cwiseAbs2().cwiseInverse() + VectorXd::Constant(m_in_, delta_w);
  step_.head(n_) = -grad_z_;
  step_.segment(n_, m_eq_).setZero();
  step_.tail(m_in_) = grad_s_.cwiseQuotient(h_s);
  kkt_->Solve(step_);
  ds_ = -(grad_s_ + step_.tail(m_in_)).cwiseQuotient(h_s);
  return step_.allFinite() && ds_.allFinite();
}

// The largest step along (dz, ds) that keeps a fraction of each gap.
double FeasibilityRestoration::StepBound(const VectorXd& z, const VectorXd& s) const {
  const double tau = std::max(kTauMin, 1.0 - mu_);
  const auto dz = step_.head(n_);
  double alpha = 1.0;
  auto limit = [&](double gap, double d) {
    if (d < 0.0) alpha = std::min(alpha, -tau * gap / d);
  };
  for (int j : lower_) limit(z[j] - lo_[j], dz[j]);
  for (int j : upper_) limit(hi_[j] - z[j], -dz[j]);
  for (int i = 0; i < m_in_; ++i) limit(s[i], ds_[i]);
  return alpha;
}

RestorationOutcome FeasibilityRestoration::Restore(double mu, int max_iter, const Accepts& accepts,
                                                   VectorXd* z, VectorXd* s, int* iterations) {
  z_ref_ = *z;
  d_ref_ = z->cwiseAbs().cwiseInverse().cwiseMin(1.0).cwiseAbs2();
  problem_.Constraints(z->data(), g_.data());
  SlackResiduals(g_, *s, m_eq_, &r_);
  mu_ = std::max(mu, r_.lpNorm<Eigen::Infinity>());
  zeta_ = std::sqrt(mu_);
  last_delta_w_ = 0.0;
  for (*iterations = 0; *iterations < max_iter; ++*iterations) {
    double f = Merit(*z, *s, g_, true);
    problem_.JacobianAndHessianValues(z->data(), 0.0, dpsi_.data(), jac_.data(), hess_.data());
    Gradient(*z, *s);
    // Monotone barrier update, as in the main iterations.
    const double error =
        std::max(grad_z_.lpNorm<Eigen::Infinity>(), grad_s_.lpNorm<Eigen::Infinity>());
    if (error <= kBarrierTolFactor * mu_) {
      if (mu_ <= kMuFloor) {
        // A stationary point of the violation that the filter does not take.
        return r_.lpNorm<Eigen::Infinity>() > kFeasibleTol ? RestorationOutcome::kInfeasible
                                                           : RestorationOutcome::kFailed;
      }
      mu_ = std::max(kMuFloor, std::min(kMuLinear * mu_, std::pow(mu_, kMuPower)));
      zeta_ = std::sqrt(mu_);
      f = Merit(*z, *s, g_, true);
      Gradient(*z, *s);
    }
    if (!Factor(*z, *s)) return RestorationOutcome::kFailed;
    const double slope = grad_z_.dot(step_.head(n_)) + grad_s_.dot(ds_);
    double alpha = StepBound(*z, *s);
    for (;; alpha *= 0.5) {
      if (alpha < kMinStep) return RestorationOutcome::kFailed;
      z_trial_ = *z + alpha * step_.head(n_);
      s_trial_ = *s + alpha * ds_;
      problem_.Constraints(z_trial_.data(), g_trial_.data());
      const double f_trial = Merit(z_trial_, s_trial_, g_trial_, false);
      if (std::isfinite(f_trial) && f_trial <= f + kArmijo * alpha * slope) break;
    }
    z->swap(z_trial_);
    s->swap(s_trial_);
    g_.swap(g_trial_);
    if (accepts(*z, *s, g_)) {
      ++*iterations;
      return RestorationOutcome::kRestored;
    }
  }
  return RestorationOutcome::kFailed;
}

}  // namespace evacsim::guidance
