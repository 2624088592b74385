#include "guidance/banded_ldlt.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace evacsim::guidance {

BandedLdlt::BandedLdlt(int n, int half_bandwidth)
    : n_(n), b_(std::min(half_bandwidth, std::max(n - 1, 0))) {
  if (n < 0 || half_bandwidth < 0) throw std::invalid_argument("BandedLdlt: negative size");
  band_ = Eigen::MatrixXd::Zero(b_ + 1, n_);
  scratch_ = Eigen::VectorXd::Zero(b_ + 1);
}

void BandedLdlt::SetZero() {
  band_.setZero();
  inertia_ = {};
}

double& BandedLdlt::at(int i, int j) {
  if (i < j) std::swap(i, j);
  if (j < 0 || i >= n_ || i - j > b_) throw std::out_of_range("BandedLdlt: entry outside the band");
  return band_(i - j, j);
}

double BandedLdlt::at(int i, int j) const {
  if (i < j) std::swap(i, j);
  if (j < 0 || i >= n_) throw std::out_of_range("BandedLdlt: entry outside the matrix");
  return i - j > b_ ? 0.0 : band_(i - j, j);
}

bool BandedLdlt::Factor(double pivot_tolerance) {
  // Column j: d_j = A_jj - sum_k L_jk^2 d_k, then L_ij = (A_ij - sum_k L_ik
  // L_jk d_k) / d_j for the rows i of the band below, k over the earlier
  // columns that reach both. L is stored over A's lower band, d on its
  // diagonal. scratch_ holds L_jk d_k for the columns k of row j.
  inertia_ = {};
  for (int j = 0; j < n_; ++j) {
    const int k0 = std::max(0, j - b_);
    double d = band_(0, j);
    for (int k = k0; k < j; ++k) {
      const double ljk = band_(j - k, k);
      scratch_[j - k] = ljk * band_(0, k);
      d -= ljk * scratch_[j - k];
    }
    if (!(std::abs(d) > pivot_tolerance)) {
      ++inertia_.zero;
      return false;
    }
    ++(d > 0.0 ? inertia_.positive : inertia_.negative);
    band_(0, j) = d;
    const int i_end = std::min(n_ - 1, j + b_);
    for (int i = j + 1; i <= i_end; ++i) {
      double a = band_(i - j, j);
      for (int k = std::max(k0, i - b_); k < j; ++k) a -= band_(i - k, k) * scratch_[j - k];
      band_(i - j, j) = a / d;
    }
  }
  return true;
}

void BandedLdlt::Solve(Eigen::Ref<Eigen::VectorXd> x) const {
  if (x.size() != n_) throw std::invalid_argument("BandedLdlt::Solve: wrong size");
  for (int j = 0; j < n_; ++j) {  // L y = b, column by column
    const int i_end = std::min(n_ - 1, j + b_);
    for (int i = j + 1; i <= i_end; ++i) x[i] -= band_(i - j, j) * x[j];
  }
  for (int j = 0; j < n_; ++j) x[j] /= band_(0, j);  // D z = y
  for (int j = n_ - 1; j >= 0; --j) {                // L' x = z
    const int i_end = std::min(n_ - 1, j + b_);
    for (int i = j + 1; i <= i_end; ++i) x[j] -= band_(i - j, j) * x[i];
  }
}

}  // namespace evacsim::guidance
