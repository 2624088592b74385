// The NLP transcription: values against an independent implementation of the
// Hermite-Simpson formulas, every derivative against dense central finite
// differences, and the exactness of the declared sparsity patterns.
#include "guidance/nmpc/nmpc_problem.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "guidance/nmpc/stage_cost.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

using unicycle::kNu;
using unicycle::kNx;
using unicycle::kNz;

constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 1e-6;  // central-difference step

// Distinct, rotated current and next ellipses (so that every cross term of
// the ellipse Hessians is non-zero), and a context term.
NmpcInput RandomInput(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.05, 1.0);
  NmpcInput in;
  in.initial << 0.5 * u(rng), 0.5 * u(rng), kPi * u(rng), 1.0 + 0.5 * u(rng), 0.5 * u(rng);
  in.human = {-1.5 + 0.5 * u(rng), 0.5 * u(rng)};
  in.human_yaw = 0.5 * u(rng);
  in.goal = {4.0 + u(rng), 2.0 + u(rng)};
  in.current = EllipseFromAxes({0.0, 0.0}, 5.0, 2.0, 0.3);
  in.next = EllipseFromAxes({5.0, 3.0}, 2.0, 6.0, -0.4);
  in.context_sum = 0.6 * pos(rng);
  return in;
}

// A random primal point with non-zero speeds, headings, turn rates and
// controls at every knot.
Eigen::VectorXd RandomZ(const NmpcProblem& problem, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd z(problem.num_variables());
  for (int k = 0; k <= problem.steps(); ++k) {
    double* w = z.data() + NmpcProblem::KnotOffset(k);
    w[unicycle::kX] = 0.5 * k + u(rng);
    w[unicycle::kY] = 0.3 * k + u(rng);
    w[unicycle::kTheta] = kPi * u(rng);
    w[unicycle::kV] = 1.0 + 0.8 * u(rng);
    w[unicycle::kOmega] = u(rng);
    w[kNx + unicycle::kA] = u(rng);
    w[kNx + unicycle::kAlpha] = u(rng);
  }
  return z;
}

// Multipliers of random sign and magnitude in [0.2, 2]: clearly non-zero and
// distinct, so that no Hessian entry cancels by accident.
Eigen::VectorXd RandomVector(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> magnitude(0.2, 2.0);
  std::bernoulli_distribution negative(0.5);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = (negative(rng) ? -1.0 : 1.0) * magnitude(rng);
  return v;
}

double Objective(const NmpcProblem& p, const Eigen::VectorXd& z) {
  return p.Objective(z.data());
}

Eigen::VectorXd Gradient(const NmpcProblem& p, const Eigen::VectorXd& z) {
  Eigen::VectorXd g(p.num_variables());
  p.ObjectiveGradient(z.data(), g.data());
  return g;
}

Eigen::VectorXd Constraints(const NmpcProblem& p, const Eigen::VectorXd& z) {
  Eigen::VectorXd g(p.num_constraints());
  p.Constraints(z.data(), g.data());
  return g;
}

Eigen::VectorXd JacobianValues(const NmpcProblem& p, const Eigen::VectorXd& z) {
  Eigen::VectorXd v(p.jacobian_rows().size());
  p.JacobianValues(z.data(), v.data());
  return v;
}

Eigen::VectorXd HessianValues(const NmpcProblem& p, const Eigen::VectorXd& z, double sigma,
                              const Eigen::VectorXd& lambda) {
  Eigen::VectorXd v(p.hessian_rows().size());
  p.HessianValues(z.data(), sigma, lambda.data(), v.data());
  return v;
}

Eigen::MatrixXd DenseJacobian(const NmpcProblem& p, const Eigen::VectorXd& z) {
  const Eigen::VectorXd v = JacobianValues(p, z);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(p.num_constraints(), p.num_variables());
  for (size_t i = 0; i < p.jacobian_rows().size(); ++i) {
    j(p.jacobian_rows()[i], p.jacobian_cols()[i]) += v[i];
  }
  return j;
}

// The full symmetric matrix from the lower-triangle triplets.
Eigen::MatrixXd DenseHessian(const NmpcProblem& p, const Eigen::VectorXd& z, double sigma,
                             const Eigen::VectorXd& lambda) {
  const Eigen::VectorXd v = HessianValues(p, z, sigma, lambda);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p.num_variables(), p.num_variables());
  for (size_t i = 0; i < p.hessian_rows().size(); ++i) {
    const int r = p.hessian_rows()[i], c = p.hessian_cols()[i];
    h(r, c) += v[i];
    if (r != c) h(c, r) += v[i];
  }
  return h;
}

// sigma grad f + J^T lambda, from the analytic first derivatives.
Eigen::VectorXd LagrangianGradient(const NmpcProblem& p, const Eigen::VectorXd& z, double sigma,
                                   const Eigen::VectorXd& lambda) {
  Eigen::VectorXd g = sigma * Gradient(p, z);
  const Eigen::VectorXd jv = JacobianValues(p, z);
  for (size_t i = 0; i < p.jacobian_rows().size(); ++i) {
    g[p.jacobian_cols()[i]] += jv[i] * lambda[p.jacobian_rows()[i]];
  }
  return g;
}

Eigen::VectorXd FdGradient(const NmpcProblem& p, const Eigen::VectorXd& z) {
  Eigen::VectorXd g(p.num_variables());
  for (int i = 0; i < p.num_variables(); ++i) {
    Eigen::VectorXd lo = z, hi = z;
    lo[i] -= kStep;
    hi[i] += kStep;
    g[i] = (Objective(p, hi) - Objective(p, lo)) / (2.0 * kStep);
  }
  return g;
}

Eigen::MatrixXd FdJacobian(const NmpcProblem& p, const Eigen::VectorXd& z) {
  Eigen::MatrixXd j(p.num_constraints(), p.num_variables());
  for (int i = 0; i < p.num_variables(); ++i) {
    Eigen::VectorXd lo = z, hi = z;
    lo[i] -= kStep;
    hi[i] += kStep;
    j.col(i) = (Constraints(p, hi) - Constraints(p, lo)) / (2.0 * kStep);
  }
  return j;
}

Eigen::MatrixXd FdHessian(const NmpcProblem& p, const Eigen::VectorXd& z, double sigma,
                          const Eigen::VectorXd& lambda) {
  Eigen::MatrixXd h(p.num_variables(), p.num_variables());
  for (int i = 0; i < p.num_variables(); ++i) {
    Eigen::VectorXd lo = z, hi = z;
    lo[i] -= kStep;
    hi[i] += kStep;
    h.col(i) =
        (LagrangianGradient(p, hi, sigma, lambda) - LagrangianGradient(p, lo, sigma, lambda)) /
        (2.0 * kStep);
  }
  return h;
}

// Entry-wise |a - b| <= rel max(1, |a|, |b|); lists the first mismatches.
::testing::AssertionResult MatricesClose(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd,
                                         double rel = 1e-5) {
  if (analytic.rows() != fd.rows() || analytic.cols() != fd.cols()) {
    return ::testing::AssertionFailure() << "size mismatch";
  }
  int bad = 0;
  std::ostringstream msg;
  for (int r = 0; r < fd.rows(); ++r) {
    for (int c = 0; c < fd.cols(); ++c) {
      const double a = analytic(r, c), b = fd(r, c);
      if (!(std::abs(a - b) <= rel * std::max({1.0, std::abs(a), std::abs(b)}))) {
        if (bad < 12) msg << "\n  (" << r << "," << c << "): analytic " << a << ", fd " << b;
        ++bad;
      }
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " mismatching entries:" << msg.str();
}

struct RandomCase {
  explicit RandomCase(int steps, int switch_step, unsigned seed)
      : rng(seed), problem(Params(steps)) {
    input = RandomInput(rng);
    problem.SetInput(input, switch_step);
    z = RandomZ(problem, rng);
  }
  static NmpcParams Params(int steps) {
    NmpcParams p;
    p.steps = steps;
    return p;
  }
  std::mt19937 rng;
  NmpcProblem problem;
  NmpcInput input;
  Eigen::VectorXd z;
};

// --- Sizes, layout and bounds ------------------------------------------------

TEST(NmpcProblemTest, SizesAndRowLayout) {
  NmpcParams params;
  params.steps = 6;
  const NmpcProblem p(params);
  EXPECT_EQ(p.num_variables(), 7 * 7);
  EXPECT_EQ(p.num_constraints(), 5 * 7 + 2 * 6);
  EXPECT_EQ(NmpcProblem::KnotOffset(3), 21);
  EXPECT_EQ(p.KnotEllipseRow(1), 35);
  EXPECT_EQ(p.KnotEllipseRow(6), 40);
  EXPECT_EQ(p.MidpointEllipseRow(0), 41);
  EXPECT_EQ(p.MidpointEllipseRow(5), 46);
  EXPECT_EQ(p.switch_step(), 7);  // no switch by default
}

TEST(NmpcProblemTest, VariableAndConstraintBounds) {
  NmpcParams params;
  params.steps = 5;
  const NmpcProblem p(params);
  std::vector<double> lo(p.num_variables()), hi(p.num_variables());
  p.VariableBounds(lo.data(), hi.data());
  const UnicycleBounds& b = params.bounds;
  for (int k = 0; k <= p.steps(); ++k) {
    const int o = NmpcProblem::KnotOffset(k);
    for (int i : {unicycle::kX, unicycle::kY, unicycle::kTheta}) {
      EXPECT_LE(lo[o + i], -1e19);
      EXPECT_GE(hi[o + i], 1e19);
    }
    if (k == 0) {
      // w_0 is fixed by its equality row only.
      EXPECT_LE(lo[o + unicycle::kV], -1e19);
      EXPECT_GE(hi[o + unicycle::kOmega], 1e19);
    } else {
      EXPECT_EQ(lo[o + unicycle::kV], b.v_min);
      EXPECT_EQ(hi[o + unicycle::kV], b.v_max);
      EXPECT_EQ(lo[o + unicycle::kOmega], -b.omega_max);
      EXPECT_EQ(hi[o + unicycle::kOmega], b.omega_max);
    }
    EXPECT_EQ(lo[o + kNx + unicycle::kA], -b.a_max);
    EXPECT_EQ(hi[o + kNx + unicycle::kA], b.a_max);
    EXPECT_EQ(lo[o + kNx + unicycle::kAlpha], -b.alpha_max);
    EXPECT_EQ(hi[o + kNx + unicycle::kAlpha], b.alpha_max);
  }
  std::vector<double> glo(p.num_constraints()), ghi(p.num_constraints());
  p.ConstraintBounds(glo.data(), ghi.data());
  for (int r = 0; r < p.num_constraints(); ++r) {
    if (r < 5 * (p.steps() + 1)) {
      EXPECT_EQ(glo[r], 0.0) << r;
      EXPECT_EQ(ghi[r], 0.0) << r;
    } else {
      EXPECT_LE(glo[r], -1e19) << r;
      EXPECT_EQ(ghi[r], 1.0) << r;
    }
  }
}

TEST(NmpcProblemTest, SetInputClampsTheSwitchStepAndActiveEllipseFollowsIt) {
  std::mt19937 rng(3);
  NmpcParams params;
  params.steps = 6;
  NmpcProblem p(params);
  const NmpcInput in = RandomInput(rng);
  p.SetInput(in, 0);
  EXPECT_EQ(p.switch_step(), 1);
  p.SetInput(in, 100);
  EXPECT_EQ(p.switch_step(), 7);
  p.SetInput(in, 3);
  EXPECT_EQ(p.switch_step(), 3);
  for (int k = 0; k <= 6; ++k) {  // knot 0, the agent, is in the current one
    const Ellipse& e = p.ActiveEllipse(k);
    const Ellipse& want = k < 3 ? in.current : in.next;
    EXPECT_EQ(e.center, want.center) << k;
    EXPECT_EQ(e.shape, want.shape) << k;
  }
}

TEST(NmpcProblemTest, ChooseSwitchStepIsTheFirstWarmKnotInsideTheNextEllipse) {
  NmpcParams params;
  params.steps = 10;
  const NmpcProblem p(params);
  Ellipse next;
  next.center = {10.0, 0.0};
  next.shape = Eigen::Matrix2d::Identity();  // unit disc around (10, 0)
  Eigen::VectorXd z = Eigen::VectorXd::Zero(p.num_variables());
  auto put = [&](int k, double x, double y) {
    z[NmpcProblem::KnotOffset(k) + unicycle::kX] = x;
    z[NmpcProblem::KnotOffset(k) + unicycle::kY] = y;
  };
  EXPECT_EQ(p.ChooseSwitchStep(next, z.data()), 11);  // none inside: N + 1
  put(0, 10.0, 0.0);                                  // knot 0 does not count
  EXPECT_EQ(p.ChooseSwitchStep(next, z.data()), 11);
  put(7, 10.5, 0.5);
  put(9, 10.0, 0.0);
  EXPECT_EQ(p.ChooseSwitchStep(next, z.data()), 7);
  put(4, 11.0, 0.0);  // on the boundary counts as inside
  EXPECT_EQ(p.ChooseSwitchStep(next, z.data()), 4);
  put(1, 9.5, 0.0);
  EXPECT_EQ(p.ChooseSwitchStep(next, z.data()), 1);
}

// --- Values against an independent implementation -----------------------------

TEST(NmpcProblemTest, ObjectiveIsTheSumOfStageAndControlCosts) {
  RandomCase s(6, 3, 11);
  const NmpcParams& prm = s.problem.params();
  StageCostInput in;
  in.viewpoint = Viewpoint(s.input.human, s.input.human_yaw, prm.viewpoint_distance);
  in.goal = s.input.goal;
  in.beta = prm.beta;
  in.c = prm.c;
  in.context_sum = s.input.context_sum;
  double f = 0.0;
  for (int k = 0; k <= 6; ++k) {
    f += prm.control_weight * s.problem.ControlAt(s.z.data(), k).squaredNorm();
    if (k == 0) continue;
    in.t_k = 1.0 - std::pow(prm.gamma, k);
    f += StageCost(s.problem.StateAt(s.z.data(), k).head<2>(), in).value;
  }
  EXPECT_NEAR(Objective(s.problem, s.z), f, 1e-9 * std::abs(f));
}

TEST(NmpcProblemTest, ConstraintsAreHermiteSimpsonDefectsAndActiveEllipses) {
  RandomCase s(6, 3, 12);
  const NmpcProblem& p = s.problem;
  const double h = p.params().step_s();
  const Eigen::VectorXd g = Constraints(p, s.z);
  auto knot = [&](int k) { return Eigen::Map<const unicycle::Knot>(s.z.data() + 7 * k); };
  EXPECT_LT((g.head<5>() - (p.StateAt(s.z.data(), 0) - s.input.initial)).norm(), 1e-12);
  for (int k = 0; k < 6; ++k) {
    const unicycle::Knot z0 = knot(k), z1 = knot(k + 1);
    const unicycle::State f0 = unicycle::Dynamics(z0), f1 = unicycle::Dynamics(z1);
    unicycle::Knot zc;
    zc.head<kNx>() = 0.5 * (z0.head<kNx>() + z1.head<kNx>()) + h / 8.0 * (f0 - f1);
    zc.tail<kNu>() = 0.5 * (z0.tail<kNu>() + z1.tail<kNu>());
    const unicycle::State defect =
        z1.head<kNx>() - z0.head<kNx>() - h / 6.0 * (f0 + 4.0 * unicycle::Dynamics(zc) + f1);
    EXPECT_LT((g.segment<5>(5 * (k + 1)) - defect).norm(), 1e-12) << k;
    EXPECT_LT((p.MidpointState(s.z.data(), k) - zc.head<kNx>()).norm(), 1e-12) << k;
    // Knot k + 1 is in the current ellipse before the switch step 3 and in
    // the next one from it on; the midpoint of interval k goes with its
    // start knot k.
    const Ellipse& knot_ellipse = k + 1 < 3 ? s.input.current : s.input.next;
    const Ellipse& midpoint_ellipse = k < 3 ? s.input.current : s.input.next;
    EXPECT_NEAR(g[p.KnotEllipseRow(k + 1)], knot_ellipse.Level(z1.head<2>()), 1e-12) << k;
    EXPECT_NEAR(g[p.MidpointEllipseRow(k)], midpoint_ellipse.Level(zc.head<2>()), 1e-12) << k;
  }
}

TEST(NmpcProblemTest, WhenTheHumanIsLostTheGoalIsTheViewpoint) {
  RandomCase s(6, 3, 13);
  NmpcInput lost = s.input;
  lost.human_lost = true;
  lost.rejoin_point = {1.0, 1.0};
  EXPECT_EQ(CheckInput(lost), "");
  s.problem.SetInput(lost, 3);
  const NmpcParams& prm = s.problem.params();
  StageCostInput in;
  in.viewpoint = lost.goal;
  in.goal = lost.goal;
  in.beta = prm.beta;
  in.c = prm.c;
  in.context_sum = lost.context_sum;
  double f = 0.0;
  for (int k = 0; k <= 6; ++k) {
    f += prm.control_weight * s.problem.ControlAt(s.z.data(), k).squaredNorm();
    if (k == 0) continue;
    in.t_k = 1.0 - std::pow(prm.gamma, k);
    f += StageCost(s.problem.StateAt(s.z.data(), k).head<2>(), in).value;
  }
  EXPECT_NEAR(Objective(s.problem, s.z), f, 1e-9 * std::abs(f));
  lost.rejoin_point.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(CheckInput(lost).find("rejoin_point"), std::string::npos);
}

// --- The viewpoint held short of a wall (NmpcInput::viewpoint_reach) -----------

TEST(NmpcProblemTest, ViewpointOfIsTheHumanPlusTheShorterOfRAndTheReach) {
  NmpcInput in;
  in.human = {1.0, -2.0};
  in.human_yaw = kPi / 2;  // facing +y
  in.goal = {7.0, 8.0};
  const double r = 2.0;
  auto expect_at = [&](const Eigen::Vector2d& want, const char* what) {
    const Eigen::Vector2d got = ViewpointOf(in, r);
    EXPECT_NEAR(got.x(), want.x(), 1e-12) << what;
    EXPECT_NEAR(got.y(), want.y(), 1e-12) << what;
  };
  // The default reach is infinite: the paper's Eq. 1 at r.
  EXPECT_TRUE(std::isinf(NmpcInput{}.viewpoint_reach));
  EXPECT_GT(NmpcInput{}.viewpoint_reach, 0.0);
  expect_at({1.0, 0.0}, "infinite reach");
  in.viewpoint_reach = 0.5;
  expect_at({1.0, -1.5}, "reach 0.5");
  in.viewpoint_reach = 0.0;
  expect_at({1.0, -2.0}, "reach 0: the human itself");
  in.viewpoint_reach = 3.0;
  expect_at({1.0, 0.0}, "reach beyond r");
  in.viewpoint_reach = r;
  expect_at({1.0, 0.0}, "reach exactly r");
  // A turned heading: along [cos, sin] of the yaw.
  in.human_yaw = -3.0 * kPi / 4;
  in.viewpoint_reach = 1.0;
  expect_at({1.0 - std::sqrt(0.5), -2.0 - std::sqrt(0.5)}, "reach 1 at -135 deg");
  // Lost: the goal, whatever the reach.
  in.human_lost = true;
  for (double reach : {0.0, 1.0, std::numeric_limits<double>::infinity()}) {
    in.viewpoint_reach = reach;
    EXPECT_EQ(ViewpointOf(in, r), in.goal) << "lost, reach " << reach;
  }
}

// The reach only shortens r: the objective with reach 0.5 is the one with
// r = 0.5 and no wall, at the same primal point, and so are its derivatives.
TEST(NmpcProblemTest, ObjectiveWithAReachIsTheObjectiveWithThatViewpointDistance) {
  for (unsigned seed : {51u, 52u, 53u}) {
    SCOPED_TRACE(seed);
    RandomCase s(6, 3, seed);
    ASSERT_EQ(s.problem.params().viewpoint_distance, 2.0);
    NmpcInput reach = s.input;
    reach.viewpoint_reach = 0.5;
    ASSERT_EQ(CheckInput(reach), "");
    NmpcProblem clipped(s.problem.params());
    clipped.SetInput(reach, 3);
    EXPECT_EQ(clipped.input().viewpoint_reach, 0.5);

    NmpcParams short_r = s.problem.params();
    short_r.viewpoint_distance = 0.5;
    NmpcProblem plain(short_r);
    ASSERT_TRUE(std::isinf(s.input.viewpoint_reach));
    plain.SetInput(s.input, 3);

    const double f = Objective(clipped, s.z);
    EXPECT_NEAR(f, Objective(plain, s.z), 1e-12 * std::max(1.0, std::abs(f)));
    EXPECT_TRUE(MatricesClose(Gradient(clipped, s.z), Gradient(plain, s.z), 1e-12));
    const Eigen::VectorXd lambda = RandomVector(clipped.num_constraints(), s.rng);
    EXPECT_TRUE(MatricesClose(HessianValues(clipped, s.z, 1.1, lambda),
                              HessianValues(plain, s.z, 1.1, lambda), 1e-12));
    // Not vacuous: with r = 2 and no wall the viewpoint is elsewhere.
    EXPECT_GT(std::abs(Objective(s.problem, s.z) - f), 1e-6 * std::max(1.0, std::abs(f)));

    // And against the stage cost at the viewpoint 0.5 m ahead of the human.
    const NmpcParams& prm = s.problem.params();
    StageCostInput in;
    in.viewpoint = Viewpoint(s.input.human, s.input.human_yaw, 0.5);
    in.goal = s.input.goal;
    in.beta = prm.beta;
    in.c = prm.c;
    in.context_sum = s.input.context_sum;
    double want = 0.0;
    for (int k = 0; k <= 6; ++k) {
      want += prm.control_weight * clipped.ControlAt(s.z.data(), k).squaredNorm();
      if (k == 0) continue;
      in.t_k = 1.0 - std::pow(prm.gamma, k);
      want += StageCost(clipped.StateAt(s.z.data(), k).head<2>(), in).value;
    }
    EXPECT_NEAR(f, want, 1e-9 * std::abs(want));
  }
}

TEST(NmpcProblemTest, AReachAtOrBeyondRChangesNothing) {
  RandomCase s(6, 3, 54);
  const double r = s.problem.params().viewpoint_distance;
  const double f = Objective(s.problem, s.z);
  const Eigen::VectorXd g = Gradient(s.problem, s.z);
  for (double reach : {r, r + 1e-9, r + 1.0, 1e6}) {
    SCOPED_TRACE(reach);
    NmpcInput in = s.input;
    in.viewpoint_reach = reach;
    ASSERT_EQ(CheckInput(in), "");
    NmpcProblem p(s.problem.params());
    p.SetInput(in, 3);
    EXPECT_EQ(Objective(p, s.z), f);
    EXPECT_EQ(Gradient(p, s.z), g);
  }
  // Just short of r it does change.
  NmpcInput in = s.input;
  in.viewpoint_reach = r - 0.1;
  NmpcProblem p(s.problem.params());
  p.SetInput(in, 3);
  EXPECT_NE(Objective(p, s.z), f);
}

TEST(NmpcProblemTest, CheckInputRejectsANanOrNegativeReachNamingIt) {
  std::mt19937 rng(55);
  const NmpcInput good = RandomInput(rng);
  ASSERT_EQ(CheckInput(good), "");
  const double inf = std::numeric_limits<double>::infinity();
  for (double reach : {std::numeric_limits<double>::quiet_NaN(), -1e-9, -0.5, -inf}) {
    NmpcInput in = good;
    in.viewpoint_reach = reach;
    const std::string message = CheckInput(in);
    EXPECT_NE(message.find("viewpoint_reach"), std::string::npos)
        << "reach " << reach << ": \"" << message << "\"";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  for (double reach : {0.0, 1e-9, 0.5, 2.0, 100.0, inf}) {
    NmpcInput in = good;
    in.viewpoint_reach = reach;
    EXPECT_EQ(CheckInput(in), "") << "reach " << reach;
  }
  // Also while the human is lost: the reach is still part of the input.
  NmpcInput lost = good;
  lost.human_lost = true;
  lost.rejoin_point = {0.0, 0.0};
  lost.viewpoint_reach = -1.0;
  EXPECT_NE(CheckInput(lost).find("viewpoint_reach"), std::string::npos);
}

// --- Derivatives against finite differences -------------------------------------

void CheckGradient(int steps, int switch_step, unsigned seed) {
  RandomCase s(steps, switch_step, seed);
  EXPECT_TRUE(MatricesClose(Gradient(s.problem, s.z), FdGradient(s.problem, s.z)));
}

void CheckJacobian(int steps, int switch_step, unsigned seed) {
  RandomCase s(steps, switch_step, seed);
  EXPECT_TRUE(MatricesClose(DenseJacobian(s.problem, s.z), FdJacobian(s.problem, s.z)));
}

void CheckHessian(int steps, int switch_step, unsigned seed) {
  RandomCase s(steps, switch_step, seed);
  std::uniform_real_distribution<double> sig(0.5, 2.0);
  const double sigma = sig(s.rng);
  const Eigen::VectorXd lambda = RandomVector(s.problem.num_constraints(), s.rng);
  const Eigen::MatrixXd fd = FdHessian(s.problem, s.z, sigma, lambda);
  EXPECT_TRUE(MatricesClose(DenseHessian(s.problem, s.z, sigma, lambda), fd));
  // The Hessian of a smooth Lagrangian is symmetric: a check on the FD itself.
  EXPECT_TRUE(MatricesClose(fd, fd.transpose()));
}

TEST(NmpcProblemTest, ObjectiveGradientMatchesFiniteDifferences) {
  for (unsigned seed : {1u, 2u, 3u}) CheckGradient(6, 3, seed);
}

TEST(NmpcProblemTest, ConstraintJacobianMatchesFiniteDifferences) {
  for (unsigned seed : {4u, 5u, 6u}) CheckJacobian(6, 3, seed);
}

TEST(NmpcProblemTest, LagrangianHessianMatchesFiniteDifferences) {
  for (unsigned seed : {7u, 8u, 9u}) CheckHessian(6, 3, seed);
}

TEST(NmpcProblemTest, HessianWithZeroObjectiveFactorIsTheConstraintPartOnly) {
  // Ipopt calls eval_h with obj_factor = 0 (e.g. in restoration).
  RandomCase s(6, 3, 10);
  const Eigen::VectorXd lambda = RandomVector(s.problem.num_constraints(), s.rng);
  EXPECT_TRUE(MatricesClose(DenseHessian(s.problem, s.z, 0.0, lambda),
                            FdHessian(s.problem, s.z, 0.0, lambda)));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(s.problem.num_constraints());
  EXPECT_TRUE(
      MatricesClose(DenseHessian(s.problem, s.z, 1.0, zero), FdHessian(s.problem, s.z, 1.0, zero)));
}

TEST(NmpcProblemTest, JacobianAndHessianTogetherAreEachApart) {
  NmpcProblem p{NmpcParams{}};
  const NmpcInput in = test_support::GenericInput();
  p.SetInput(in, 17);
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd z(p.num_variables()), lambda(p.num_constraints());
  for (int i = 0; i < z.size(); ++i) z[i] = g(rng);
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = g(rng);
  Eigen::VectorXd jac(p.jacobian_rows().size()), hess(p.hessian_rows().size());
  Eigen::VectorXd jac_both(jac.size()), hess_both(hess.size());
  p.JacobianValues(z.data(), jac.data());
  p.HessianValues(z.data(), 0.7, lambda.data(), hess.data());
  p.JacobianAndHessianValues(z.data(), 0.7, lambda.data(), jac_both.data(), hess_both.data());
  EXPECT_EQ(jac, jac_both);
  EXPECT_EQ(hess, hess_both);
}

TEST(NmpcProblemTest, DerivativesMatchFiniteDifferencesWithoutASwitch) {
  CheckGradient(6, 7, 21);
  CheckJacobian(6, 7, 22);
  CheckHessian(6, 7, 23);
  CheckJacobian(6, 1, 24);  // everything held in the next ellipse
  CheckHessian(6, 1, 25);
}

TEST(NmpcProblemTest, DerivativesMatchFiniteDifferencesAtTheDefaultHorizon) {
  CheckGradient(40, 17, 31);
  CheckJacobian(40, 17, 32);
  CheckHessian(40, 17, 33);
}

// The person stands among the knots, so that the personal-space term is
// active at some of them.
TEST(NmpcProblemTest, DerivativesMatchFiniteDifferencesInsideThePersonalSpace) {
  for (int steps : {6, 40}) {
    RandomCase s(steps, steps / 2, 41 + steps);
    const int k = (3 * steps) / 4;
    const double* w = s.z.data() + NmpcProblem::KnotOffset(k);
    s.input.human = Eigen::Vector2d(w[unicycle::kX] + 0.4, w[unicycle::kY] - 0.3);
    s.problem.SetInput(s.input, steps / 2);
    EXPECT_TRUE(MatricesClose(Gradient(s.problem, s.z), FdGradient(s.problem, s.z))) << steps;
    const Eigen::VectorXd lambda = RandomVector(s.problem.num_constraints(), s.rng);
    EXPECT_TRUE(MatricesClose(DenseHessian(s.problem, s.z, 1.3, lambda),
                              FdHessian(s.problem, s.z, 1.3, lambda)))
        << steps;
  }
}

TEST(NmpcProblemTest, PersonalSpaceAddsWRho4AtEveryKnotOnThePerson) {
  // Every knot on the person: knots 1..N each add w rho^4 (knot 0 is fixed).
  NmpcParams params;
  params.steps = 8;
  NmpcProblem problem(params);
  NmpcInput in;
  in.human = {1.0, 2.0};
  in.goal = in.human;
  in.current = EllipseFromAxes({1.0, 2.0}, 5.0, 5.0);
  in.next = in.current;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(problem.num_variables());
  for (int k = 0; k <= params.steps; ++k) {
    z[NmpcProblem::KnotOffset(k) + unicycle::kX] = 1.0;
    z[NmpcProblem::KnotOffset(k) + unicycle::kY] = 2.0;
  }
  problem.SetInput(in, params.steps + 1);
  const double with = Objective(problem, z);
  NmpcParams off = params;
  off.personal_space_weight = 0.0;
  NmpcProblem plain(off);
  plain.SetInput(in, params.steps + 1);
  const double rho2 = params.personal_space * params.personal_space;
  EXPECT_NEAR(with - Objective(plain, z), 8 * params.personal_space_weight * rho2 * rho2, 1e-9);
}

// --- Sparsity patterns -------------------------------------------------------------

using Pattern = std::set<std::pair<int, int>>;

void CheckPatterns(int steps) {
  RandomCase s(steps, steps / 2, 41);
  const NmpcProblem& p = s.problem;
  const auto& jr = p.jacobian_rows();
  const auto& jc = p.jacobian_cols();
  ASSERT_EQ(jr.size(), jc.size());
  Pattern jac;
  for (size_t i = 0; i < jr.size(); ++i) {
    ASSERT_TRUE(jr[i] >= 0 && jr[i] < p.num_constraints()) << i;
    ASSERT_TRUE(jc[i] >= 0 && jc[i] < p.num_variables()) << i;
    EXPECT_TRUE(jac.emplace(jr[i], jc[i]).second)
        << "duplicate jacobian entry (" << jr[i] << "," << jc[i] << ")";
  }
  const auto& hr = p.hessian_rows();
  const auto& hc = p.hessian_cols();
  ASSERT_EQ(hr.size(), hc.size());
  Pattern hess;
  for (size_t i = 0; i < hr.size(); ++i) {
    ASSERT_TRUE(hr[i] >= 0 && hr[i] < p.num_variables()) << i;
    ASSERT_TRUE(hc[i] >= 0 && hc[i] < p.num_variables()) << i;
    EXPECT_GE(hr[i], hc[i]) << "hessian entry " << i << " above the diagonal";
    EXPECT_TRUE(hess.emplace(hr[i], hc[i]).second)
        << "duplicate hessian entry (" << hr[i] << "," << hc[i] << ")";
  }

  // No missing entry: every non-zero of the finite-difference matrices is
  // declared. Several random points, so that no entry is zero by accident.
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd z = RandomZ(p, s.rng);
    const Eigen::MatrixXd fdj = FdJacobian(p, z);
    int missing = 0;
    for (int r = 0; r < fdj.rows(); ++r) {
      for (int c = 0; c < fdj.cols(); ++c) {
        if (std::abs(fdj(r, c)) > 1e-7 && !jac.count({r, c})) {
          if (++missing <= 10)
            ADD_FAILURE() << "jacobian (" << r << "," << c << ") = " << fdj(r, c)
                          << " is not in the pattern";
        }
      }
    }
    EXPECT_EQ(missing, 0);
    const Eigen::VectorXd lambda = RandomVector(p.num_constraints(), s.rng);
    const Eigen::MatrixXd fdh = FdHessian(p, z, 1.3, lambda);
    missing = 0;
    for (int r = 0; r < fdh.rows(); ++r) {
      for (int c = 0; c <= r; ++c) {
        if (std::abs(fdh(r, c)) > 1e-6 && !hess.count({r, c})) {
          if (++missing <= 10)
            ADD_FAILURE() << "hessian (" << r << "," << c << ") = " << fdh(r, c)
                          << " is not in the pattern";
        }
      }
    }
    EXPECT_EQ(missing, 0);

    // No spurious entry: each declared entry is non-zero at a random point.
    const Eigen::VectorXd jv = JacobianValues(p, z);
    for (Eigen::Index i = 0; i < jv.size(); ++i) {
      EXPECT_GT(std::abs(jv[i]), 0.0) << "jacobian (" << jr[i] << "," << jc[i] << ")";
    }
    const Eigen::VectorXd hv = HessianValues(p, z, 1.3, lambda);
    for (Eigen::Index i = 0; i < hv.size(); ++i) {
      EXPECT_GT(std::abs(hv[i]), 0.0)
          << "hessian (" << hr[i] << "," << hc[i] << ") trial " << trial;
    }
  }
}

TEST(NmpcProblemTest, SparsityPatternsAreExact) {
  CheckPatterns(6);
}

TEST(NmpcProblemTest, SparsityPatternsAreExactAtTheDefaultHorizon) {
  CheckPatterns(40);
}

TEST(NmpcProblemTest, ConstructorRejectsBadParameters) {
  NmpcParams params;
  params.steps = 1;
  EXPECT_THROW(NmpcProblem{params}, std::invalid_argument);
  params = {};
  params.horizon_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(NmpcProblem{params}, std::invalid_argument);
  params = {};
  params.bounds.v_max = -1.0;
  EXPECT_THROW(NmpcProblem{params}, std::invalid_argument);
  EXPECT_NO_THROW(NmpcProblem{NmpcParams{}});
}

}  // namespace
}  // namespace evacsim::guidance
