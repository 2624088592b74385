// The paper's position cost (Eq. 1-6) and our personal-space term: values
// against the formulas and derivatives against central finite differences,
// near and far from the viewpoint and inside the personal space.
#include "guidance/nmpc/stage_cost.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace evacsim::guidance {
namespace {

constexpr double kPi = 3.14159265358979323846;

::testing::AssertionResult Close(double a, double b, double rel = 1e-5) {
  const double tol = rel * std::max({1.0, std::abs(a), std::abs(b)});
  if (std::abs(a - b) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << " (|diff| " << std::abs(a - b) << " > tol " << tol << ")";
}

using CostFn = std::function<ScalarField2(const Eigen::Vector2d&, const StageCostInput&)>;

struct NamedCost {
  const char* name;
  CostFn fn;
};

std::vector<NamedCost> AllCosts() {
  return {{"HumanCost", HumanCost},
          {"GoalCost", GoalCost},
          {"ContextCost", ContextCost},
          {"SpaceCost", SpaceCost},
          {"StageCost", StageCost}};
}

// Checks gradient (central differences of the value) and Hessian (central
// differences of the analytic gradient) of `fn` at p.
void CheckDerivatives(const NamedCost& cost, const Eigen::Vector2d& p, const StageCostInput& in,
                      const std::string& where) {
  constexpr double kStep = 1e-6;
  const ScalarField2 f = cost.fn(p, in);
  ASSERT_TRUE(std::isfinite(f.value)) << cost.name << " " << where;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d lo = p, hi = p;
    lo[i] -= kStep;
    hi[i] += kStep;
    const double fd = (cost.fn(hi, in).value - cost.fn(lo, in).value) / (2.0 * kStep);
    EXPECT_TRUE(Close(f.gradient[i], fd)) << cost.name << " gradient[" << i << "] " << where;
    const Eigen::Vector2d fd_col =
        (cost.fn(hi, in).gradient - cost.fn(lo, in).gradient) / (2.0 * kStep);
    for (int r = 0; r < 2; ++r) {
      EXPECT_TRUE(Close(f.hessian(r, i), fd_col[r]))
          << cost.name << " hessian(" << r << "," << i << ") " << where;
    }
  }
  EXPECT_TRUE(Close(f.hessian(0, 1), f.hessian(1, 0), 1e-12))
      << cost.name << " Hessian not symmetric " << where;
}

StageCostInput RandomInput(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-10.0, 10.0), unit(0.0, 1.0);
  StageCostInput in;
  in.viewpoint = {pos(rng), pos(rng)};
  in.goal = in.viewpoint + Eigen::Vector2d(pos(rng), pos(rng)) * 0.5;
  in.beta = 2.0 + 4.0 * unit(rng);
  in.c = 2.0 + 4.0 * unit(rng);
  in.t_k = unit(rng);
  in.context_sum = 0.6 * unit(rng);
  const double a = 2.0 * kPi * unit(rng);
  in.human = in.viewpoint - (1.0 + unit(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a));
  in.personal_space = 1.0 + unit(rng);
  in.personal_space_weight = 1.0 + 20.0 * unit(rng);
  return in;
}

TEST(StageCostTest, ViewpointIsRMetresAheadOfTheHuman) {
  const Eigen::Vector2d vp = Viewpoint({1.0, 2.0}, kPi / 2.0, 2.0);
  EXPECT_NEAR(vp.x(), 1.0, 1e-12);
  EXPECT_NEAR(vp.y(), 4.0, 1e-12);
  const Eigen::Vector2d vp2 = Viewpoint({0.0, 0.0}, kPi / 4.0, 3.0);
  EXPECT_NEAR(vp2.norm(), 3.0, 1e-12);
  EXPECT_NEAR(vp2.x(), vp2.y(), 1e-12);
}

TEST(StageCostTest, ValuesMatchThePaperFormulas) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> off(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const StageCostInput in = RandomInput(rng);
    const Eigen::Vector2d p = in.viewpoint + Eigen::Vector2d(off(rng), off(rng));
    const double d_h = (p - in.viewpoint).squaredNorm();
    const double d_g = (p - in.goal).squaredNorm();
    const double h = 1.0 / (1.0 + std::exp(-in.beta * d_h + in.c));
    EXPECT_TRUE(Close(BalanceWeight(d_h, in.beta, in.c).h, h, 1e-12));
    EXPECT_TRUE(Close(HumanCost(p, in).value, h * d_h, 1e-12));
    EXPECT_TRUE(Close(GoalCost(p, in).value, (1.0 - h + in.t_k) * d_g, 1e-12));
    EXPECT_TRUE(Close(ContextCost(p, in).value, d_h * in.context_sum, 1e-12));
    const double s =
        std::max(0.0, in.personal_space * in.personal_space - (p - in.human).squaredNorm());
    EXPECT_TRUE(Close(SpaceCost(p, in).value, in.personal_space_weight * s * s, 1e-12));
    const ScalarField2 sum = StageCost(p, in);
    EXPECT_TRUE(Close(sum.value,
                      h * d_h + (1.0 - h + in.t_k) * d_g + d_h * in.context_sum +
                          in.personal_space_weight * s * s,
                      1e-12));
    // The sum is the sum of the four terms, derivatives included.
    ScalarField2 parts = HumanCost(p, in);
    parts += GoalCost(p, in);
    parts += ContextCost(p, in);
    parts += SpaceCost(p, in);
    EXPECT_TRUE(Close(sum.value, parts.value, 1e-12));
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(Close(sum.gradient[i], parts.gradient[i], 1e-12));
      for (int j = 0; j < 2; ++j) EXPECT_TRUE(Close(sum.hessian(i, j), parts.hessian(i, j), 1e-12));
    }
  }
}

TEST(StageCostTest, BalanceWeightIsASigmoidOfDHuman) {
  // H(0) = 1 / (1 + e^c): small at the viewpoint; H = 1/2 at d_human = c / beta.
  EXPECT_NEAR(BalanceWeight(0.0, 4.0, 4.0).h, 1.0 / (1.0 + std::exp(4.0)), 1e-15);
  EXPECT_NEAR(BalanceWeight(1.0, 4.0, 4.0).h, 0.5, 1e-15);
  EXPECT_GT(BalanceWeight(25.0, 4.0, 4.0).h, 0.99);
  // Far away neither branch overflows.
  for (double d : {100.0, 500.0, 1e4, 1e6}) {
    const Sigmoid s = BalanceWeight(d, 4.0, 4.0);
    EXPECT_EQ(s.h, 1.0) << d;
    EXPECT_TRUE(std::isfinite(s.dh) && std::isfinite(s.ddh)) << d;
    EXPECT_GE(s.dh, 0.0);
  }
  // Large negative argument (beta = 0, large c) gives H -> 0 without NaN.
  const Sigmoid s = BalanceWeight(1.0, 0.0, 800.0);
  EXPECT_EQ(s.h, 0.0);
  EXPECT_TRUE(std::isfinite(s.dh) && std::isfinite(s.ddh));
}

TEST(StageCostTest, BalanceWeightDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> near(0.0, 3.0), far(100.0, 600.0), unit(0.0, 1.0);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const double d = trial % 4 == 3 ? far(rng) : near(rng) + kStep;
    const double beta = 1.0 + 5.0 * unit(rng), c = 1.0 + 5.0 * unit(rng);
    const Sigmoid s = BalanceWeight(d, beta, c);
    const Sigmoid lo = BalanceWeight(d - kStep, beta, c), hi = BalanceWeight(d + kStep, beta, c);
    EXPECT_TRUE(Close(s.dh, (hi.h - lo.h) / (2.0 * kStep))) << "d=" << d;
    EXPECT_TRUE(Close(s.ddh, (hi.dh - lo.dh) / (2.0 * kStep))) << "d=" << d;
  }
}

TEST(StageCostTest, DerivativesMatchFiniteDifferencesNearTheViewpoint) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> off(-1.5, 1.5);
  for (int trial = 0; trial < 100; ++trial) {
    const StageCostInput in = RandomInput(rng);
    const Eigen::Vector2d p = in.viewpoint + Eigen::Vector2d(off(rng), off(rng));
    for (const NamedCost& cost : AllCosts()) {
      CheckDerivatives(cost, p, in, "near, trial " + std::to_string(trial));
    }
  }
}

TEST(StageCostTest, DerivativesMatchFiniteDifferencesFarFromTheViewpoint) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> radius(10.0, 25.0), angle(-kPi, kPi);
  for (int trial = 0; trial < 100; ++trial) {
    StageCostInput in = RandomInput(rng);
    const double r = radius(rng), a = angle(rng);
    const Eigen::Vector2d p = in.viewpoint + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    // d_human of hundreds of m^2; the goal both near the agent and far.
    if (trial % 2 == 0) in.goal = p + Eigen::Vector2d(1.0, -2.0);
    for (const NamedCost& cost : AllCosts()) {
      CheckDerivatives(cost, p, in, "far, trial " + std::to_string(trial));
    }
  }
}

TEST(StageCostTest, DerivativesMatchFiniteDifferencesOnTheSigmoidSlope) {
  // Where d_human is about c / beta the sigmoid terms of the Hessian dominate.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi), jitter(-0.3, 0.3);
  for (int trial = 0; trial < 100; ++trial) {
    StageCostInput in = RandomInput(rng);
    const double r = std::sqrt(in.c / in.beta) + jitter(rng), a = angle(rng);
    const Eigen::Vector2d p = in.viewpoint + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    for (const NamedCost& cost : AllCosts()) {
      CheckDerivatives(cost, p, in, "slope, trial " + std::to_string(trial));
    }
  }
}

TEST(StageCostTest, SpaceCostPushesTheGuideOutOfThePersonalSpaceOnly) {
  StageCostInput in;
  in.human = {1.0, 1.0};
  in.personal_space = 1.3;
  in.personal_space_weight = 4.0;
  // Outside the disc: nothing, derivatives included.
  const ScalarField2 out = SpaceCost({1.0, 2.31}, in);
  EXPECT_EQ(out.value, 0.0);
  EXPECT_EQ(out.gradient.norm(), 0.0);
  EXPECT_EQ(out.hessian.norm(), 0.0);
  // Inside, the cost grows toward the person and its descent leads away.
  double last = 0.0;
  for (double r : {1.2, 0.9, 0.6, 0.3}) {
    const ScalarField2 f = SpaceCost(in.human + Eigen::Vector2d(0.0, r), in);
    EXPECT_GT(f.value, last) << r;
    EXPECT_LT(f.gradient.y(), 0.0) << r;
    EXPECT_NEAR(f.gradient.x(), 0.0, 1e-12) << r;
    last = f.value;
  }
  // Weight 0 turns it off.
  in.personal_space_weight = 0.0;
  EXPECT_EQ(SpaceCost(in.human + Eigen::Vector2d(0.2, 0.0), in).value, 0.0);
}

TEST(StageCostTest, SpaceCostDerivativesMatchFiniteDifferencesInsideTheDisc) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const StageCostInput in = RandomInput(rng);
    const double r = 0.05 + 0.9 * unit(rng) * in.personal_space, a = 2.0 * kPi * unit(rng);
    const Eigen::Vector2d p = in.human + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    CheckDerivatives({"SpaceCost", SpaceCost}, p, in, "inside, trial " + std::to_string(trial));
    CheckDerivatives({"StageCost", StageCost}, p, in, "inside, trial " + std::to_string(trial));
  }
}

TEST(StageCostTest, FarFromTheViewpointTheGoalWeightDropsToTk) {
  // The DESIGN.md pitfall: H -> 1, so C_goal -> T_k d_goal.
  StageCostInput in;
  in.viewpoint = {0.0, 0.0};
  in.goal = {20.0, 0.0};
  in.t_k = 0.3;
  const Eigen::Vector2d p(0.0, 10.0);
  EXPECT_NEAR(GoalCost(p, in).value, 0.3 * (p - in.goal).squaredNorm(), 1e-9);
  EXPECT_NEAR(HumanCost(p, in).value, 100.0, 1e-9);
}

}  // namespace
}  // namespace evacsim::guidance
