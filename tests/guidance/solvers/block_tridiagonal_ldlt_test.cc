// BlockTridiagonalLdlt vs the dense matrix: Solve, Multiply, inertia, singular input, block sizes.
#include "guidance/solvers/block_tridiagonal_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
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
using Block = BlockTridiagonalLdlt::Block;

constexpr int kMax = BunchKaufman::kMaxSize;

int Int(int lo, int hi, std::mt19937& rng) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

// A diagonal block of one of five kinds: random, definite, indefinite with a
// strong diagonal, [0 B'; B H] (zero leading diagonal), zero diagonal.
MatrixXd DiagonalBlock(int n, int kind, std::mt19937& rng) {
  switch (kind) {
    case 0: return 2.0 * Symmetric(n, rng);
    case 1: {
      const MatrixXd m = Uniform(n, n, rng);
      return m * m.transpose() + 0.5 * MatrixXd::Identity(n, n);
    }
    case 2: {
      MatrixXd a = Symmetric(n, rng);
      for (int i = 0; i < n; ++i) a(i, i) += (Int(0, 1, rng) ? 3.0 : -3.0);
      return a;
    }
    case 3: {
      if (n < 2) return MatrixXd::Zero(n, n);
      const int p = Int(1, n / 2, rng), q = n - p;
      MatrixXd a = MatrixXd::Zero(n, n);
      const MatrixXd b = Uniform(q, p, rng);
      a.bottomLeftCorner(q, p) = b;
      a.topRightCorner(p, q) = b.transpose();
      a.bottomRightCorner(q, q) = Symmetric(q, rng);
      return a;
    }
    default: {
      MatrixXd a = 2.0 * Symmetric(n, rng);
      a.diagonal().setZero();
      return a;
    }
  }
}

// A(k, k - 1), often with leading zero columns (as in a stage layout, where
// only the tail of block k - 1 couples forward), sometimes all zero, and
// sometimes with a zero column past a non-zero one.
MatrixXd LowerBlock(int rows, int cols, std::mt19937& rng) {
  MatrixXd b = Uniform(rows, cols, rng);
  switch (Int(0, 5, rng)) {
    case 0: break;
    case 1:
    case 2: b.leftCols(Int(1, cols, rng) - 1).setZero(); break;
    case 3: b.leftCols(cols - 1).setZero(); break;
    case 4: b.setZero(); break;
    default: {
      const int lead = Int(0, cols - 1, rng);
      b.leftCols(lead).setZero();
      if (lead + 2 < cols) b.col(Int(lead + 1, cols - 1, rng)).setZero();
      break;
    }
  }
  return b;
}

struct Banded {
  std::vector<int> sizes;
  std::vector<MatrixXd> diagonal, lower;  // full symmetric diagonal blocks; lower[0] unused

  int Offset(int k) const {
    int o = 0;
    for (int i = 0; i < k; ++i) o += sizes[i];
    return o;
  }
  MatrixXd Dense() const {
    const int n = Offset(int(sizes.size()));
    MatrixXd a = MatrixXd::Zero(n, n);
    for (int k = 0; k < int(sizes.size()); ++k) {
      a.block(Offset(k), Offset(k), sizes[k], sizes[k]) = diagonal[k];
      if (k > 0) {
        a.block(Offset(k), Offset(k - 1), sizes[k], sizes[k - 1]) = lower[k];
        a.block(Offset(k - 1), Offset(k), sizes[k - 1], sizes[k]) = lower[k].transpose();
      }
    }
    return a;
  }
  // The Schur complements of the elimination from the last block down to
  // block `last`, densely.
  std::vector<MatrixXd> Schur(int last = 0) const {
    const int blocks = int(sizes.size());
    std::vector<MatrixXd> s(blocks);
    for (int k = blocks - 1; k >= last; --k) {
      s[k] = diagonal[k];
      if (k + 1 < blocks) {
        s[k] -= lower[k + 1].transpose() * Eigen::FullPivLU<MatrixXd>(s[k + 1]).solve(lower[k + 1]);
      }
    }
    return s;
  }
};

std::vector<int> RandomSizes(std::mt19937& rng) {
  const int blocks = Int(1, 8, rng);
  std::vector<int> sizes(blocks);
  const int style = Int(0, 4, rng);
  for (int& s : sizes) {
    s = style == 0 ? kMax : style == 1 ? Int(1, 3, rng) : Int(1, kMax, rng);
  }
  return sizes;
}

Banded RandomBanded(const std::vector<int>& sizes, std::mt19937& rng) {
  Banded b;
  b.sizes = sizes;
  const int kind = Int(0, 5, rng);  // 5: a kind per block
  for (int k = 0; k < int(sizes.size()); ++k) {
    b.diagonal.push_back(DiagonalBlock(sizes[k], kind == 5 ? Int(0, 4, rng) : kind, rng));
    b.lower.push_back(k == 0 ? MatrixXd() : LowerBlock(sizes[k], sizes[k - 1], rng));
  }
  return b;
}

// The matrix is well conditioned, and so is every Schur complement the
// elimination meets (an unpivoted block elimination needs that): the 1e-9
// checks then measure the factor.
bool WellConditioned(const Banded& b) {
  if (SpectrumOf(b.Dense()).condition > 1e6) return false;
  for (const MatrixXd& s : b.Schur()) {
    if (SpectrumOf(s).condition > 1e5) return false;
  }
  return true;
}

// Loads `b` into `ldlt`, the diagonal blocks' upper triangles filled with
// garbage (only the lower ones are to be read).
void Load(const Banded& b, BlockTridiagonalLdlt* ldlt, std::mt19937& rng) {
  std::uniform_real_distribution<double> garbage(-1e3, 1e3);
  for (int k = 0; k < ldlt->blocks(); ++k) {
    Block& d = ldlt->diagonal(k);
    d = b.diagonal[k];
    for (int j = 1; j < b.sizes[k]; ++j) {
      for (int i = 0; i < j; ++i) d(i, j) = garbage(rng);
    }
    if (k > 0) ldlt->lower(k) = b.lower[k];
  }
}

std::string Describe(const Banded& b, int c) {
  std::string s = "case " + std::to_string(c) + " sizes";
  for (int n : b.sizes) s += " " + std::to_string(n);
  return s;
}

// Factor, Solve, Multiply and the inertia of `b` against dense Eigen.
void CheckAgainstDense(const Banded& b, BlockTridiagonalLdlt& ldlt, std::mt19937& rng,
                       const std::string& what) {
  const MatrixXd a = b.Dense();
  ASSERT_EQ(ldlt.size(), int(a.rows())) << what;
  ASSERT_TRUE(ldlt.Factor()) << what;
  ExpectInertia(ldlt.inertia(), SpectrumOf(a).inertia, what);

  // Factor leaves the blocks as they were set.
  for (int k = 0; k < ldlt.blocks(); ++k) {
    const MatrixXd d = ldlt.diagonal(k);
    EXPECT_EQ(MatrixXd(d.triangularView<Eigen::Lower>()),
              MatrixXd(b.diagonal[k].triangularView<Eigen::Lower>()))
        << what << " block " << k;
    if (k > 0) {
      EXPECT_EQ(MatrixXd(ldlt.lower(k)), b.lower[k]) << what << " block " << k;
    }
  }

  const Eigen::PartialPivLU<MatrixXd> lu(a);
  for (int r = 0; r < 3; ++r) {
    const VectorXd x = Uniform(int(a.rows()), 1, rng);
    VectorXd y(a.rows());
    ldlt.Multiply(x, y);
    EXPECT_LE((y - a * x).norm(), 1e-13 * a.norm() * x.norm()) << what;

    const VectorXd rhs = Uniform(int(a.rows()), 1, rng);
    const VectorXd want = lu.solve(rhs);
    VectorXd got = rhs;
    ldlt.Solve(got);
    EXPECT_LE((got - want).norm(), 1e-9 * want.norm()) << what;
  }
}

TEST(BlockTridiagonalLdltTest, SolveMultiplyAndInertiaMatchTheDenseMatrix) {
  std::mt19937 rng(8675309);
  int cases = 0, rejected = 0, saddle_blocks = 0, zero_lead = 0;
  while (cases < 300) {
    const Banded b = RandomBanded(RandomSizes(rng), rng);
    if (!WellConditioned(b)) {
      ++rejected;
      continue;
    }
    for (int k = 0; k < int(b.sizes.size()); ++k) {
      if (b.diagonal[k](0, 0) == 0.0) ++saddle_blocks;
      if (k > 0 && b.lower[k].col(0).isZero(0.0)) ++zero_lead;
    }
    BlockTridiagonalLdlt ldlt(b.sizes);
    EXPECT_EQ(ldlt.blocks(), int(b.sizes.size()));
    for (int k = 0; k < ldlt.blocks(); ++k) {
      EXPECT_EQ(ldlt.block_size(k), b.sizes[k]);
      EXPECT_EQ(ldlt.offset(k), b.Offset(k));
    }
    Load(b, &ldlt, rng);
    CheckAgainstDense(b, ldlt, rng, Describe(b, cases));
    if (testing::Test::HasFatalFailure()) return;
    ++cases;
  }
  // The draws do cover what they are meant to.
  EXPECT_GT(saddle_blocks, 100);
  EXPECT_GT(zero_lead, 200);
  EXPECT_LT(rejected, cases);
}

// One object factored again and again: the coupled columns of each A(k, k-1)
// are found afresh each time, whether its leading zero columns grow, shrink
// or vanish, and SetZero clears the old values.
TEST(BlockTridiagonalLdltTest, RefactorsWithChangingLeadingZeroColumns) {
  std::mt19937 rng(1618);
  const std::vector<int> sizes = {13, 14, 14, 14, 14, 13};
  BlockTridiagonalLdlt ldlt(sizes);
  int cases = 0;
  while (cases < 60) {
    Banded b = RandomBanded(sizes, rng);
    for (int k = 1; k < int(sizes.size()); ++k) {
      b.lower[k] = Uniform(sizes[k], sizes[k - 1], rng);
      // Cycle through all zero, a zero tail band, and none.
      const int lead = (cases + k) % 3 == 0 ? 0 : Int(1, sizes[k - 1] - 1, rng);
      b.lower[k].leftCols(lead).setZero();
    }
    if (!WellConditioned(b)) continue;
    ldlt.SetZero();
    for (int k = 0; k < ldlt.blocks(); ++k) {
      EXPECT_TRUE(ldlt.diagonal(k).isZero(0.0));
      if (k > 0) {
        EXPECT_TRUE(ldlt.lower(k).isZero(0.0));
      }
    }
    Load(b, &ldlt, rng);
    CheckAgainstDense(b, ldlt, rng, Describe(b, cases));
    if (testing::Test::HasFatalFailure()) return;
    ++cases;
  }
}

// A block layout where nothing but the last column of a block couples
// forward: a chain of single entries, the narrowest the class can exploit.
TEST(BlockTridiagonalLdltTest, SingleCouplingColumn) {
  std::mt19937 rng(2718);
  for (int c = 0; c < 40; ++c) {
    Banded b = RandomBanded(RandomSizes(rng), rng);
    for (int k = 1; k < int(b.sizes.size()); ++k) {
      b.lower[k].setZero();
      b.lower[k].col(b.sizes[k - 1] - 1) = Uniform(b.sizes[k], 1, rng);
    }
    if (!WellConditioned(b)) {
      --c;
      continue;
    }
    BlockTridiagonalLdlt ldlt(b.sizes);
    Load(b, &ldlt, rng);
    CheckAgainstDense(b, ldlt, rng, Describe(b, c));
    if (testing::Test::HasFatalFailure()) return;
  }
}

// `b` with A(k, k) := B' S^-1 B + C (B = A(k + 1, k), S the dense Schur
// complement of block k + 1): the elimination then meets S_k = C, up to
// rounding. For k = 0 a singular C makes the matrix singular; for k > 0 the
// matrix may be regular, but the block elimination breaks down all the same.
Banded WithSchurComplement(const Banded& b, int k, const MatrixXd& c) {
  Banded s = b;
  const MatrixXd schur = b.Schur()[k + 1];
  const MatrixXd coupling =
      b.lower[k + 1].transpose() * Eigen::FullPivLU<MatrixXd>(schur).solve(b.lower[k + 1]);
  s.diagonal[k] = c + 0.5 * (coupling + coupling.transpose());
  return s;
}

// How near the elimination of `b` from the last block comes to breaking
// down, densely: min |lambda| of a Schur complement over the largest entry
// of its own rows (the scale BunchKaufman::Factor measures a pivot against),
// the least over the blocks, up to the first one below 1e-12.
double SchurSingularity(const Banded& b) {
  double worst = std::numeric_limits<double>::infinity();
  MatrixXd s;
  for (int k = int(b.sizes.size()) - 1; k >= 0 && worst >= 1e-12; --k) {
    MatrixXd next = b.diagonal[k];
    if (k + 1 < int(b.sizes.size())) {
      next -= b.lower[k + 1].transpose() * Eigen::FullPivLU<MatrixXd>(s).solve(b.lower[k + 1]);
    }
    s = next;
    const double small = Eigen::SelfAdjointEigenSolver<MatrixXd>(s, Eigen::EigenvaluesOnly)
                             .eigenvalues()
                             .cwiseAbs()
                             .minCoeff();
    worst = std::min(worst, small / std::max(s.cwiseAbs().maxCoeff(), 1e-300));
  }
  return worst;
}

TEST(BlockTridiagonalLdltTest, SingularMatricesFailToFactor) {
  std::mt19937 rng(1414);
  int shifted = 0, through_coupling = 0, skipped = 0;
  auto expect_singular = [&](const Banded& b, double tolerance, const std::string& what) {
    BlockTridiagonalLdlt ldlt(b.sizes);
    Load(b, &ldlt, rng);
    EXPECT_FALSE(ldlt.Factor(tolerance)) << what;
    EXPECT_GE(ldlt.inertia().zero, 1) << what;
  };
  // Numerically singular draws are asked to fail only where the Schur
  // complement that breaks down is singular against its own entries (the
  // contract of BunchKaufman::Factor); the cancelled case is
  // CancelledSchurComplementFailsToFactor.
  auto singular_enough = [&](const Banded& b) {
    if (SchurSingularity(b) < 1e-12) return true;
    ++skipped;
    return false;
  };
  for (int c = 0; c < 60; ++c) {
    Banded b = RandomBanded(RandomSizes(rng), rng);
    if (!WellConditioned(b)) {
      --c;
      continue;
    }
    const int blocks = int(b.sizes.size());
    // An exact zero row and column in one block (and the couplings to it):
    // the Schur complement of that block keeps it exactly.
    {
      Banded z = b;
      const int k = Int(0, blocks - 1, rng), i = Int(0, b.sizes[k] - 1, rng);
      z.diagonal[k].row(i).setZero();
      z.diagonal[k].col(i).setZero();
      if (k > 0) z.lower[k].row(i).setZero();
      if (k + 1 < blocks) z.lower[k + 1].col(i).setZero();
      ASSERT_EQ(SpectrumOf(z.Dense()).inertia.zero, 1);
      expect_singular(
          z, 1e-13,
          Describe(z, c) + " zero row " + std::to_string(i) + " in block " + std::to_string(k));
    }
    // A - lambda I for an eigenvalue lambda: the same block structure.
    {
      Banded e = b;
      const VectorXd lambda =
          Eigen::SelfAdjointEigenSolver<MatrixXd>(b.Dense(), Eigen::EigenvaluesOnly).eigenvalues();
      const double shift = lambda[Int(0, int(lambda.size()) - 1, rng)];
      for (MatrixXd& d : e.diagonal) d.diagonal().array() -= shift;
      if (singular_enough(e)) {
        expect_singular(e, 1e-10, Describe(e, c) + " shifted by an eigenvalue");
        ++shifted;
      }
    }
    // A Schur complement singular through the coupling: S_k = C with C of
    // rank 1..n-1.
    if (blocks >= 2) {
      const int k = Int(0, blocks - 2, rng), n = b.sizes[k];
      if (n >= 2) {
        const int rank = Int(1, n - 1, rng);
        const MatrixXd u = Uniform(n, rank, rng);
        const Banded s =
            WithSchurComplement(b, k, (Int(0, 1, rng) ? 1.0 : -1.0) * u * u.transpose());
        if (singular_enough(s)) {
          expect_singular(s, 1e-10,
                          Describe(s, c) + " rank " + std::to_string(rank) +
                              " Schur complement of " + std::to_string(k));
          ++through_coupling;
        }
      }
    }
  }
  EXPECT_GT(shifted, 45);
  EXPECT_GT(through_coupling, 30);
  EXPECT_LT(skipped, 20);
}

// A Schur complement that cancels to rounding is singular, though its
// entries (all noise) look like sound pivots against their own rows: the
// pivots are judged against the rows before the subtraction
// (BunchKaufman::Factor's row_scale), as one block holding the whole 2 x 2
// matrix judges them against its 0.1 and 3.
TEST(BlockTridiagonalLdltTest, CancelledSchurComplementFailsToFactor) {
  // [0.01 / 3, 0.1; 0.1, 3]: singular to rounding (3 a00 - 0.1^2 evaluates to 0).
  const double a00 = 0.1 * 0.1 / 3.0;
  BunchKaufman whole;
  BunchKaufman::Matrix m(2, 2);
  m << a00, 0.0, 0.1, 3.0;
  EXPECT_FALSE(whole.Factor(m));  // one block sees the scale of the rows
  BlockTridiagonalLdlt ldlt({1, 1});
  ldlt.diagonal(0)(0, 0) = a00;
  ldlt.lower(1)(0, 0) = 0.1;
  ldlt.diagonal(1)(0, 0) = 3.0;
  EXPECT_FALSE(ldlt.Factor());            // fails: true
  EXPECT_EQ(ldlt.inertia().zero, 1);      // fails: 0
  EXPECT_EQ(ldlt.inertia().positive, 1);  // fails: 2

  // Random matrices with A(k, k) = B' S^-1 B, so that S_k = 0 but for
  // rounding (to 1e-13 of A(k, k)). Those whose S_k keeps exact zeros (from
  // zero columns of B) are rejected; 4 of these 20, noise throughout, are
  // accepted even at a pivot tolerance of 1e-10.
  std::mt19937 rng(1415);
  for (int c = 0; c < 20; ++c) {
    std::vector<int> sizes = RandomSizes(rng);
    if (sizes.size() < 2) sizes.push_back(Int(1, kMax, rng));
    Banded b = RandomBanded(sizes, rng);
    const int k = Int(0, int(sizes.size()) - 2, rng);
    if (b.lower[k + 1].isZero(0.0)) b.lower[k + 1] = Uniform(sizes[k + 1], sizes[k], rng);
    if (!WellConditioned(b)) {
      --c;
      continue;
    }
    const Banded s = WithSchurComplement(b, k, MatrixXd::Zero(sizes[k], sizes[k]));
    const std::string what = Describe(s, c) + " S_" + std::to_string(k) + " = 0";
    // The test's premise: densely, S_k is zero to 1e-13 of A(k, k).
    EXPECT_LT(s.Schur(k)[k].norm(), 1e-13 * s.diagonal[k].norm()) << what;
    BlockTridiagonalLdlt l(sizes);
    Load(s, &l, rng);
    EXPECT_FALSE(l.Factor(1e-10)) << what;
  }
}

TEST(BlockTridiagonalLdltTest, BlockSizesOutsideOneToSixteenThrow) {
  EXPECT_THROW((BlockTridiagonalLdlt({0})), std::invalid_argument);
  EXPECT_THROW((BlockTridiagonalLdlt({17})), std::invalid_argument);
  EXPECT_THROW((BlockTridiagonalLdlt({-1})), std::invalid_argument);
  EXPECT_THROW((BlockTridiagonalLdlt({4, 0, 3})), std::invalid_argument);
  EXPECT_THROW((BlockTridiagonalLdlt({4, 3, 17})), std::invalid_argument);
  EXPECT_THROW((BlockTridiagonalLdlt(std::vector<int>{})), std::invalid_argument);
  EXPECT_NO_THROW((BlockTridiagonalLdlt({1})));
  EXPECT_NO_THROW((BlockTridiagonalLdlt({16})));
  const BlockTridiagonalLdlt ldlt({16, 1, 16});
  EXPECT_EQ(ldlt.blocks(), 3);
  EXPECT_EQ(ldlt.size(), 33);
  EXPECT_EQ(ldlt.offset(2), 17);
  EXPECT_EQ(ldlt.block_size(1), 1);
}

}  // namespace
}  // namespace evacsim::guidance
