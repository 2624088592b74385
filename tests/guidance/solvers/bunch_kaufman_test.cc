// BunchKaufman vs dense Eigen: solves, B' A^-1 B halves, inertia, singular input, lower-only reads.
#include "guidance/solvers/bunch_kaufman.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/guidance/dense_test_matrices.h"

namespace evacsim::guidance {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test_support::ExpectInertia;
using test_support::Spectrum;
using test_support::SpectrumOf;
using test_support::Symmetric;
using test_support::Uniform;
using Matrix = BunchKaufman::Matrix;

enum class Kind {
  kDefinite,      // Q diag(lambda) Q', lambda > 0
  kIndefinite,    // Q diag(lambda) Q', lambda of both signs
  kRandom,        // independent uniform entries
  kSaddle,        // [0 B'; B H]: a zero leading block
  kZeroDiagonal,  // uniform entries off the diagonal, zeros on it
};

const char* Name(Kind kind) {
  switch (kind) {
    case Kind::kDefinite: return "definite";
    case Kind::kIndefinite: return "indefinite";
    case Kind::kRandom: return "random";
    case Kind::kSaddle: return "saddle";
    case Kind::kZeroDiagonal: return "zero-diagonal";
  }
  return "?";
}

constexpr Kind kKinds[] = {Kind::kDefinite, Kind::kIndefinite, Kind::kRandom, Kind::kSaddle,
                           Kind::kZeroDiagonal};

MatrixXd Orthogonal(int n, std::mt19937& rng) {
  const Eigen::HouseholderQR<MatrixXd> qr(Uniform(n, n, rng));
  return qr.householderQ() * MatrixXd::Identity(n, n);
}

// Q diag(lambda) Q' with |lambda| in [0.1, 10]; `negative` of them negative
// and `zeros` of them zero.
MatrixXd WithSpectrum(int n, int negative, int zeros, std::mt19937& rng) {
  std::uniform_real_distribution<double> mag(0.1, 10.0);
  VectorXd lambda(n);
  for (int i = 0; i < n; ++i)
    lambda[i] = i < zeros ? 0.0 : (i < zeros + negative ? -1 : 1) * mag(rng);
  std::shuffle(lambda.data(), lambda.data() + n, rng);
  const MatrixXd q = Orthogonal(n, rng);
  const MatrixXd a = q * lambda.asDiagonal() * q.transpose();
  return 0.5 * (a + a.transpose());
}

MatrixXd Make(Kind kind, int n, std::mt19937& rng) {
  switch (kind) {
    case Kind::kDefinite: return WithSpectrum(n, 0, 0, rng);
    case Kind::kIndefinite:
      return WithSpectrum(n, std::uniform_int_distribution<int>(0, n)(rng), 0, rng);
    case Kind::kRandom: return Symmetric(n, rng);
    case Kind::kSaddle: {
      // p <= q so that B (q x p) can have full column rank.
      const int p = std::uniform_int_distribution<int>(1, std::max(1, n / 2))(rng), q = n - p;
      MatrixXd a = MatrixXd::Zero(n, n);
      if (q == 0) return a;  // n == 1: singular, never asked for
      const MatrixXd b = Uniform(q, p, rng);
      a.bottomLeftCorner(q, p) = b;
      a.topRightCorner(p, q) = b.transpose();
      a.bottomRightCorner(q, q) = Symmetric(q, rng);
      return a;
    }
    case Kind::kZeroDiagonal: {
      MatrixXd a = Symmetric(n, rng);
      a.diagonal().setZero();
      return a;
    }
  }
  return {};
}

// A well-conditioned (cond <= 1e5) matrix of the kind: the solution checks
// at 1e-9 then measure the factor, not the conditioning.
MatrixXd MakeWellConditioned(Kind kind, int n, std::mt19937& rng, int* rejected) {
  for (;;) {
    MatrixXd a = Make(kind, n, rng);
    if (SpectrumOf(a).condition <= 1e5) return a;
    ++*rejected;
  }
}

// The lower triangle of `a`, the upper one filled with `garbage`.
Matrix LowerOnly(const MatrixXd& a, double garbage) {
  Matrix m = a;
  for (int j = 1; j < int(a.cols()); ++j) {
    for (int i = 0; i < j; ++i) m(i, j) = garbage;
  }
  return m;
}

Matrix LowerOnlyRandom(const MatrixXd& a, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  Matrix m = a;
  for (int j = 1; j < int(a.cols()); ++j) {
    for (int i = 0; i < j; ++i) m(i, j) = u(rng);
  }
  return m;
}

std::string Describe(Kind kind, int n, int rep) {
  return std::string(Name(kind)) + " n=" + std::to_string(n) + " rep=" + std::to_string(rep);
}

constexpr int kReps = 8;

TEST(BunchKaufmanTest, SolveMatchesDenseLuAndInertiaMatchesEigenvalueSigns) {
  std::mt19937 rng(1234567);
  BunchKaufman bk;  // one object throughout: a factor must not depend on the last one
  int cases = 0, rejected = 0;
  for (int rep = 0; rep < kReps; ++rep) {
    for (int n = 1; n <= BunchKaufman::kMaxSize; ++n) {
      for (Kind kind : kKinds) {
        if (n == 1 && (kind == Kind::kSaddle || kind == Kind::kZeroDiagonal)) continue;
        const std::string what = Describe(kind, n, rep);
        const MatrixXd a = MakeWellConditioned(kind, n, rng, &rejected);
        ASSERT_TRUE(bk.Factor(LowerOnlyRandom(a, rng))) << what;
        EXPECT_EQ(bk.size(), n) << what;
        ExpectInertia(bk.inertia(), SpectrumOf(a).inertia, what);

        const Eigen::FullPivLU<MatrixXd> lu(a);
        for (int r = 0; r < 2; ++r) {
          const VectorXd b = Uniform(n, 1, rng);
          const VectorXd want = lu.solve(b);
          VectorXd x = b;
          bk.Solve(x.data());
          EXPECT_LE((x - want).norm(), 1e-9 * want.norm()) << what;
          EXPECT_LE((a * x - b).norm(), 1e-12 * a.norm() * x.norm()) << what;
        }
        ++cases;
      }
    }
  }
  // Most draws must be usable as they come.
  EXPECT_LT(rejected, cases / 4);
}

TEST(BunchKaufmanTest, ForwardAndDiagonalSolveGiveTheSchurComplement) {
  std::mt19937 rng(7654321);
  BunchKaufman bk;
  int cases = 0, rejected = 0;
  for (int rep = 0; rep < kReps; ++rep) {
    for (int n = 1; n <= BunchKaufman::kMaxSize; ++n) {
      for (Kind kind : kKinds) {
        if (n == 1 && (kind == Kind::kSaddle || kind == Kind::kZeroDiagonal)) continue;
        const std::string what = Describe(kind, n, rep);
        const MatrixXd a = MakeWellConditioned(kind, n, rng, &rejected);
        ASSERT_TRUE(bk.Factor(LowerOnlyRandom(a, rng))) << what;
        const int cols = std::uniform_int_distribution<int>(1, BunchKaufman::kMaxSize)(rng);
        MatrixXd b = Uniform(n, cols, rng);
        // Leading zero rows and columns, as the block elimination's B has.
        if (rep % 2 == 1) b.topRows(std::uniform_int_distribution<int>(0, n - 1)(rng)).setZero();
        if (rep % 4 == 3)
          b.leftCols(std::uniform_int_distribution<int>(0, cols - 1)(rng)).setZero();

        Matrix y = b;
        bk.ForwardSolve(&y);
        ASSERT_EQ(y.rows(), n) << what;
        ASSERT_EQ(y.cols(), cols) << what;
        Matrix d;
        bk.DiagonalSolve(y, &d);
        ASSERT_EQ(d.rows(), n) << what;
        ASSERT_EQ(d.cols(), cols) << what;
        const MatrixXd got = y.transpose() * d;
        const MatrixXd want = b.transpose() * Eigen::FullPivLU<MatrixXd>(a).solve(b);
        const double scale = b.squaredNorm() * SpectrumOf(a).inverse_norm;
        EXPECT_LE((got - want).norm(), 1e-10 * scale) << what;
        EXPECT_LE((got - want).norm(), 1e-9 * std::max(want.norm(), 1e-3 * scale)) << what;

        // With B = I the halves make A^-1 itself.
        Matrix identity = MatrixXd::Identity(n, n);
        bk.ForwardSolve(&identity);
        bk.DiagonalSolve(identity, &d);
        const MatrixXd inverse = identity.transpose() * d;
        EXPECT_LE((inverse * a - MatrixXd::Identity(n, n)).norm(), 1e-10 * SpectrumOf(a).condition)
            << what;
        ++cases;
      }
    }
  }
  EXPECT_LT(rejected, cases / 4);
}

// [0 1; 1 0] and its like have no usable 1x1 pivot at all: only a 2x2 one
// factors them.
TEST(BunchKaufmanTest, AllZeroDiagonalNeedsTwoByTwoPivots) {
  BunchKaufman bk;
  Matrix a(2, 2);
  a << 0.0, 1.0, 1.0, 0.0;
  ASSERT_TRUE(bk.Factor(a));
  ExpectInertia(bk.inertia(), {1, 1, 0}, "[0 1; 1 0]");
  double x[2] = {3.0, 5.0};
  bk.Solve(x);
  EXPECT_DOUBLE_EQ(x[0], 5.0);
  EXPECT_DOUBLE_EQ(x[1], 3.0);

  // [0 B'; B 0] with a square B: n positive and n negative eigenvalues.
  std::mt19937 rng(99);
  for (int p = 1; p <= BunchKaufman::kMaxSize / 2; ++p) {
    MatrixXd s = MatrixXd::Zero(2 * p, 2 * p);
    const MatrixXd b = Uniform(p, p, rng) + 2.0 * MatrixXd::Identity(p, p);
    s.bottomLeftCorner(p, p) = b;
    s.topRightCorner(p, p) = b.transpose();
    const std::string what = "[0 B'; B 0], p=" + std::to_string(p);
    ASSERT_TRUE(bk.Factor(LowerOnly(s, 0.0))) << what;
    ExpectInertia(bk.inertia(), {p, p, 0}, what);
    const VectorXd rhs = Uniform(2 * p, 1, rng);
    VectorXd x2 = rhs;
    bk.Solve(x2.data());
    const VectorXd want = Eigen::FullPivLU<MatrixXd>(s).solve(rhs);
    EXPECT_LE((x2 - want).norm(), 1e-9 * want.norm()) << what;
  }
}

// Checks a failed factor of the singular `a`: a zero counted, and what was
// counted before it a part of the true inertia (the rest is that of the
// Schur complement left).
void ExpectSingular(BunchKaufman& bk, const MatrixXd& a, double tolerance, std::mt19937& rng,
                    const std::string& what) {
  EXPECT_FALSE(bk.Factor(LowerOnlyRandom(a, rng), tolerance)) << what;
  const Inertia& in = bk.inertia();
  EXPECT_GE(in.zero, 1) << what;
  const Spectrum s = SpectrumOf(a);
  ASSERT_GE(s.inertia.zero, 1) << what << ": the test's matrix is not singular";
  EXPECT_LE(in.positive, s.inertia.positive) << what;
  EXPECT_LE(in.negative, s.inertia.negative) << what;
  EXPECT_LE(in.positive + in.negative + in.zero, int(a.rows())) << what;
}

// Singular in floating point too: the zero pivot comes out exactly zero.
TEST(BunchKaufmanTest, ExactlySingularMatricesAreRejectedWithAZeroPivot) {
  std::mt19937 rng(424242);
  BunchKaufman bk;
  for (int n = 1; n <= BunchKaufman::kMaxSize; ++n) {
    ExpectSingular(bk, MatrixXd::Zero(n, n), 1e-13, rng, "zero n=" + std::to_string(n));
    for (int rep = 0; rep < 4; ++rep) {
      for (Kind kind : kKinds) {
        // A zero row and column anywhere: the updates keep it zero.
        MatrixXd a = Make(kind, n, rng);
        const int j = std::uniform_int_distribution<int>(0, n - 1)(rng);
        a.row(j).setZero();
        a.col(j).setZero();
        ExpectSingular(bk, a, 1e-13, rng,
                       "zero row " + std::to_string(j) + " of " + Describe(kind, n, rep));
      }
    }
  }
  // A 2x2 pivot first, then an exactly zero 1x1: [0 1 1; 1 0 0; 1 0 0].
  MatrixXd a(3, 3);
  a << 0, 1, 1, 1, 0, 0, 1, 0, 0;
  ExpectSingular(bk, a, 1e-13, rng, "[0 1 1; 1 0 0; 1 0 0]");
}

// Singular in exact arithmetic: the last pivots are rounding errors, which
// element growth can lift above the default 1e-13 of a row's largest entry
// (2 of some 700 draws seen), so the test asks for 1e-10.
TEST(BunchKaufmanTest, RankDeficientMatricesAreRejectedWithAZeroPivot) {
  std::mt19937 rng(424243);
  BunchKaufman bk;
  for (int n = 2; n <= BunchKaufman::kMaxSize; ++n) {
    for (int rep = 0; rep < 8; ++rep) {
      // 1..n zero eigenvalues, the rest of either sign.
      const int zeros = std::uniform_int_distribution<int>(1, n)(rng);
      const int negative = std::uniform_int_distribution<int>(0, n - zeros)(rng);
      ExpectSingular(bk, WithSpectrum(n, negative, zeros, rng), 1e-10, rng,
                     "rank " + std::to_string(n - zeros) + " n=" + std::to_string(n));
      // A row and column that repeat another one.
      MatrixXd a = Make(kKinds[rep % 5], n, rng);
      const int i = std::uniform_int_distribution<int>(0, n - 1)(rng);
      const int j = (i + std::uniform_int_distribution<int>(1, n - 1)(rng)) % n;
      a.row(j) = a.row(i);
      a.col(j) = a.col(i);
      ExpectSingular(bk, a, 1e-10, rng,
                     "row " + std::to_string(j) + " repeats " + std::to_string(i) + " of " +
                         Describe(kKinds[rep % 5], n, rep));
      // [0 B'; B H] with B's columns dependent: [x; 0] with B x = 0 is a
      // null vector.
      if (n >= 3) {
        const int p = std::uniform_int_distribution<int>(2, std::max(2, n / 2))(rng), q = n - p;
        MatrixXd b = Uniform(q, p, rng);
        b.col(p - 1) = b.leftCols(p - 1) * Uniform(p - 1, 1, rng);
        MatrixXd s = MatrixXd::Zero(n, n);
        s.bottomLeftCorner(q, p) = b;
        s.topRightCorner(p, q) = b.transpose();
        s.bottomRightCorner(q, q) = Symmetric(q, rng);
        ExpectSingular(bk, s, 1e-10, rng, "dependent saddle n=" + std::to_string(n));
      }
    }
  }
}

// The upper triangle is never read: garbage there, NaN included, changes
// nothing, bit for bit.
TEST(BunchKaufmanTest, FactorReadsOnlyTheLowerTriangle) {
  std::mt19937 rng(31337);
  int rejected = 0;
  for (int n = 1; n <= BunchKaufman::kMaxSize; ++n) {
    for (Kind kind : kKinds) {
      if (n == 1 && (kind == Kind::kSaddle || kind == Kind::kZeroDiagonal)) continue;
      const std::string what = Describe(kind, n, 0);
      const MatrixXd a = MakeWellConditioned(kind, n, rng, &rejected);
      BunchKaufman clean, random, nan;
      ASSERT_TRUE(clean.Factor(a)) << what;
      ASSERT_TRUE(random.Factor(LowerOnlyRandom(a, rng))) << what;
      ASSERT_TRUE(nan.Factor(LowerOnly(a, std::numeric_limits<double>::quiet_NaN()))) << what;
      ExpectInertia(random.inertia(), clean.inertia(), what);
      ExpectInertia(nan.inertia(), clean.inertia(), what);

      const VectorXd b = Uniform(n, 1, rng);
      VectorXd x0 = b, x1 = b, x2 = b;
      clean.Solve(x0.data());
      random.Solve(x1.data());
      nan.Solve(x2.data());
      EXPECT_EQ(x1, x0) << what;
      EXPECT_EQ(x2, x0) << what;

      Matrix y0 = Uniform(n, 3, rng), y1 = y0, d0, d1;
      clean.ForwardSolve(&y0);
      nan.ForwardSolve(&y1);
      EXPECT_EQ(MatrixXd(y1), MatrixXd(y0)) << what;
      clean.DiagonalSolve(y0, &d0);
      nan.DiagonalSolve(y1, &d1);
      EXPECT_EQ(MatrixXd(d1), MatrixXd(d0)) << what;
    }
  }
}

}  // namespace
}  // namespace evacsim::guidance
