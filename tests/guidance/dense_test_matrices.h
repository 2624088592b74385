// Dense matrices for the factorization tests: random ones, and the
// eigenvalue view they are checked against (the inertia, signs counted at
// 1e-10 of the largest magnitude, and the conditioning).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <random>
#include <string>

#include "guidance/solvers/bunch_kaufman.h"

namespace evacsim::guidance::test_support {

inline Eigen::MatrixXd Uniform(int rows, int cols, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = u(rng);
  }
  return m;
}

inline Eigen::MatrixXd Symmetric(int n, std::mt19937& rng) {
  const Eigen::MatrixXd m = Uniform(n, n, rng);
  return 0.5 * (m + m.transpose());
}

struct Spectrum {
  Inertia inertia;
  double condition = 0.0;  // max |lambda| / min |lambda|
  double inverse_norm = 0.0;
};

inline Spectrum SpectrumOf(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
  Spectrum s;
  const double big = lambda.cwiseAbs().maxCoeff(), small = lambda.cwiseAbs().minCoeff();
  const double zero = 1e-10 * std::max(big, 1e-300);
  for (int i = 0; i < int(lambda.size()); ++i) {
    if (lambda[i] > zero) {
      ++s.inertia.positive;
    } else if (lambda[i] < -zero) {
      ++s.inertia.negative;
    } else {
      ++s.inertia.zero;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  s.condition = small > 0.0 ? big / small : inf;
  s.inverse_norm = small > 0.0 ? 1.0 / small : inf;
  return s;
}

inline void ExpectInertia(const Inertia& got, const Inertia& want, const std::string& what) {
  EXPECT_EQ(got.positive, want.positive) << what;
  EXPECT_EQ(got.negative, want.negative) << what;
  EXPECT_EQ(got.zero, want.zero) << what;
}

}  // namespace evacsim::guidance::test_support
