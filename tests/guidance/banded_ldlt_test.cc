// The banded LDL' against dense Eigen solves and eigenvalue signs, on random
// quasi-definite KKT-like matrices ordered by stage.
#include "guidance/banded_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>

namespace evacsim::guidance {
namespace {

// A symmetric matrix of half-bandwidth b: stages of `nx` primal numbers then
// `nc` constraint rows, [H + dI, J'; J, -eI] within and between neighbouring
// stages, as the collocation KKT matrix is when ordered by stage.
Eigen::MatrixXd RandomKkt(int stages, int nx, int nc, std::mt19937& rng, int* b) {
  std::normal_distribution<double> g(0.0, 1.0);
  const int s = nx + nc, n = stages * s;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < stages; ++k) {
    const int o = k * s;
    Eigen::MatrixXd h = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return g(rng); });
    a.block(o, o, nx, nx) = h * h.transpose() + 0.1 * Eigen::MatrixXd::Identity(nx, nx);
    // This stage's constraints on its own and the next stage's primal block.
    for (int m = 0; m < 2 && k + m < stages; ++m) {
      const Eigen::MatrixXd j = Eigen::MatrixXd::NullaryExpr(nc, nx, [&] { return g(rng); });
      a.block(o + nx, o + m * s, nc, nx) = j;
      a.block(o + m * s, o + nx, nx, nc) = j.transpose();
    }
    a.block(o + nx, o + nx, nc, nc) = -1e-3 * Eigen::MatrixXd::Identity(nc, nc);
  }
  *b = s + nx - 1;  // constraint row of stage k to the last primal entry of stage k + 1
  return a;
}

void Load(const Eigen::MatrixXd& a, int b, BandedLdlt* f) {
  f->SetZero();
  for (int j = 0; j < a.cols(); ++j) {
    for (int i = j; i < a.rows() && i - j <= b; ++i) f->at(i, j) = a(i, j);
  }
}

TEST(BandedLdltTest, SolvesLikeADenseFactorAndCountsTheInertia) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    int b = 0;
    const int stages = 2 + trial % 7, nx = 7, nc = 5;
    const Eigen::MatrixXd a = RandomKkt(stages, nx, nc, rng, &b);
    // Nothing outside the band.
    for (int i = 0; i < a.rows(); ++i) {
      for (int j = 0; j < a.cols(); ++j) {
        if (std::abs(i - j) > b) {
          ASSERT_EQ(a(i, j), 0.0);
        }
      }
    }
    BandedLdlt f(int(a.rows()), b);
    Load(a, b, &f);
    ASSERT_TRUE(f.Factor()) << trial;
    // Quasi-definite: one positive pivot per primal number, one negative per row.
    EXPECT_EQ(f.inertia().positive, stages * nx) << trial;
    EXPECT_EQ(f.inertia().negative, stages * nc) << trial;
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    EXPECT_EQ((eig.array() > 0).count(), f.inertia().positive) << trial;

    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::VectorXd rhs = Eigen::VectorXd::NullaryExpr(a.rows(), [&] { return g(rng); });
    Eigen::VectorXd x = rhs;
    f.Solve(x);
    const Eigen::VectorXd dense = a.fullPivLu().solve(rhs);
    EXPECT_LE((x - dense).norm(), 1e-8 * (1.0 + dense.norm())) << trial;
    EXPECT_LE((a * x - rhs).norm(), 1e-8 * (1.0 + rhs.norm())) << trial;
  }
}

TEST(BandedLdltTest, AnIndefiniteMatrixShowsItsNegativePivots) {
  // diag(2, -3, 5) with a coupling: the signs of the eigenvalues.
  Eigen::Matrix3d a;
  a << 2, 1, 0, 1, -3, 0.5, 0, 0.5, 5;
  BandedLdlt f(3, 1);
  Load(a, 1, &f);
  ASSERT_TRUE(f.Factor());
  EXPECT_EQ(f.inertia().positive, 2);
  EXPECT_EQ(f.inertia().negative, 1);
  Eigen::VectorXd x = Eigen::Vector3d(1, 2, 3);
  f.Solve(x);
  EXPECT_LE((a * x - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(BandedLdltTest, AZeroPivotIsReportedNotDividedBy) {
  // [[1, 1], [1, 1]] is singular: the second pivot is 0.
  BandedLdlt f(2, 1);
  f.at(0, 0) = 1.0;
  f.at(1, 0) = 1.0;
  f.at(1, 1) = 1.0;
  EXPECT_FALSE(f.Factor());
  EXPECT_EQ(f.inertia().zero, 1);
  EXPECT_EQ(f.inertia().positive, 1);
}

TEST(BandedLdltTest, AnEntryOutsideTheBandIsRefused) {
  BandedLdlt f(5, 1);
  EXPECT_THROW(f.at(3, 0), std::out_of_range);
  EXPECT_THROW(f.at(0, 5), std::out_of_range);
  EXPECT_EQ(static_cast<const BandedLdlt&>(f).at(3, 0), 0.0);
}

TEST(BandedLdltTest, ABandWiderThanTheMatrixIsTheDenseCase) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(6, 6, [&] { return g(rng); });
  const Eigen::MatrixXd a = m * m.transpose() + Eigen::MatrixXd::Identity(6, 6);
  BandedLdlt f(6, 40);
  EXPECT_EQ(f.half_bandwidth(), 5);
  Load(a, 5, &f);
  ASSERT_TRUE(f.Factor());
  EXPECT_EQ(f.inertia().positive, 6);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(6);
  f.Solve(x);
  EXPECT_LE((a * x - Eigen::VectorXd::Ones(6)).norm(), 1e-10);
}

}  // namespace
}  // namespace evacsim::guidance
