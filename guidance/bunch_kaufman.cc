#include "guidance/bunch_kaufman.h"

#include <cmath>
#include <utility>

namespace evacsim::guidance {
namespace {

// Bunch and Kaufman's growth bound: (1 + sqrt(17)) / 8.
constexpr double kAlpha = 0.6403882032022076;

void SwapSymmetric(BunchKaufman::Matrix& w, int p, int q) {
  w.row(p).swap(w.row(q));
  w.col(p).swap(w.col(q));
}

}  // namespace

bool BunchKaufman::Factor(const Matrix& a, double pivot_tolerance) {
  n_ = int(a.rows());
  inertia_ = {};
  // The working matrix is kept full (both triangles) so that interchanges
  // are plain row and column swaps; n is at most kMaxSize.
  ld_ = a.selfadjointView<Eigen::Lower>();
  // A pivot is zero against the size of its own rows: the matrix's entries
  // span many orders of magnitude (barrier terms of active bounds), so one
  // scale for all would call small but sound pivots zero.
  std::array<double, kMaxSize> scale;
  for (int i = 0; i < n_; ++i) {
    perm_[i] = i;
    scale[i] = pivot_tolerance * std::max(1e-300, ld_.col(i).cwiseAbs().maxCoeff());
  }

  int k = 0;
  while (k < n_) {
    const int rest = n_ - k - 1;
    const double akk = std::abs(ld_(k, k));
    int imax = k;
    double colmax = 0.0;
    if (rest > 0) colmax = ld_.col(k).tail(rest).cwiseAbs().maxCoeff(&imax), imax += k + 1;
    int size = 1, swap_with = k;
    if (akk < kAlpha * colmax) {
      double rowmax = 0.0;
      for (int j = k; j < n_; ++j) {
        if (j != imax) rowmax = std::max(rowmax, std::abs(ld_(imax, j)));
      }
      if (akk * rowmax >= kAlpha * colmax * colmax) {
        // 1x1 at k after all: the off-diagonal growth stays bounded.
      } else if (std::abs(ld_(imax, imax)) >= kAlpha * rowmax) {
        swap_with = imax;
      } else {
        size = 2;
        swap_with = imax;
      }
    }
    const int target = k + size - 1;
    if (swap_with != target) {
      SwapSymmetric(ld_, target, swap_with);
      std::swap(perm_[target], perm_[swap_with]);
    }

    if (size == 1) {
      const double d = ld_(k, k);
      pivot_[k] = 1;
      if (std::abs(d) <= scale[perm_[k]]) {
        ++inertia_.zero;
        return false;
      }
      ++(d > 0 ? inertia_.positive : inertia_.negative);
      if (rest > 0) {
        // Trailing update with the unscaled column, then scale it into L.
        auto col = ld_.col(k).tail(rest);
        ld_.bottomRightCorner(rest, rest).noalias() -= (col / d) * col.transpose();
        col /= d;
      }
      ++k;
      continue;
    }

    const double d11 = ld_(k, k), d21 = ld_(k + 1, k), d22 = ld_(k + 1, k + 1);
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
    const int tail = n_ - k - 2;
    if (tail > 0) {
      // C = the two columns below the pivot; L = C D^-1; A22 -= L C'.
      Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::ColMajor, kMaxSize, 2> c =
          ld_.block(k + 2, k, tail, 2);
      Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::ColMajor, kMaxSize, 2> l(tail, 2);
      l.col(0) = (c.col(0) * d22 - c.col(1) * d21) / det;
      l.col(1) = (c.col(1) * d11 - c.col(0) * d21) / det;
      ld_.bottomRightCorner(tail, tail).noalias() -= l * c.transpose();
      ld_.block(k + 2, k, tail, 2) = l;
    }
    k += 2;
  }
  l_ = ld_.triangularView<Eigen::StrictlyLower>();
  for (int i = 0; i + 1 < n_; ++i) {
    if (pivot_[i] == 2) l_(i + 1, i) = 0.0;  // D's, not L's
  }
  return true;
}

void BunchKaufman::Solve(double* b, int cols, int ld) const {
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> x(b, n_, cols, Eigen::OuterStride<>(ld));
  Matrix y(n_, cols);
  for (int i = 0; i < n_; ++i) y.row(i) = x.row(perm_[i]);
  l_.triangularView<Eigen::UnitLower>().solveInPlace(y);
  for (int k = 0; k < n_; ++k) {
    if (pivot_[k] == 1) {
      y.row(k) /= ld_(k, k);
    } else if (pivot_[k] == 2) {
      const double d11 = ld_(k, k), d21 = ld_(k + 1, k), d22 = ld_(k + 1, k + 1);
      const double det = d11 * d22 - d21 * d21;
      for (int c = 0; c < cols; ++c) {
        const double y0 = y(k, c), y1 = y(k + 1, c);
        y(k, c) = (d22 * y0 - d21 * y1) / det;
        y(k + 1, c) = (d11 * y1 - d21 * y0) / det;
      }
    }
  }
  l_.triangularView<Eigen::UnitLower>().transpose().solveInPlace(y);
  for (int i = 0; i < n_; ++i) x.row(perm_[i]) = y.row(i);
}

}  // namespace evacsim::guidance
