// The second-order unicycle: derivatives against finite differences and the
// RK4 step against closed-form motions.
#include "guidance/nmpc/unicycle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace evacsim::guidance::unicycle {
namespace {

::testing::AssertionResult Close(double a, double b, double rel = 1e-5) {
  const double tol = rel * std::max({1.0, std::abs(a), std::abs(b)});
  if (std::abs(a - b) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << " (|diff| " << std::abs(a - b) << " > tol " << tol << ")";
}

Knot RandomKnot(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-4.0, 4.0), v(-0.5, 3.0),
      w(-2.0, 2.0);
  Knot z;
  z << pos(rng), pos(rng), ang(rng), v(rng), w(rng), w(rng), w(rng);
  return z;
}

TEST(UnicycleTest, DynamicsIsTheSecondOrderUnicycle) {
  Knot z;
  z << 1.0, 2.0, 0.5, 1.5, -0.3, 0.7, -1.1;
  const State f = Dynamics(z);
  EXPECT_DOUBLE_EQ(f[kX], 1.5 * std::cos(0.5));
  EXPECT_DOUBLE_EQ(f[kY], 1.5 * std::sin(0.5));
  EXPECT_DOUBLE_EQ(f[kTheta], -0.3);
  EXPECT_DOUBLE_EQ(f[kV], 0.7);
  EXPECT_DOUBLE_EQ(f[kOmega], -1.1);
}

TEST(UnicycleTest, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(1);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Knot z = RandomKnot(rng);
    const Jacobian j = DynamicsJacobian(z);
    for (int c = 0; c < kNz; ++c) {
      Knot lo = z, hi = z;
      lo[c] -= kStep;
      hi[c] += kStep;
      const State fd = (Dynamics(hi) - Dynamics(lo)) / (2.0 * kStep);
      for (int r = 0; r < kNx; ++r) {
        EXPECT_TRUE(Close(j(r, c), fd[r])) << "(" << r << "," << c << ") trial " << trial;
      }
    }
  }
}

TEST(UnicycleTest, DynamicsWithJacobianIsBothOfThem) {
  std::mt19937 rng(5);
  for (int i = 0; i < 20; ++i) {
    const Knot z = RandomKnot(rng);
    State f;
    Jacobian j;
    DynamicsWithJacobian(z, &f, &j);
    EXPECT_EQ(f, Dynamics(z));
    EXPECT_EQ(j, DynamicsJacobian(z));
  }
}

TEST(UnicycleTest, WeightedHessianMatchesFiniteDifferencesOfTheJacobian) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> mu_dist(-3.0, 3.0);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Knot z = RandomKnot(rng);
    State mu;
    for (int i = 0; i < kNx; ++i) mu[i] = mu_dist(rng);
    const KnotMatrix h = WeightedDynamicsHessian(z, mu);
    for (int c = 0; c < kNz; ++c) {
      Knot lo = z, hi = z;
      lo[c] -= kStep;
      hi[c] += kStep;
      const Knot fd =
          (DynamicsJacobian(hi).transpose() * mu - DynamicsJacobian(lo).transpose() * mu) /
          (2.0 * kStep);
      for (int r = 0; r < kNz; ++r) {
        EXPECT_TRUE(Close(h(r, c), fd[r])) << "(" << r << "," << c << ") trial " << trial;
      }
    }
    EXPECT_EQ((h - h.transpose()).norm(), 0.0);
    // Only the (theta, v) block is non-zero.
    for (int r = 0; r < kNz; ++r) {
      for (int c = 0; c < kNz; ++c) {
        const bool block = (r == kTheta || r == kV) && (c == kTheta || c == kV);
        if (!block) {
          EXPECT_EQ(h(r, c), 0.0) << r << "," << c;
        }
      }
    }
    EXPECT_EQ(h(kV, kV), 0.0);
  }
}

TEST(UnicycleTest, Rk4IsExactOnAStraightLineWithLinearAcceleration) {
  // theta = omega = 0 and a linear in time: v is quadratic and x cubic, which
  // RK4 (Simpson's rule on the velocity) integrates exactly.
  State w = State::Zero();
  w[kV] = 0.5;
  Control u0, u1;
  u0 << 1.0, 0.0;
  u1 << -0.4, 0.0;
  const double dt = 0.8;
  const State next = Rk4Step(w, u0, u1, dt);
  const double jerk = (u1[kA] - u0[kA]) / dt;
  EXPECT_NEAR(next[kV], 0.5 + u0[kA] * dt + 0.5 * jerk * dt * dt, 1e-12);
  EXPECT_NEAR(next[kX], 0.5 * dt + 0.5 * u0[kA] * dt * dt + jerk * dt * dt * dt / 6.0, 1e-12);
  EXPECT_NEAR(next[kY], 0.0, 1e-15);
  EXPECT_NEAR(next[kTheta], 0.0, 1e-15);
}

TEST(UnicycleTest, Rk4FollowsACircleAtConstantSpeedAndTurnRate) {
  const double v = 1.2, omega = 0.6, theta0 = 0.3;
  State w;
  w << 1.0, -2.0, theta0, v, omega;
  const Control zero = Control::Zero();
  const double dt = 0.01;
  const int steps = 500;  // 5 s
  for (int i = 0; i < steps; ++i) w = Rk4Step(w, zero, zero, dt);
  const double t = dt * steps, theta = theta0 + omega * t;
  const double x = 1.0 + v / omega * (std::sin(theta) - std::sin(theta0));
  const double y = -2.0 - v / omega * (std::cos(theta) - std::cos(theta0));
  EXPECT_NEAR(w[kX], x, 1e-9);
  EXPECT_NEAR(w[kY], y, 1e-9);
  EXPECT_NEAR(w[kTheta], theta, 1e-12);
  EXPECT_NEAR(w[kV], v, 1e-15);
  EXPECT_NEAR(w[kOmega], omega, 1e-15);
}

TEST(UnicycleTest, Rk4IsFourthOrder) {
  State w;
  w << 0.0, 0.0, 0.2, 1.0, 0.5;
  Control u0, u1;
  u0 << 0.5, 1.0;
  u1 << -0.5, -2.0;
  const double dt = 0.5;
  // Reference: many substeps with the first-order hold split accordingly.
  auto integrate = [&](int substeps) {
    State x = w;
    for (int i = 0; i < substeps; ++i) {
      const double s0 = static_cast<double>(i) / substeps,
                   s1 = static_cast<double>(i + 1) / substeps;
      x = Rk4Step(x, (1 - s0) * u0 + s0 * u1, (1 - s1) * u0 + s1 * u1, dt / substeps);
    }
    return x;
  };
  const State ref = integrate(2000);
  const double e1 = (integrate(1) - ref).norm(), e2 = (integrate(2) - ref).norm();
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(e1 / e2, 10.0) << e1 << " " << e2;  // 16 for a fourth-order method
  EXPECT_LT(e1 / e2, 40.0) << e1 << " " << e2;
}

}  // namespace
}  // namespace evacsim::guidance::unicycle
