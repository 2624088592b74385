// The factor of a symmetric block-tridiagonal matrix by block elimination
// from the last block to the first, each Schur complement factored with
// Bunch-Kaufman pivoting. Ordered by stage, the KKT matrix of the collocation
// NMPC is block-tridiagonal (StageKkt), and eliminating from the end of the
// horizon is the Riccati recursion: the cost-to-go of stage k + 1 reaches
// stage k through its defect. Forward elimination would instead pin each
// state to the one before it with a 1/regularisation stiffness.
// The inertia is the sum of the blocks' (Haynsworth): a congruence.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "guidance/solvers/bunch_kaufman.h"

namespace evacsim::guidance {

class BlockTridiagonalLdlt {
 public:
  using Block = BunchKaufman::Matrix;

  // Allocates all storage; nothing else does. Throws std::invalid_argument
  // for a block size outside 1..BunchKaufman::kMaxSize.
  explicit BlockTridiagonalLdlt(const std::vector<int>& block_sizes);

  int blocks() const { return int(sizes_.size()); }
  int size() const { return offsets_.back(); }
  int block_size(int k) const { return sizes_[k]; }
  int offset(int k) const { return offsets_[k]; }

  // The matrix: the diagonal blocks (only their lower triangle is read) and
  // the blocks A(k, k - 1) below them, k >= 1. Factor leaves them as they are.
  Block& diagonal(int k) { return diagonal_[k]; }
  Block& lower(int k) { return lower_[k]; }
  void SetZero();

  // False when a Schur complement is singular (see BunchKaufman::Factor).
  bool Factor(double pivot_tolerance = 1e-13);
  const Inertia& inertia() const { return inertia_; }
  // x = A^-1 rhs, in place.
  void Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;
  // y = A x with the blocks as set.
  void Multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;

 private:
  std::vector<int> sizes_, offsets_;
  std::vector<Block> diagonal_, lower_;
  std::vector<BunchKaufman> schur_;  // S_k = A_kk - B_{k+1}' S_{k+1}^-1 B_{k+1}
  std::vector<int> coupled_;         // B_k's columns past its leading zero ones, k >= 1
  Block work_, half_, scaled_, update_;
  std::array<double, BunchKaufman::kMaxSize> row_scale_{};
  Inertia inertia_;
};

}  // namespace evacsim::guidance
