#include "guidance/nmpc/stage_cost.h"

#include <cmath>

namespace evacsim::guidance {

Eigen::Vector2d Viewpoint(const Eigen::Vector2d& human, double human_yaw, double r) {
  return human + r * Eigen::Vector2d(std::cos(human_yaw), std::sin(human_yaw));
}

Sigmoid BalanceWeight(double d_human, double beta, double c) {
  // Written with exp of a non-positive argument so that neither branch
  // overflows far from the viewpoint (d_human of hundreds of m^2).
  const double t = beta * d_human - c;
  const double h = t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t));
  const double s = h * (1.0 - h);
  return {h, beta * s, beta * beta * s * (1.0 - 2.0 * h)};
}

namespace {

// A cost phi(d_h, d_g) composed with d_h = |p - X*|^2 and d_g = |p - X_g|^2.
// The partials of phi give the gradient and Hessian in p by the chain rule:
//   grad = phi_h 2 e_h + phi_g 2 e_g
//   hess = 2 (phi_h + phi_g) I + 4 (phi_hh e_h e_h' + phi_hg (e_h e_g' + e_g e_h')
//          + phi_gg e_g e_g')
struct Partials {
  double value, h, g, hh, hg, gg;
};

ScalarField2 Compose(const Partials& phi, const Eigen::Vector2d& e_h, const Eigen::Vector2d& e_g) {
  ScalarField2 out;
  out.value = phi.value;
  out.gradient = 2.0 * (phi.h * e_h + phi.g * e_g);
  const Eigen::Matrix2d cross = e_h * e_g.transpose();
  out.hessian = 2.0 * (phi.h + phi.g) * Eigen::Matrix2d::Identity() +
                4.0 * (phi.hh * e_h * e_h.transpose() + phi.hg * (cross + cross.transpose()) +
                       phi.gg * e_g * e_g.transpose());
  return out;
}

struct Distances {
  Eigen::Vector2d e_h, e_g;
  double d_h, d_g;
};

Distances MakeDistances(const Eigen::Vector2d& p, const StageCostInput& in) {
  Distances d;
  d.e_h = p - in.viewpoint;
  d.e_g = p - in.goal;
  d.d_h = d.e_h.squaredNorm();
  d.d_g = d.e_g.squaredNorm();
  return d;
}

Partials HumanPartials(const Distances& d, const Sigmoid& s) {
  // H d_h
  return {s.h * d.d_h, s.h + s.dh * d.d_h, 0.0, 2.0 * s.dh + s.ddh * d.d_h, 0.0, 0.0};
}

Partials GoalPartials(const Distances& d, const Sigmoid& s, double t_k) {
  // (1 - H + T_k) d_g
  const double w = 1.0 - s.h + t_k;
  return {w * d.d_g, -s.dh * d.d_g, w, -s.ddh * d.d_g, -s.dh, 0.0};
}

Partials ContextPartials(const Distances& d, double p_sum) {
  return {p_sum * d.d_h, p_sum, 0.0, 0.0, 0.0, 0.0};
}

Partials Sum(const Partials& a, const Partials& b) {
  return {a.value + b.value, a.h + b.h, a.g + b.g, a.hh + b.hh, a.hg + b.hg, a.gg + b.gg};
}

}  // namespace

ScalarField2 HumanCost(const Eigen::Vector2d& p, const StageCostInput& in) {
  const Distances d = MakeDistances(p, in);
  return Compose(HumanPartials(d, BalanceWeight(d.d_h, in.beta, in.c)), d.e_h, d.e_g);
}

ScalarField2 GoalCost(const Eigen::Vector2d& p, const StageCostInput& in) {
  const Distances d = MakeDistances(p, in);
  return Compose(GoalPartials(d, BalanceWeight(d.d_h, in.beta, in.c), in.t_k), d.e_h, d.e_g);
}

ScalarField2 ContextCost(const Eigen::Vector2d& p, const StageCostInput& in) {
  const Distances d = MakeDistances(p, in);
  return Compose(ContextPartials(d, in.context_sum), d.e_h, d.e_g);
}

ScalarField2 SpaceCost(const Eigen::Vector2d& p, const StageCostInput& in) {
  // w s^2 with s = rho^2 - |e|^2 > 0, e = p - X_h: grad = -4 w s e and
  // hess = 8 w e e' - 4 w s I. It is C1 at the circle, which Ipopt handles:
  // the second derivative only jumps by 8 w e e'.
  ScalarField2 out;
  const Eigen::Vector2d e = p - in.human;
  const double s = in.personal_space * in.personal_space - e.squaredNorm();
  if (s <= 0.0 || in.personal_space_weight == 0.0) return out;
  const double w = in.personal_space_weight;
  out.value = w * s * s;
  out.gradient = -4.0 * w * s * e;
  out.hessian = 8.0 * w * e * e.transpose() - 4.0 * w * s * Eigen::Matrix2d::Identity();
  return out;
}

ScalarField2 StageCost(const Eigen::Vector2d& p, const StageCostInput& in) {
  const Distances d = MakeDistances(p, in);
  const Sigmoid s = BalanceWeight(d.d_h, in.beta, in.c);
  const Partials all =
      Sum(Sum(HumanPartials(d, s), GoalPartials(d, s, in.t_k)), ContextPartials(d, in.context_sum));
  ScalarField2 out = Compose(all, d.e_h, d.e_g);
  out += SpaceCost(p, in);
  return out;
}

}  // namespace evacsim::guidance
