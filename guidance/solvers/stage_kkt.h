// The Newton (KKT) matrix of an NmpcProblem,
//   K = [ W + diag(primal)   J_E'           J_I'          ]
//       [ J_E                diag(row_E)                  ]
//       [ J_I                               diag(row_I)   ]
// in NLP order (variables, then constraint rows), factored by stage. The
// inequality rows (the ellipses) must have a negative diagonal, as the
// interior-point step gives them; they are eliminated first, which adds
// J_I' diag(-1/row_I) J_I to W. What remains is ordered in blocks, one per
// stage: the defect rows of the interval that ends at knot k (the
// initial-state rows for k = 0), then knot k's variables. Every entry then
// lies within a block or between neighbouring blocks: the matrix is
// block-tridiagonal, factored in O(N) (BlockTridiagonalLdlt).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/solvers/block_tridiagonal_ldlt.h"

namespace evacsim::guidance {

class StageKkt {
 public:
  // Lays out the problem's sizes and sparsity patterns; allocates. Throws
  // std::logic_error if a pattern entry couples stages that are not
  // neighbours (the problem's layout changed).
  explicit StageKkt(const NmpcProblem& problem);

  int size() const { return n_ + m_; }

  // hessian: the problem's Lagrangian Hessian triplet values (lower
  // triangle); jacobian: its Jacobian values; primal: n values added to W's
  // diagonal; row: m values for the diagonal of the constraint rows, those of
  // the inequality rows negative. The values are copied.
  void Assemble(const double* hessian, const double* jacobian, const double* primal,
                const double* row);
  // Factors K; false if singular. The inertia is K's own.
  bool Factor(double pivot_tolerance = 1e-13);
  const Inertia& inertia() const { return inertia_; }
  // rhs (n + m, NLP order) := K^-1 rhs.
  void Solve(Eigen::Ref<Eigen::VectorXd> rhs);
  // y := K x, both in NLP order, with the matrix as assembled.
  void Multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y);

 private:
  double* Entry(int position_a, int position_b);  // lower-triangle storage of K(a, b)
  // J_I x_z for the inequality rows.
  void InequalityTimes(const double* x, double* out) const;

  int n_, m_, m_eq_;
  std::vector<int> position_;  // NLP index of a variable or equality row -> stage order
  std::vector<int> block_of_;  // stage-order position -> its block
  BlockTridiagonalLdlt ldlt_;
  std::vector<double*> hessian_to_, jacobian_to_, diagonal_to_;  // nullptr: not in the blocks
  // The inequality rows' Jacobian entries (triplet index, variable) by row,
  // and the pairs of them whose product lands in the condensed matrix.
  struct Pair {
    int row, a, b;  // triplets a, b of the row
    double* to;
  };
  std::vector<std::vector<std::pair<int, int>>> inequality_entries_;
  std::vector<Pair> pairs_;
  Eigen::VectorXd jacobian_, row_, sigma_;  // copies; sigma = -1 / row on the inequality rows
  Inertia inertia_;
  Eigen::VectorXd staged_, staged_out_, work_;
};

}  // namespace evacsim::guidance
