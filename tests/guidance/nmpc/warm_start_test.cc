// Cold and warm starts: the receding-horizon shift of the previous solution.
#include "guidance/nmpc/warm_start.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace evacsim::guidance {
namespace {

using unicycle::kNu;
using unicycle::kNx;
using unicycle::kNz;

NmpcParams Params(int steps) {
  NmpcParams p;
  p.steps = steps;
  return p;
}

// A primal-dual point strictly inside the variable bounds, every entry
// distinct.
Iterate RandomIterate(const NmpcProblem& problem, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const UnicycleBounds& b = problem.params().bounds;
  Iterate it;
  it.Resize(problem);
  for (int k = 0; k <= problem.steps(); ++k) {
    double* w = it.z.data() + NmpcProblem::KnotOffset(k);
    w[unicycle::kX] = 0.4 * k + u(rng);
    w[unicycle::kY] = u(rng);
    w[unicycle::kTheta] = 3.0 * u(rng);
    w[unicycle::kV] = 0.5 * (b.v_min + b.v_max) + 0.4 * (b.v_max - b.v_min) * u(rng);
    w[unicycle::kOmega] = 0.9 * b.omega_max * u(rng);
    w[kNx + unicycle::kA] = 0.9 * b.a_max * u(rng);
    w[kNx + unicycle::kAlpha] = 0.9 * b.alpha_max * u(rng);
  }
  for (int i = 0; i < it.lambda.size(); ++i) it.lambda[i] = u(rng);
  for (int i = 0; i < it.z_lower.size(); ++i) it.z_lower[i] = u(rng) + 1.5;
  for (int i = 0; i < it.z_upper.size(); ++i) it.z_upper[i] = u(rng) + 3.5;
  it.has_duals = true;
  return it;
}

unicycle::State Initial() {
  unicycle::State w;
  w << 7.0, -3.0, 0.25, 0.75, -0.125;
  return w;
}

TEST(WarmStartTest, ColdStartHoldsTheInitialPoseAtRest) {
  const NmpcProblem problem(Params(8));
  Iterate it;
  it.Resize(problem);
  it.z.setConstant(5.0);
  it.lambda.setConstant(1.0);
  it.has_duals = true;
  const unicycle::State w0 = Initial();
  ColdStart(problem, w0, &it);
  EXPECT_EQ(problem.StateAt(it.z.data(), 0), w0);
  for (int k = 0; k <= 8; ++k) {
    const unicycle::State w = problem.StateAt(it.z.data(), k);
    EXPECT_EQ(w[unicycle::kX], w0[unicycle::kX]);
    EXPECT_EQ(w[unicycle::kY], w0[unicycle::kY]);
    EXPECT_EQ(w[unicycle::kTheta], w0[unicycle::kTheta]);
    if (k > 0) {
      EXPECT_EQ(w[unicycle::kV], 0.0);
      EXPECT_EQ(w[unicycle::kOmega], 0.0);
    }
    EXPECT_EQ(problem.ControlAt(it.z.data(), k), unicycle::Control::Zero());
  }
  EXPECT_FALSE(it.has_duals);
  EXPECT_EQ(it.lambda.cwiseAbs().maxCoeff(), 0.0);
}

TEST(WarmStartTest, ShiftByOneStepMovesEveryKnotExactlyOneBack) {
  const NmpcProblem problem(Params(8));
  const int n = problem.steps();
  const double h = problem.params().step_s();
  std::mt19937 rng(17);
  const Iterate from = RandomIterate(problem, rng);
  Iterate out;
  out.Resize(problem);
  const unicycle::State w0 = Initial();
  ShiftIterate(problem, from, h, w0, &out);

  EXPECT_TRUE(out.has_duals);
  // Knot 0: the measured state, and the control that was at knot 1.
  EXPECT_EQ(problem.StateAt(out.z.data(), 0), w0);
  EXPECT_EQ(problem.ControlAt(out.z.data(), 0), problem.ControlAt(from.z.data(), 1));
  for (int k = 1; k < n; ++k) {
    EXPECT_EQ(out.z.segment<kNz>(NmpcProblem::KnotOffset(k)),
              from.z.segment<kNz>(NmpcProblem::KnotOffset(k + 1)))
        << "knot " << k;
  }
  // Past the horizon: the last knot flown on for one step with its control.
  const unicycle::State wn = problem.StateAt(from.z.data(), n);
  const unicycle::Control un = problem.ControlAt(from.z.data(), n);
  const unicycle::State tail = unicycle::Rk4Step(wn, un, un, h);
  EXPECT_LT((problem.StateAt(out.z.data(), n) - tail).norm(), 1e-12);
  EXPECT_EQ(problem.ControlAt(out.z.data(), n), un);

  // Multipliers: each block moves one back, the last one is held.
  for (int b = 0; b < n; ++b) {  // equality rows: blocks of 5
    EXPECT_EQ(out.lambda.segment<kNx>(kNx * b), from.lambda.segment<kNx>(kNx * (b + 1))) << b;
  }
  EXPECT_EQ(out.lambda.segment<kNx>(kNx * n), from.lambda.segment<kNx>(kNx * n));
  for (int k = 1; k < n; ++k) {
    EXPECT_EQ(out.lambda[problem.KnotEllipseRow(k)], from.lambda[problem.KnotEllipseRow(k + 1)]);
  }
  EXPECT_EQ(out.lambda[problem.KnotEllipseRow(n)], from.lambda[problem.KnotEllipseRow(n)]);
  for (int k = 0; k + 1 < n; ++k) {
    EXPECT_EQ(out.lambda[problem.MidpointEllipseRow(k)],
              from.lambda[problem.MidpointEllipseRow(k + 1)]);
  }
  EXPECT_EQ(out.lambda[problem.MidpointEllipseRow(n - 1)],
            from.lambda[problem.MidpointEllipseRow(n - 1)]);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(out.z_lower.segment<kNz>(kNz * k), from.z_lower.segment<kNz>(kNz * (k + 1))) << k;
    EXPECT_EQ(out.z_upper.segment<kNz>(kNz * k), from.z_upper.segment<kNz>(kNz * (k + 1))) << k;
  }
  EXPECT_EQ(out.z_lower.segment<kNz>(kNz * n), from.z_lower.segment<kNz>(kNz * n));
  EXPECT_EQ(out.z_upper.segment<kNz>(kNz * n), from.z_upper.segment<kNz>(kNz * n));
}

TEST(WarmStartTest, ShiftByZeroIsTheIdentityApartFromKnotZero) {
  const NmpcProblem problem(Params(6));
  std::mt19937 rng(18);
  const Iterate from = RandomIterate(problem, rng);
  Iterate out;
  out.Resize(problem);
  ShiftIterate(problem, from, 0.0, Initial(), &out);
  EXPECT_EQ(out.z.tail(out.z.size() - kNx), from.z.tail(from.z.size() - kNx));
  EXPECT_EQ(out.z.head<kNx>(), Initial());
  EXPECT_EQ(out.lambda, from.lambda);
  EXPECT_EQ(out.z_lower, from.z_lower);
  EXPECT_EQ(out.z_upper, from.z_upper);
}

TEST(WarmStartTest, ShiftByHalfAStepLandsOnTheCollocationMidpoints) {
  // The states follow the collocation cubic: half a step on, knot k is the
  // Hermite-Simpson midpoint of interval k, and the controls their average.
  const NmpcProblem problem(Params(8));
  const double h = problem.params().step_s();
  std::mt19937 rng(19);
  Iterate from = RandomIterate(problem, rng);
  Iterate out;
  out.Resize(problem);
  ShiftIterate(problem, from, 0.5 * h, Initial(), &out);
  const UnicycleBounds& b = problem.params().bounds;
  for (int k = 1; k < problem.steps(); ++k) {
    unicycle::State want = problem.MidpointState(from.z.data(), k);
    want[unicycle::kV] = std::clamp(want[unicycle::kV], b.v_min, b.v_max);
    want[unicycle::kOmega] = std::clamp(want[unicycle::kOmega], -b.omega_max, b.omega_max);
    EXPECT_LT((problem.StateAt(out.z.data(), k) - want).norm(), 1e-12) << k;
    const unicycle::Control u =
        0.5 * (problem.ControlAt(from.z.data(), k) + problem.ControlAt(from.z.data(), k + 1));
    EXPECT_LT((problem.ControlAt(out.z.data(), k) - u).norm(), 1e-12) << k;
  }
  // Multipliers are linear between knots.
  const int row = problem.KnotEllipseRow(3);
  EXPECT_NEAR(out.lambda[row], 0.5 * (from.lambda[row] + from.lambda[row + 1]), 1e-15);
}

TEST(WarmStartTest, ShiftClampsIntoTheBoundsAndKeepsNoDualsWithoutDuals) {
  const NmpcProblem problem(Params(6));
  std::mt19937 rng(20);
  Iterate from = RandomIterate(problem, rng);
  from.has_duals = false;
  const UnicycleBounds& b = problem.params().bounds;
  for (int k = 0; k <= 6; ++k) {
    double* w = from.z.data() + NmpcProblem::KnotOffset(k);
    w[unicycle::kV] = b.v_max + 1.0;
    w[unicycle::kOmega] = -b.omega_max - 1.0;
    w[kNx + unicycle::kA] = b.a_max + 2.0;
    w[kNx + unicycle::kAlpha] = -b.alpha_max - 2.0;
  }
  Iterate out;
  out.Resize(problem);
  unicycle::State w0 = Initial();
  w0[unicycle::kV] = b.v_max + 0.5;  // a measured state outside W is kept as it is
  ShiftIterate(problem, from, 0.1, w0, &out);
  EXPECT_FALSE(out.has_duals);
  EXPECT_EQ(problem.StateAt(out.z.data(), 0), w0);
  for (int k = 0; k <= 6; ++k) {
    const double* w = out.z.data() + NmpcProblem::KnotOffset(k);
    if (k > 0) {
      EXPECT_EQ(w[unicycle::kV], b.v_max) << k;
      EXPECT_EQ(w[unicycle::kOmega], -b.omega_max) << k;
    }
    EXPECT_EQ(w[kNx + unicycle::kA], b.a_max) << k;
    EXPECT_EQ(w[kNx + unicycle::kAlpha], -b.alpha_max) << k;
  }
}

}  // namespace
}  // namespace evacsim::guidance
