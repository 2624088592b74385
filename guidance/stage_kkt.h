// The Newton (KKT) matrix of an NmpcProblem,
//   [ W + diag(primal)   J'             ]
//   [ J                  diag(row)      ]
// in NLP order (variables, then constraint rows), held and factored by stage.
// Block k gathers the rows and variables that stage k owns: the defect rows
// of the interval that ends at knot k (the initial-state rows for k = 0),
// knot k's ellipse row, its variables and the midpoint row of the interval
// that starts there. Every Hessian and Jacobian entry of the problem then
// lies within a block or between neighbouring blocks: the matrix is
// block-tridiagonal, factored in O(N) (BlockTridiagonalLdlt).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/block_tridiagonal_ldlt.h"
#include "guidance/nmpc_problem.h"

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
  // diagonal; row: m values put on the diagonal of the constraint rows.
  void Assemble(const double* hessian, const double* jacobian, const double* primal,
                const double* row);
  bool Factor(double pivot_tolerance = 1e-13) { return ldlt_.Factor(pivot_tolerance); }
  const Inertia& inertia() const { return ldlt_.inertia(); }
  // rhs (n + m, NLP order) := K^-1 rhs.
  void Solve(Eigen::Ref<Eigen::VectorXd> rhs);
  // y := K x, both in NLP order, with the matrix as assembled.
  void Multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y);

 private:
  double* Entry(int position_a, int position_b);  // lower-triangle storage of K(a, b)

  int n_, m_;
  std::vector<int> position_;  // NLP index (variables, then rows) -> stage order
  std::vector<int> block_of_;  // stage-order position -> its block
  BlockTridiagonalLdlt ldlt_;
  std::vector<double*> hessian_to_, jacobian_to_, diagonal_to_;
  Eigen::VectorXd staged_, staged_out_;
};

}  // namespace evacsim::guidance
