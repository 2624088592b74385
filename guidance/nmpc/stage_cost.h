// The paper's position cost at one horizon step (Eq. 1-6), with exact first
// and second derivatives with respect to the agent position X_a.
//   d_human = |X_a - X_h*|^2,  d_goal = |X_a - X_g|^2
//   H       = 1 / (1 + exp(-beta d_human + c))
//   C_human = H d_human
//   C_goal  = (1 - H + T_k) d_goal,  T_k = 1 - gamma^k
//   C_context = d_human * sum(P_i)
// and one term of ours, not the paper's:
//   C_space   = w max(0, rho^2 - |X_a - X_h|^2)^2
#pragma once

#include <Eigen/Core>

namespace evacsim::guidance {

struct ScalarField2 {
  double value = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();

  ScalarField2& operator+=(const ScalarField2& o) {
    value += o.value;
    gradient += o.gradient;
    hessian += o.hessian;
    return *this;
  }
};

// X_h* = X_h + r [cos(theta_h), sin(theta_h)] (Eq. 1).
Eigen::Vector2d Viewpoint(const Eigen::Vector2d& human, double human_yaw, double r);

// The balancing weight H as a function of d_human (Eq. 2), and its first and
// second derivatives with respect to d_human.
struct Sigmoid {
  double h, dh, ddh;
};
Sigmoid BalanceWeight(double d_human, double beta, double c);

struct StageCostInput {
  Eigen::Vector2d viewpoint;  // X_h*
  Eigen::Vector2d goal;       // X_g, the current sequential goal
  double beta = 4.0;
  double c = 4.0;
  double t_k = 0.0;          // 1 - gamma^k
  double context_sum = 0.0;  // sum of P_i of the turning points within R
  // The person's personal space: a disc of radius rho around X_h that the
  // agent is kept out of by a smooth penalty of weight w (0: off). The
  // paper's person stands still while the guide is within 1 m, and nothing in
  // Eq. 1-6 keeps the guide out of that circle: where the viewpoint is clipped
  // by a wall to within 1 m, or the goal is near, the guide hovers there and
  // the pair never moves again.
  Eigen::Vector2d human = Eigen::Vector2d::Zero();  // X_h
  double personal_space = 0.0;                      // rho, m
  double personal_space_weight = 0.0;               // w
};

ScalarField2 HumanCost(const Eigen::Vector2d& p, const StageCostInput& in);
ScalarField2 GoalCost(const Eigen::Vector2d& p, const StageCostInput& in);
ScalarField2 ContextCost(const Eigen::Vector2d& p, const StageCostInput& in);
ScalarField2 SpaceCost(const Eigen::Vector2d& p, const StageCostInput& in);
// The sum of the four, with H computed once.
ScalarField2 StageCost(const Eigen::Vector2d& p, const StageCostInput& in);

}  // namespace evacsim::guidance
