#include "guidance/nmpc/nmpc_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "guidance/nmpc/stage_cost.h"

namespace evacsim::guidance {

using unicycle::Control;
using unicycle::Knot;
using unicycle::kNu;
using unicycle::kNx;
using unicycle::kNz;
using unicycle::State;

namespace {

constexpr int kNl = 2 * kNz;  // local variables of one interval: [z_k; z_k+1]
using LocalRow = Eigen::Matrix<double, 1, kNl>;
using LocalJac = Eigen::Matrix<double, kNx, kNl>;
using LocalHess = Eigen::Matrix<double, kNl, kNl>;

// Local indices (0..13) of the interval variables.
enum Local { kX0 = 0, kY0, kTh0, kV0, kOm0, kA0, kAl0, kX1, kY1, kTh1, kV1, kOm1, kA1, kAl1 };

// Structural columns of each defect row: x and y depend on the position,
// heading and speed at both ends and, through the midpoint, on omega and a;
// theta, v and omega are linear.
const std::array<std::vector<int>, kNx> kDefectColumns = {{
    {kX0, kTh0, kV0, kOm0, kA0, kX1, kTh1, kV1, kOm1, kA1},
    {kY0, kTh0, kV0, kOm0, kA0, kY1, kTh1, kV1, kOm1, kA1},
    {kTh0, kOm0, kAl0, kTh1, kOm1, kAl1},
    {kV0, kA0, kV1, kA1},
    {kOm0, kAl0, kOm1, kAl1},
}};
// The midpoint position depends on x, y, theta and v at both ends.
const std::vector<int> kMidpointColumns = {kX0, kY0, kTh0, kV0, kX1, kY1, kTh1, kV1};

// The defect Hessian: the heading group (theta, omega: through theta_c) with
// itself and with the speed group (v, a: through v_c). v_c * cos(theta_c) is
// linear in v_c, so speed-with-speed is structurally zero.
bool DefectHessianEntry(int i, int j) {
  auto heading = [](int l) { return l == kTh0 || l == kOm0 || l == kTh1 || l == kOm1; };
  auto speed = [](int l) { return l == kV0 || l == kA0 || l == kV1 || l == kA1; };
  return (heading(i) && (heading(j) || speed(j))) || (speed(i) && heading(j));
}

bool MidpointHessianEntry(int i, int j) {
  auto in = [](int l) {
    return std::find(kMidpointColumns.begin(), kMidpointColumns.end(), l) != kMidpointColumns.end();
  };
  return in(i) && in(j);
}

Knot KnotAt(const double* z, int k) {
  return Eigen::Map<const Knot>(z + kNz * k);
}

// The Hermite-Simpson midpoint of one interval and its derivatives.
struct Midpoint {
  Knot z0, z1, zc;
  State f0, f1, fc;
  unicycle::Jacobian j0, j1, jc;
  Eigen::Matrix<double, kNz, kNl> dzc;  // d z_c / d [z0; z1]
};

Midpoint MakeMidpoint(const Knot& z0, const Knot& z1, double h) {
  Midpoint m;
  m.z0 = z0;
  m.z1 = z1;
  unicycle::DynamicsWithJacobian(z0, &m.f0, &m.j0);
  unicycle::DynamicsWithJacobian(z1, &m.f1, &m.j1);
  // Cubic state: w_c = (w0 + w1) / 2 + h / 8 (f0 - f1); linear control.
  m.zc.head<kNx>() = 0.5 * (z0.head<kNx>() + z1.head<kNx>()) + h / 8.0 * (m.f0 - m.f1);
  m.zc.tail<kNu>() = 0.5 * (z0.tail<kNu>() + z1.tail<kNu>());
  unicycle::DynamicsWithJacobian(m.zc, &m.fc, &m.jc);
  m.dzc.setZero();
  m.dzc.block<kNz, kNz>(0, 0).diagonal().setConstant(0.5);
  m.dzc.block<kNz, kNz>(0, kNz).diagonal().setConstant(0.5);
  m.dzc.block<kNx, kNz>(0, 0) += h / 8.0 * m.j0;
  m.dzc.block<kNx, kNz>(0, kNz) -= h / 8.0 * m.j1;
  return m;
}

// Defect  w1 - w0 - h/6 (f0 + 4 f_c + f1): the midpoint collocation condition
// dw/dt(t_c) = f(w_c, u_c) of the cubic, multiplied by 2h/3 so that it is in
// units of the state.
State Defect(const Midpoint& m, double h) {
  return m.z1.head<kNx>() - m.z0.head<kNx>() - h / 6.0 * (m.f0 + 4.0 * m.fc + m.f1);
}

LocalJac DefectJacobian(const Midpoint& m, double h) {
  LocalJac d = LocalJac::Zero();
  d.block<kNx, kNx>(0, 0) = -Eigen::Matrix<double, kNx, kNx>::Identity();
  d.block<kNx, kNx>(0, kNz) = Eigen::Matrix<double, kNx, kNx>::Identity();
  d.block<kNx, kNz>(0, 0) -= h / 6.0 * m.j0;
  d.block<kNx, kNz>(0, kNz) -= h / 6.0 * m.j1;
  d -= 4.0 * h / 6.0 * m.jc.lazyProduct(m.dzc);  // lazy: no GEMM set-up for 5 x 7 x 14
  return d;
}

LocalRow MidpointEllipseJacobian(const Midpoint& m, const Ellipse& e) {
  return e.LevelGradient(m.zc.head<2>()).transpose() * m.dzc.topRows<2>();
}

// The Hessian of one interval's share of the Lagrangian: the defect rows
// with multipliers lambda and the midpoint ellipse row with mu,
//   lambda' d^2 Defect + mu d^2 q(p_c).
// The midpoint state w_c = (w0 + w1)/2 + h/8 (f0 - f1) has curvature only
// through f0 and f1, and f is non-zero only in (theta, v)
// (WeightedDynamicsHessian, linear in its weights): the knots' own blocks
// are each one WeightedDynamicsHessian with the weights summed. What passes
// through w_c is R' M R over the rows x, y, theta, v of d w_c / d[z0; z1],
// with M holding the curvature of f(w_c) and of q. Summing first keeps this
// to one small product per interval.
LocalHess IntervalHessian(const Midpoint& m, const State& lambda, double mu, const Ellipse& e,
                          double h) {
  using unicycle::kTheta;
  using unicycle::kV;
  // Defect = w1 - w0 - h/6 (f0 + 4 f_c + f1): f_c's first derivatives
  // weight the midpoint's curvature (nu), q's gradient the ellipse's.
  const State nu = m.jc.leftCols<kNx>().transpose() * lambda;
  State nu_q = State::Zero();
  nu_q.head<2>() = e.LevelGradient(m.zc.head<2>());
  const State w0 = -h / 6.0 * lambda - h * h / 12.0 * nu + mu * h / 8.0 * nu_q;
  const State w1 = -h / 6.0 * lambda + h * h / 12.0 * nu - mu * h / 8.0 * nu_q;
  LocalHess out = LocalHess::Zero();
  out.block<kNz, kNz>(0, 0) = unicycle::WeightedDynamicsHessian(m.z0, w0);
  out.block<kNz, kNz>(kNz, kNz) = unicycle::WeightedDynamicsHessian(m.z1, w1);
  const unicycle::KnotMatrix hc = unicycle::WeightedDynamicsHessian(m.zc, lambda);
  Eigen::Matrix<double, 4, kNl> r;  // rows x, y, theta, v of d w_c / d[z0; z1]
  r.topRows<2>() = m.dzc.topRows<2>();
  r.row(2) = m.dzc.row(kTheta);
  r.row(3) = m.dzc.row(kV);
  Eigen::Matrix4d mm = Eigen::Matrix4d::Zero();
  mm.topLeftCorner<2, 2>() = 2.0 * mu * e.shape;
  mm(2, 2) = -4.0 * h / 6.0 * hc(kTheta, kTheta);
  mm(2, 3) = mm(3, 2) = -4.0 * h / 6.0 * hc(kTheta, kV);
  out.noalias() += r.transpose().lazyProduct(mm * r);
  return out;
}

}  // namespace

Eigen::Vector2d ViewpointOf(const NmpcInput& in, double r) {
  return in.human_lost ? in.goal
                       : Viewpoint(in.human, in.human_yaw, std::min(r, in.viewpoint_reach));
}

std::string CheckInput(const NmpcInput& in) {
  if (!in.initial.allFinite()) return "NMPC input initial state is not finite";
  if (!in.human.allFinite() || !std::isfinite(in.human_yaw)) {
    return "NMPC input human pose is not finite";
  }
  if (!in.goal.allFinite()) return "NMPC input goal is not finite";
  if (in.human_lost && !in.rejoin_point.allFinite()) {
    return "NMPC input rejoin_point is not finite";
  }
  if (std::isnan(in.viewpoint_reach) || in.viewpoint_reach < 0.0) {
    return "NMPC input viewpoint_reach must be >= 0";
  }
  if (!std::isfinite(in.context_sum) || in.context_sum < 0.0) {
    return "NMPC input context_sum must be finite and >= 0";
  }
  for (const auto& [e, name] : {std::pair{&in.current, "current"}, std::pair{&in.next, "next"}}) {
    if (IsWellFormed(*e)) continue;  // the message below is built only on failure
    try {
      ValidateEllipse(*e, std::string("NMPC input ellipse ") + name);
    } catch (const std::invalid_argument& err) {
      return err.what();
    }
  }
  return {};
}

NmpcProblem::NmpcProblem(const NmpcParams& params)
    : params_(params), switch_step_(params.steps + 1) {
  params_.Validate();
  h_ = params_.step_s();
  BuildJacobianPattern();
  BuildHessianPattern();
  SetInput(input_, switch_step_);
}

void NmpcProblem::SetInput(const NmpcInput& input, int switch_step) {
  input_ = input;
  switch_step_ = std::clamp(switch_step, 1, steps() + 1);
  viewpoint_ = ViewpointOf(input_, params_.viewpoint_distance);
}

int NmpcProblem::ChooseSwitchStep(const Ellipse& next, const double* z_warm) const {
  for (int k = 1; k <= steps(); ++k) {
    if (next.Contains(Eigen::Map<const Eigen::Vector2d>(z_warm + KnotOffset(k)))) return k;
  }
  return steps() + 1;
}

StageCostInput NmpcProblem::StageInput() const {
  StageCostInput in;
  in.viewpoint = viewpoint_;
  in.goal = input_.goal;
  in.beta = params_.beta;
  in.c = params_.c;
  in.context_sum = input_.context_sum;
  in.human = input_.human;
  in.personal_space = params_.personal_space;
  in.personal_space_weight = input_.breaking_deadlock ? 0.0 : params_.personal_space_weight;
  return in;
}

double NmpcProblem::StepWeight(int k) const {
  return 1.0 - std::pow(params_.gamma, k);
}

void NmpcProblem::VariableBounds(double* lo, double* hi) const {
  const UnicycleBounds& b = params_.bounds;
  for (int k = 0; k <= steps(); ++k) {
    double* l = lo + KnotOffset(k);
    double* u = hi + KnotOffset(k);
    std::fill(l, l + kNx, -kInfinity);
    std::fill(u, u + kNx, kInfinity);
    // w_0 is fixed by its equality constraint; bounding it too would make a
    // measured state slightly outside W infeasible.
    if (k > 0) {
      l[unicycle::kV] = b.v_min;
      u[unicycle::kV] = b.v_max;
      l[unicycle::kOmega] = -b.omega_max;
      u[unicycle::kOmega] = b.omega_max;
    }
    l[kNx + unicycle::kA] = -b.a_max;
    u[kNx + unicycle::kA] = b.a_max;
    l[kNx + unicycle::kAlpha] = -b.alpha_max;
    u[kNx + unicycle::kAlpha] = b.alpha_max;
  }
}

void NmpcProblem::ConstraintBounds(double* lo, double* hi) const {
  const int equalities = kNx * (steps() + 1);
  std::fill(lo, lo + equalities, 0.0);
  std::fill(hi, hi + equalities, 0.0);
  std::fill(lo + equalities, lo + num_constraints(), -kInfinity);
  std::fill(hi + equalities, hi + num_constraints(), 1.0);
}

double NmpcProblem::Objective(const double* z) const {
  StageCostInput in = StageInput();
  double f = 0.0;
  for (int k = 0; k <= steps(); ++k) {
    const Knot zk = KnotAt(z, k);
    f += params_.control_weight * zk.tail<kNu>().squaredNorm();
    if (k == 0) continue;
    in.t_k = StepWeight(k);
    f += StageCost(zk.head<2>(), in).value;
  }
  return f;
}

void NmpcProblem::ObjectiveGradient(const double* z, double* grad) const {
  StageCostInput in = StageInput();
  std::fill(grad, grad + num_variables(), 0.0);
  for (int k = 0; k <= steps(); ++k) {
    const Knot zk = KnotAt(z, k);
    double* g = grad + KnotOffset(k);
    Eigen::Map<Control>{g + kNx} = 2.0 * params_.control_weight * zk.tail<kNu>();
    if (k == 0) continue;
    in.t_k = StepWeight(k);
    Eigen::Map<Eigen::Vector2d>{g} = StageCost(zk.head<2>(), in).gradient;
  }
}

void NmpcProblem::Constraints(const double* z, double* g) const {
  Eigen::Map<State>{g} = StateAt(z, 0) - input_.initial;
  for (int k = 0; k < steps(); ++k) {
    const Midpoint m = MakeMidpoint(KnotAt(z, k), KnotAt(z, k + 1), h_);
    Eigen::Map<State>{g + kNx * (k + 1)} = Defect(m, h_);
    g[MidpointEllipseRow(k)] = ActiveEllipse(k).Level(m.zc.head<2>());
    g[KnotEllipseRow(k + 1)] = ActiveEllipse(k + 1).Level(m.z1.head<2>());
  }
}

void NmpcProblem::BuildJacobianPattern() {
  jac_rows_.clear();
  jac_cols_.clear();
  auto add = [this](int row, int col) {
    jac_rows_.push_back(row);
    jac_cols_.push_back(col);
    return static_cast<int>(jac_rows_.size()) - 1;
  };
  for (int i = 0; i < kNx; ++i) add(i, i);
  jac_defect_begin_ = static_cast<int>(jac_rows_.size());
  jac_defect_.clear();
  for (int k = 0; k < steps(); ++k) {
    for (int i = 0; i < kNx; ++i) {
      for (int col : kDefectColumns[i]) {
        const int idx = add(kNx * (k + 1) + i, KnotOffset(k) + col);
        if (k == 0) jac_defect_.push_back({i, col, idx - jac_defect_begin_});
      }
    }
  }
  jac_knot_begin_ = static_cast<int>(jac_rows_.size());
  for (int k = 1; k <= steps(); ++k) {
    add(KnotEllipseRow(k), KnotOffset(k) + unicycle::kX);
    add(KnotEllipseRow(k), KnotOffset(k) + unicycle::kY);
  }
  jac_midpoint_begin_ = static_cast<int>(jac_rows_.size());
  jac_midpoint_.clear();
  for (int k = 0; k < steps(); ++k) {
    for (int col : kMidpointColumns) {
      const int idx = add(MidpointEllipseRow(k), KnotOffset(k) + col);
      if (k == 0) jac_midpoint_.push_back({0, col, idx - jac_midpoint_begin_});
    }
  }
}

void NmpcProblem::BuildHessianPattern() {
  std::map<std::pair<int, int>, int> index;  // (row, col), row >= col
  hess_rows_.clear();
  hess_cols_.clear();
  auto at = [&](int r, int c) {
    if (r < c) std::swap(r, c);
    auto [it, inserted] = index.emplace(std::make_pair(r, c), static_cast<int>(hess_rows_.size()));
    if (inserted) {
      hess_rows_.push_back(r);
      hess_cols_.push_back(c);
    }
    return it->second;
  };
  hess_position_.clear();
  hess_control_.clear();
  for (int k = 0; k <= steps(); ++k) {
    const int o = KnotOffset(k);
    if (k > 0) {
      hess_position_.push_back(at(o + unicycle::kX, o + unicycle::kX));
      hess_position_.push_back(at(o + unicycle::kY, o + unicycle::kX));
      hess_position_.push_back(at(o + unicycle::kY, o + unicycle::kY));
    }
    hess_control_.push_back(at(o + kNx + unicycle::kA, o + kNx + unicycle::kA));
    hess_control_.push_back(at(o + kNx + unicycle::kAlpha, o + kNx + unicycle::kAlpha));
  }
  hess_interval_.clear();
  for (int k = 0; k < steps(); ++k) {
    const int base = static_cast<int>(hess_interval_.size());
    for (int i = 0; i < kNl; ++i) {
      for (int j = 0; j <= i; ++j) {
        if (DefectHessianEntry(i, j) || MidpointHessianEntry(i, j)) {
          hess_interval_.push_back({i, j, at(KnotOffset(k) + i, KnotOffset(k) + j)});
        }
      }
    }
    hess_interval_stride_ = static_cast<int>(hess_interval_.size()) - base;
  }
}

void NmpcProblem::JacobianValues(const double* z, double* values) const {
  Evaluate(z, 0.0, nullptr, values, nullptr);
}

void NmpcProblem::HessianValues(const double* z, double obj_factor, const double* lambda,
                                double* values) const {
  Evaluate(z, obj_factor, lambda, nullptr, values);
}

void NmpcProblem::JacobianAndHessianValues(const double* z, double obj_factor, const double* lambda,
                                           double* jacobian, double* hessian) const {
  Evaluate(z, obj_factor, lambda, jacobian, hessian);
}

void NmpcProblem::Evaluate(const double* z, double obj_factor, const double* lambda,
                           double* jacobian, double* hessian) const {
  if (jacobian != nullptr) std::fill(jacobian, jacobian + kNx, 1.0);
  if (hessian != nullptr) {
    std::fill(hessian, hessian + hess_rows_.size(), 0.0);
    StageCostInput in = StageInput();
    for (int k = 0; k <= steps(); ++k) {
      const double g2 = obj_factor * 2.0 * params_.control_weight;
      hessian[hess_control_[2 * k]] += g2;
      hessian[hess_control_[2 * k + 1]] += g2;
      if (k == 0) continue;
      in.t_k = StepWeight(k);
      const Eigen::Vector2d p = KnotAt(z, k).head<2>();
      Eigen::Matrix2d hp = obj_factor * StageCost(p, in).hessian;
      hp += lambda[KnotEllipseRow(k)] * 2.0 * ActiveEllipse(k).shape;
      const int* idx = &hess_position_[3 * (k - 1)];
      hessian[idx[0]] += hp(0, 0);
      hessian[idx[1]] += hp(1, 0);
      hessian[idx[2]] += hp(1, 1);
    }
  }
  const int defect_stride = static_cast<int>(jac_defect_.size());
  const int midpoint_stride = static_cast<int>(jac_midpoint_.size());
  for (int k = 0; k < steps(); ++k) {
    // One midpoint for both: it is most of the cost of either.
    const Midpoint m = MakeMidpoint(KnotAt(z, k), KnotAt(z, k + 1), h_);
    if (jacobian != nullptr) {
      const LocalJac d = DefectJacobian(m, h_);
      double* out = jacobian + jac_defect_begin_ + k * defect_stride;
      for (const Entry& e : jac_defect_) out[e.global] = d(e.local_row, e.local_col);
      const LocalRow r = MidpointEllipseJacobian(m, ActiveEllipse(k));
      out = jacobian + jac_midpoint_begin_ + k * midpoint_stride;
      for (const Entry& e : jac_midpoint_) out[e.global] = r(e.local_col);
      const Eigen::Vector2d grad = ActiveEllipse(k + 1).LevelGradient(m.z1.head<2>());
      jacobian[jac_knot_begin_ + 2 * k] = grad.x();
      jacobian[jac_knot_begin_ + 2 * k + 1] = grad.y();
    }
    if (hessian != nullptr) {
      const LocalHess hl = IntervalHessian(m, Eigen::Map<const State>(lambda + kNx * (k + 1)),
                                           lambda[MidpointEllipseRow(k)], ActiveEllipse(k), h_);
      const Entry* e = hess_interval_.data() + k * hess_interval_stride_;
      for (int i = 0; i < hess_interval_stride_; ++i) {
        hessian[e[i].global] += hl(e[i].local_row, e[i].local_col);
      }
    }
  }
}

State NmpcProblem::StateAt(const double* z, int k) const {
  return Eigen::Map<const State>(z + KnotOffset(k));
}

Control NmpcProblem::ControlAt(const double* z, int k) const {
  return Eigen::Map<const Control>(z + KnotOffset(k) + kNx);
}

State NmpcProblem::MidpointState(const double* z, int k) const {
  return MakeMidpoint(KnotAt(z, k), KnotAt(z, k + 1), h_).zc.head<kNx>();
}

}  // namespace evacsim::guidance
