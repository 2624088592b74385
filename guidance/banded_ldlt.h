// LDL' of a symmetric banded matrix, without pivoting, with its inertia: the
// kernel of a structure-exploiting interior-point step (issue 5). Ordered by
// stage, the KKT matrix of the collocation NMPC is banded (a stage's knot
// couples only with its neighbours' through the defects), so the factor costs
// O(n b^2) for half-bandwidth b instead of a general sparse factorization.
// Without pivoting the factor exists for quasi-definite matrices
// ([H + dI, J'; J, -eI] with d, e > 0, in any symmetric ordering); the
// inertia it reports is what the solver's regularisation is adjusted by.
#pragma once

#include <Eigen/Core>

namespace evacsim::guidance {

struct Inertia {
  int positive = 0, negative = 0, zero = 0;
};

class BandedLdlt {
 public:
  // An n x n matrix with entries only where |i - j| <= half_bandwidth, all
  // zero. Allocates; nothing else does.
  BandedLdlt(int n, int half_bandwidth);

  int size() const { return n_; }
  int half_bandwidth() const { return b_; }
  void SetZero();
  // A(i, j) for |i - j| <= b (either triangle; the matrix is symmetric); the
  // writable one throws std::out_of_range outside the band.
  double& at(int i, int j);
  double at(int i, int j) const;

  // Factors in place; A is lost. Pivots with |d| <= pivot_tolerance count as
  // zero and make the factor unusable (returns false). The inertia is of the
  // pivots seen so far on failure.
  bool Factor(double pivot_tolerance = 1e-14);
  const Inertia& inertia() const { return inertia_; }
  // Solves A x = rhs in place with the factor.
  void Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;

 private:
  int n_, b_;
  // Column-major band of the lower triangle: band_(k, j) = A(j + k, j), k = 0..b.
  Eigen::MatrixXd band_;
  Eigen::VectorXd scratch_;
  Inertia inertia_;
};

}  // namespace evacsim::guidance
