// P A P' = L D L' of a small dense symmetric indefinite matrix, with
// Bunch-Kaufman pivoting (1x1 and 2x2 pivots), and its inertia. It factors
// the per-stage Schur complements of the NMPC's KKT matrix: those have zero
// diagonals (a state that only a defect constrains), so a factor without
// pivoting breaks down on them, and a 2x2 pivot is what pairs such a state
// with the defect row that fixes it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

namespace evacsim::guidance {

struct Inertia {
  int positive = 0, negative = 0, zero = 0;
};

class BunchKaufman {
 public:
  static constexpr int kMaxSize = 16;
  using Matrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxSize, kMaxSize>;

  // Factors the symmetric matrix whose lower triangle `a` holds. A pivot
  // (1x1, or the determinant of a 2x2 one) at or below pivot_tolerance times
  // the size of its row counts as zero: the factor is then unusable and
  // Factor returns false. A row's size is its largest entry in `a`, or
  // row_scale[i] when given: a Schur complement whose entries cancelled to
  // rounding must be judged against what was subtracted, not against the
  // noise left. Does not allocate.
  bool Factor(const Matrix& a, double pivot_tolerance = 1e-13, const double* row_scale = nullptr);
  int size() const { return n_; }
  const Inertia& inertia() const { return inertia_; }

  // x := A^-1 x for a vector of size n.
  void Solve(double* x) const;
  // The halves of A^-1 = P' L^-T D^-1 L^-1 P that a Schur complement
  // B' A^-1 B needs, as (L^-1 P B)' D^-1 (L^-1 P B): b (n x cols) :=
  // L^-1 P b, and d := D^-1 b.
  void ForwardSolve(Matrix* b) const;
  void DiagonalSolve(const Matrix& b, Matrix* d) const;

 private:
  // The steps of Factor.
  void ZeroPivotScales(double pivot_tolerance, const double* row_scale,
                       std::array<double, kMaxSize>* scale) const;
  int ChoosePivot(int k);
  void Interchange(int p, int q);
  // Eliminate with the pivot at k (rows k, k + 1 for a 2x2); false if it is zero.
  bool Eliminate1x1(int k, const std::array<double, kMaxSize>& scale);
  bool Eliminate2x2(int k, const std::array<double, kMaxSize>& scale, double pivot_tolerance);
  // The working matrix's entry (i, j), and |entry| of the symmetric matrix
  // whose lower triangle it holds.
  double& At(int i, int j) { return w_[i + kMaxSize * j]; }
  double At(int i, int j) const { return w_[i + kMaxSize * j]; }
  double Entry(int i, int j) const { return std::abs(i >= j ? At(i, j) : At(j, i)); }

  // On a vector already permuted (P x): L z = y and D w = z, in place.
  void LowerSolve(double* y) const;
  void DiagonalSolve(double* y) const;

  int n_ = 0;
  // The working matrix, column-major with leading dimension kMaxSize: L
  // below the diagonal, D on it (and below it at 2x2 pivots). Plain loops on
  // a fixed array: at this size Eigen's dynamic-size kernels cost more in
  // set-up than in arithmetic.
  std::array<double, kMaxSize * kMaxSize> w_{};
  std::array<int, kMaxSize> perm_{};           // position i holds original row perm_[i]
  std::array<std::int8_t, kMaxSize> pivot_{};  // 1: 1x1 at i; 2: 2x2 at i, i + 1; 0: its second
  Inertia inertia_;
};

}  // namespace evacsim::guidance
