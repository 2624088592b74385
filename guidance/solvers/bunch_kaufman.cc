#include "guidance/solvers/bunch_kaufman.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evacsim::guidance {
namespace {

// Bunch and Kaufman's growth bound: (1 + sqrt(17)) / 8.
constexpr double kAlpha = 0.6403882032022076;
constexpr int kLd = BunchKaufman::kMaxSize;

// The solve with a 2 x 2 pivot [d11 d21; d21 d22] of determinant det, in
// place: the same formula builds L in Factor and applies D^-1 in the solves.
void SolvePivot2(double d11, double d21, double d22, double det, double* y0, double* y1) {
  const double a = *y0, b = *y1;
  *y0 = (d22 * a - d21 * b) / det;
  *y1 = (d11 * b - d21 * a) / det;
}

}  // namespace

bool BunchKaufman::Factor(const Matrix& a, double pivot_tolerance, const double* row_scale) {
  n_ = int(a.rows());
  inertia_ = {};
  // Only the lower triangle is kept and updated: half the work of the
  // trailing updates, with the interchanges done as LAPACK's dsytf2 does.
  for (int j = 0; j < n_; ++j) {
    for (int i = j; i < n_; ++i) At(i, j) = a(i, j);
  }
  for (int i = 0; i < n_; ++i) perm_[i] = i;
  std::array<double, kMaxSize> scale;
  ZeroPivotScales(pivot_tolerance, row_scale, &scale);
  int k = 0;
  while (k < n_) {
    const int size = ChoosePivot(k);
    if (size == 1 ? !Eliminate1x1(k, scale) : !Eliminate2x2(k, scale, pivot_tolerance)) {
      return false;
    }
    k += size;
  }
  return true;
}

// A pivot is zero against the size of its own row: the entries span many
// orders of magnitude (barrier terms of active bounds), so one scale for the
// whole matrix would call small but sound pivots zero.
void BunchKaufman::ZeroPivotScales(double pivot_tolerance, const double* row_scale,
                                   std::array<double, kMaxSize>* scale) const {
  for (int i = 0; i < n_; ++i) {
    double m = 0.0;
    for (int j = 0; j < n_; ++j) m = std::max(m, Entry(i, j));
    if (row_scale != nullptr) m = std::max(m, row_scale[i]);
    (*scale)[i] = pivot_tolerance * std::max(m, 1e-300);
  }
}

// Bunch and Kaufman's choice of a 1x1 or a 2x2 pivot at k, interchanged into
// place; returns its size.
int BunchKaufman::ChoosePivot(int k) {
  const double akk = std::abs(At(k, k));
  int imax = k;
  double colmax = 0.0;
  for (int i = k + 1; i < n_; ++i) {
    if (std::abs(At(i, k)) > colmax) colmax = std::abs(At(i, k)), imax = i;
  }
  int size = 1, swap_with = k;
  if (akk < kAlpha * colmax) {
    double rowmax = 0.0;
    for (int j = k; j < n_; ++j) {
      if (j != imax) rowmax = std::max(rowmax, Entry(imax, j));
    }
    if (akk * rowmax >= kAlpha * colmax * colmax) {
      // 1x1 at k after all: the growth of L stays bounded.
    } else if (std::abs(At(imax, imax)) >= kAlpha * rowmax) {
      swap_with = imax;
    } else {
      size = 2;
      swap_with = imax;
    }
  }
  const int t = k + size - 1;
  if (swap_with != t) {
    Interchange(t, swap_with);
    std::swap(perm_[t], perm_[swap_with]);
  }
  return size;
}

// The symmetric interchange of rows and columns p < q of the trailing matrix
// (and of the rows of L computed so far).
void BunchKaufman::Interchange(int p, int q) {
  std::swap(At(p, p), At(q, q));
  for (int j = 0; j < p; ++j) std::swap(At(p, j), At(q, j));
  for (int i = p + 1; i < q; ++i) std::swap(At(i, p), At(q, i));
  for (int i = q + 1; i < n_; ++i) std::swap(At(i, p), At(i, q));
}

bool BunchKaufman::Eliminate1x1(int k, const std::array<double, kMaxSize>& scale) {
  const double d = At(k, k);
  pivot_[k] = 1;
  if (std::abs(d) <= scale[perm_[k]]) {
    ++inertia_.zero;
    return false;
  }
  ++(d > 0 ? inertia_.positive : inertia_.negative);
  // Trailing update with the unscaled column, then scale it into L.
  for (int j = k + 1; j < n_; ++j) {
    const double f = At(j, k) / d;
    if (f == 0.0) continue;
    for (int i = j; i < n_; ++i) At(i, j) -= At(i, k) * f;
  }
  for (int i = k + 1; i < n_; ++i) At(i, k) /= d;
  return true;
}

bool BunchKaufman::Eliminate2x2(int k, const std::array<double, kMaxSize>& scale,
                                double pivot_tolerance) {
  const double d11 = At(k, k), d21 = At(k + 1, k), d22 = At(k + 1, k + 1);
  const double det = d11 * d22 - d21 * d21;
  pivot_[k] = 2;
  pivot_[k + 1] = 0;
  if (std::abs(det) <= scale[perm_[k]] * scale[perm_[k + 1]] / pivot_tolerance) {
    inertia_.zero += 2;
    return false;
  }
  if (det < 0) {
    ++inertia_.positive;
    ++inertia_.negative;
  } else {
    inertia_.positive += d11 + d22 > 0 ? 2 : 0;
    inertia_.negative += d11 + d22 > 0 ? 0 : 2;
  }
  // C = the two columns below the pivot; L = C D^-1; A22 -= L C'.
  for (int j = k + 2; j < n_; ++j) {
    double l0 = At(j, k), l1 = At(j, k + 1);
    SolvePivot2(d11, d21, d22, det, &l0, &l1);
    if (l0 == 0.0 && l1 == 0.0) continue;
    for (int i = j; i < n_; ++i) At(i, j) -= At(i, k) * l0 + At(i, k + 1) * l1;
  }
  for (int i = k + 2; i < n_; ++i) SolvePivot2(d11, d21, d22, det, &At(i, k), &At(i, k + 1));
  return true;
}

void BunchKaufman::LowerSolve(double* y) const {
  const double* w = w_.data();
  auto at = [w](int i, int j) { return w[i + kLd * j]; };
  for (int k = 0; k < n_; ++k) {
    if (pivot_[k] == 1 && y[k] != 0.0) {
      for (int i = k + 1; i < n_; ++i) y[i] -= at(i, k) * y[k];
    } else if (pivot_[k] == 2) {
      for (int i = k + 2; i < n_; ++i) y[i] -= at(i, k) * y[k] + at(i, k + 1) * y[k + 1];
    }
  }
}

void BunchKaufman::DiagonalSolve(double* y) const {
  const double* w = w_.data();
  auto at = [w](int i, int j) { return w[i + kLd * j]; };
  for (int k = 0; k < n_; ++k) {
    if (pivot_[k] == 1) {
      y[k] /= at(k, k);
    } else if (pivot_[k] == 2) {
      const double d11 = at(k, k), d21 = at(k + 1, k), d22 = at(k + 1, k + 1);
      SolvePivot2(d11, d21, d22, d11 * d22 - d21 * d21, &y[k], &y[k + 1]);
    }
  }
}

void BunchKaufman::Solve(double* x) const {
  const double* w = w_.data();
  auto at = [w](int i, int j) { return w[i + kLd * j]; };
  std::array<double, kMaxSize> y;
  for (int i = 0; i < n_; ++i) y[i] = x[perm_[i]];
  LowerSolve(y.data());
  DiagonalSolve(y.data());
  for (int k = n_ - 1; k >= 0; --k) {  // L' v = w
    if (pivot_[k] == 1) {
      for (int i = k + 1; i < n_; ++i) y[k] -= at(i, k) * y[i];
    } else if (pivot_[k] == 2) {
      for (int i = k + 2; i < n_; ++i) {
        y[k] -= at(i, k) * y[i];
        y[k + 1] -= at(i, k + 1) * y[i];
      }
    }
  }
  for (int i = 0; i < n_; ++i) x[perm_[i]] = y[i];
}

void BunchKaufman::ForwardSolve(Matrix* b) const {
  std::array<double, kMaxSize> y;
  for (int c = 0; c < b->cols(); ++c) {
    double* x = b->col(c).data();
    for (int i = 0; i < n_; ++i) y[i] = x[perm_[i]];
    LowerSolve(y.data());
    std::copy_n(y.data(), n_, x);
  }
}

void BunchKaufman::DiagonalSolve(const Matrix& b, Matrix* d) const {
  *d = b;
  for (int c = 0; c < d->cols(); ++c) DiagonalSolve(d->col(c).data());
}

}  // namespace evacsim::guidance
