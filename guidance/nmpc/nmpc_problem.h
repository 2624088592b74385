// The NMPC as a nonlinear program (paper Eq. 7), apart from any solver.
//
// Variables: knots k = 0..N, each z_k = [w_k; u_k] (7 numbers), stored in
// order, so the NLP has 7 (N + 1) variables.
// Constraints, in this row order:
//   w_0 - w(0) = 0                                     5 rows
//   Hermite-Simpson defect of interval k = 0..N-1      5 rows each
//   knot ellipse  q_k(p_k) <= 1,         k = 1..N      1 row each
//   midpoint ellipse q(p_c,k) <= 1,      k = 0..N-1    1 row each
// The cost sums C_human + C_goal + C_context over knots 1..N and g |u_k|^2
// over every knot (Eq. 7a).
//
// Ellipse rule: knot k is held in the current ellipse for k < s and in the
// next ellipse for k >= s; the midpoint of interval k (from knot k to k + 1)
// goes with its start knot k, and knot 0, the agent, with the current one.
// The switch step s (>= 1) is the first knot of the warm start that lies
// inside the next ellipse, or N + 1 if none does (ChooseSwitchStep).
// Tying the midpoint to the start knot keeps the assignment consistent as the
// horizon recedes: when s drops to 1, the stretch just ahead of the agent
// stays in the ellipse that holds the agent, instead of having to be inside
// the next ellipse a few centimetres away.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "guidance/mapping/ellipse.h"
#include "guidance/nmpc/nmpc_params.h"
#include "guidance/nmpc/stage_cost.h"
#include "guidance/nmpc/unicycle.h"

namespace evacsim::guidance {

// Everything that changes from one solve to the next.
struct NmpcInput {
  unicycle::State initial = unicycle::State::Zero();  // w(0)
  Eigen::Vector2d human = Eigen::Vector2d::Zero();    // X_h (last known)
  double human_yaw = 0.0;                             // theta_human
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();     // X_g, the sequential goal
  Ellipse current;                                    // holds the agent now
  Ellipse next;                                       // the next one on the route
  double context_sum = 0.0;                           // sum of P_context within R
  // The agent has lost line of sight to the human. It then retracts: the
  // goal (set by RouteFollower on the way back along the route to
  // rejoin_point, where the agent last had a clear view of the human) is also
  // the viewpoint until sight is regained. The paper's agent "retracts to the
  // last known target location" (Sec. IV-B); pulling at a point behind the
  // corner that hid the human would pin the agent against its ellipse, and
  // hovering at the viewpoint of a stale pose can leave the pair unseen.
  bool human_lost = false;
  Eigen::Vector2d rejoin_point = Eigen::Vector2d::Zero();
  // How far the human's sight reaches along its heading before a wall (less
  // a margin); the viewpoint is held at min(r, viewpoint_reach). With r fixed,
  // a person facing the UAV across an inner corner puts X_h* inside the wall:
  // the agent cannot get near it, H stays at 1, the goal pull is lost, and
  // the agent stays pinned within the person's stop distance. Infinity: no
  // wall is known (the paper's Eq. 1 as written).
  double viewpoint_reach = std::numeric_limits<double>::infinity();
  // Ours (DeadlockWatch, DESIGN.md "Breaking a deadlock"): the agent and the
  // person have stood still together. The person's personal space is off, so
  // that the agent may pass close by (it flies above head height; the
  // personal space is a comfort term), and Guide brings a planned switch into
  // the next ellipse forward by a knot a solve.
  bool breaking_deadlock = false;
};

// X_h* (Eq. 1) at min(r, input.viewpoint_reach); the goal while the human is
// lost.
Eigen::Vector2d ViewpointOf(const NmpcInput& input, double r);

// Empty when the input can be solved; otherwise a one-line reason naming the
// offending field. Allocates only on failure.
std::string CheckInput(const NmpcInput& input);

class NmpcProblem {
 public:
  static constexpr double kInfinity = 1e20;  // Ipopt treats >= 1e19 as no bound

  explicit NmpcProblem(const NmpcParams& params);  // throws on bad params

  const NmpcParams& params() const { return params_; }
  int steps() const { return params_.steps; }
  int num_variables() const { return unicycle::kNz * (steps() + 1); }
  int num_constraints() const { return unicycle::kNx * (steps() + 1) + 2 * steps(); }
  static int KnotOffset(int k) { return unicycle::kNz * k; }
  int KnotEllipseRow(int k) const { return unicycle::kNx * (steps() + 1) + k - 1; }
  int MidpointEllipseRow(int k) const { return unicycle::kNx * (steps() + 1) + steps() + k; }

  // Does not allocate. The input must pass CheckInput.
  void SetInput(const NmpcInput& input, int switch_step);
  const NmpcInput& input() const { return input_; }
  int switch_step() const { return switch_step_; }
  // The ellipse that holds knot k (0..N) and the midpoint after it.
  const Ellipse& ActiveEllipse(int k) const {
    return k < switch_step_ ? input_.current : input_.next;
  }
  int ChooseSwitchStep(const Ellipse& next, const double* z_warm) const;

  void VariableBounds(double* lower, double* upper) const;
  void ConstraintBounds(double* lower, double* upper) const;

  double Objective(const double* z) const;
  void ObjectiveGradient(const double* z, double* gradient) const;
  void Constraints(const double* z, double* g) const;

  // Constraint Jacobian and Lagrangian Hessian (lower triangle) in triplet
  // form. The patterns are structural: every entry can be non-zero.
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  void JacobianValues(const double* z, double* values) const;
  const std::vector<int>& hessian_rows() const { return hess_rows_; }
  const std::vector<int>& hessian_cols() const { return hess_cols_; }
  // obj_factor * Hess(f) + sum_i lambda_i Hess(g_i).
  void HessianValues(const double* z, double obj_factor, const double* lambda,
                     double* values) const;
  // Both at the same point, for less than the two apart.
  void JacobianAndHessianValues(const double* z, double obj_factor, const double* lambda,
                                double* jacobian, double* hessian) const;

  // Reads of a primal vector.
  unicycle::State StateAt(const double* z, int k) const;
  unicycle::Control ControlAt(const double* z, int k) const;
  // The cubic state interpolant at the midpoint of interval k (k to k + 1).
  unicycle::State MidpointState(const double* z, int k) const;

 private:
  // Entries of a local block: (row, col) of the local matrix and the index of
  // the global triplet that receives it.
  struct Entry {
    int local_row, local_col, global;
  };
  // The Jacobian and the Hessian values, either of them left out when null.
  void Evaluate(const double* z, double obj_factor, const double* lambda, double* jacobian,
                double* hessian) const;
  void BuildJacobianPattern();
  void BuildHessianPattern();
  double StepWeight(int k) const;     // T_k
  StageCostInput StageInput() const;  // t_k left at 0

  NmpcParams params_;
  double h_;
  NmpcInput input_;
  int switch_step_;
  Eigen::Vector2d viewpoint_;

  std::vector<int> jac_rows_, jac_cols_;
  std::vector<Entry> jac_defect_;    // local (row 0..4, col 0..13) of interval 0
  std::vector<Entry> jac_midpoint_;  // local (0, col 0..13) of interval 0
  int jac_knot_begin_ = 0;           // triplets of the knot ellipse rows
  int jac_defect_begin_ = 0;
  int jac_midpoint_begin_ = 0;

  std::vector<int> hess_rows_, hess_cols_;
  // Per interval: defect and midpoint blocks (local 14x14). Per knot: the
  // position block (x, y) and the two control diagonals.
  std::vector<Entry> hess_interval_;  // all intervals, flattened
  int hess_interval_stride_ = 0;
  std::vector<int> hess_position_;  // 3 per knot: (x,x) (y,x) (y,y)
  std::vector<int> hess_control_;   // 2 per knot: (a,a) (alpha,alpha)
};

}  // namespace evacsim::guidance
