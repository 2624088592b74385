#include "guidance/solvers/block_tridiagonal_ldlt.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {

BlockTridiagonalLdlt::BlockTridiagonalLdlt(const std::vector<int>& block_sizes)
    : sizes_(block_sizes), offsets_(block_sizes.size() + 1, 0) {
  if (sizes_.empty()) throw std::invalid_argument("BlockTridiagonalLdlt: no blocks");
  for (size_t k = 0; k < sizes_.size(); ++k) {
    if (sizes_[k] < 1 || sizes_[k] > BunchKaufman::kMaxSize) {
      throw std::invalid_argument("BlockTridiagonalLdlt: block size " + std::to_string(sizes_[k]) +
                                  " outside 1.." + std::to_string(BunchKaufman::kMaxSize));
    }
    offsets_[k + 1] = offsets_[k] + sizes_[k];
  }
  const int n = blocks();
  diagonal_.resize(n);
  lower_.resize(n);
  coupled_.assign(n, 0);
  schur_.resize(n);
  for (int k = 0; k < n; ++k) {
    diagonal_[k].setZero(sizes_[k], sizes_[k]);
    if (k > 0) {
      lower_[k].setZero(sizes_[k], sizes_[k - 1]);
    }
  }
}

void BlockTridiagonalLdlt::SetZero() {
  for (int k = 0; k < blocks(); ++k) {
    diagonal_[k].setZero();
    if (k > 0) lower_[k].setZero();
  }
}

bool BlockTridiagonalLdlt::Factor(double pivot_tolerance) {
  inertia_ = {};
  for (int k = blocks() - 1; k >= 0; --k) {
    work_ = diagonal_[k];
    // The size of each row of what is subtracted, so that a complement that
    // cancels to rounding is found singular (BunchKaufman::Factor).
    const int n = sizes_[k];
    std::fill_n(row_scale_.begin(), n, 0.0);
    if (k + 1 < blocks()) {
      // S_k -= B' S^-1 B = Y' D^-1 Y with Y = L^-1 P B (S = S_{k+1}, B =
      // B_{k+1}), on the last w rows and columns, the ones B couples.
      const int w = coupled_[k + 1];
      half_ = lower_[k + 1].rightCols(w);
      schur_[k + 1].ForwardSolve(&half_);
      schur_[k + 1].DiagonalSolve(half_, &scaled_);
      update_.noalias() = half_.transpose().lazyProduct(scaled_);
      for (int i = 0; i < w; ++i) {
        row_scale_[n - w + i] =
            std::max(row_scale_[n - w + i], update_.row(i).cwiseAbs().maxCoeff());
      }
      work_.bottomRightCorner(w, w).triangularView<Eigen::Lower>() -= update_;
    }
    const bool ok = schur_[k].Factor(work_, pivot_tolerance, row_scale_.data());
    inertia_.positive += schur_[k].inertia().positive;
    inertia_.negative += schur_[k].inertia().negative;
    inertia_.zero += schur_[k].inertia().zero;
    if (!ok) return false;
    if (k > 0) {
      // In a stage layout B_k couples few columns of block k - 1 (a knot's
      // variables), which halves the work.
      int first = 0;
      while (first < sizes_[k - 1] - 1 && lower_[k].col(first).isZero(0.0)) ++first;
      coupled_[k] = sizes_[k - 1] - first;
    }
  }
  return true;
}

void BlockTridiagonalLdlt::Solve(Eigen::Ref<Eigen::VectorXd> x) const {
  // Backward: y_k = S_k^-1 c_k, c_{k-1} -= B_k' y_k. Forward:
  // x_k = y_k - S_k^-1 B_k x_{k-1}.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, BunchKaufman::kMaxSize, 1> t;
  for (int k = blocks() - 1; k >= 0; --k) {
    auto c = x.segment(offsets_[k], sizes_[k]);
    schur_[k].Solve(c.data());
    if (k > 0) {
      const int w = coupled_[k];
      x.segment(offsets_[k] - w, w).noalias() -= lower_[k].rightCols(w).transpose().lazyProduct(c);
    }
  }
  for (int k = 1; k < blocks(); ++k) {
    const int w = coupled_[k];
    t.noalias() = lower_[k].rightCols(w).lazyProduct(x.segment(offsets_[k] - w, w));
    schur_[k].Solve(t.data());
    x.segment(offsets_[k], sizes_[k]) -= t;
  }
}

void BlockTridiagonalLdlt::Multiply(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> y) const {
  for (int k = 0; k < blocks(); ++k) {
    auto yk = y.segment(offsets_[k], sizes_[k]);
    yk.noalias() = diagonal_[k].selfadjointView<Eigen::Lower>() * x.segment(offsets_[k], sizes_[k]);
    if (k > 0) yk.noalias() += lower_[k] * x.segment(offsets_[k - 1], sizes_[k - 1]);
    if (k + 1 < blocks()) {
      yk.noalias() += lower_[k + 1].transpose() * x.segment(offsets_[k + 1], sizes_[k + 1]);
    }
  }
}

}  // namespace evacsim::guidance
