#include "guidance/stage_kkt.h"

#include <stdexcept>

namespace evacsim::guidance {
namespace {

using unicycle::kNx;
using unicycle::kNz;

// The NLP indices (variables 0..n-1, then rows n..n+m-1) of each stage's
// block, in the order they take inside it.
std::vector<std::vector<int>> StageMembers(const NmpcProblem& p) {
  const int n = p.num_variables(), big_n = p.steps();
  std::vector<std::vector<int>> members(big_n + 1);
  for (int k = 0; k <= big_n; ++k) {
    std::vector<int>& b = members[k];
    // Rows kNx * k .. are the initial-state rows for k = 0 and the defect of
    // interval k - 1 otherwise (NmpcProblem's row order).
    for (int i = 0; i < kNx; ++i) b.push_back(n + kNx * k + i);
    // What couples with the next stage (the knot and its midpoint row) goes
    // last: BlockTridiagonalLdlt then works on that tail alone.
    if (k >= 1) b.push_back(n + p.KnotEllipseRow(k));
    for (int j = 0; j < kNz; ++j) b.push_back(NmpcProblem::KnotOffset(k) + j);
    if (k < big_n) b.push_back(n + p.MidpointEllipseRow(k));
  }
  return members;
}

std::vector<int> Sizes(const std::vector<std::vector<int>>& members) {
  std::vector<int> sizes;
  for (const auto& b : members) sizes.push_back(int(b.size()));
  return sizes;
}

}  // namespace

StageKkt::StageKkt(const NmpcProblem& problem)
    : n_(problem.num_variables()),
      m_(problem.num_constraints()),
      position_(n_ + m_, -1),
      ldlt_(Sizes(StageMembers(problem))),
      staged_(n_ + m_),
      staged_out_(n_ + m_) {
  const std::vector<std::vector<int>> members = StageMembers(problem);
  block_of_.resize(n_ + m_);
  for (int k = 0; k < ldlt_.blocks(); ++k) {
    for (int i = 0; i < ldlt_.block_size(k); ++i) {
      position_[members[k][i]] = ldlt_.offset(k) + i;
      block_of_[ldlt_.offset(k) + i] = k;
    }
  }
  for (int p : position_) {
    if (p < 0) throw std::logic_error("StageKkt: an NLP index belongs to no stage");
  }
  const auto& hr = problem.hessian_rows();
  const auto& hc = problem.hessian_cols();
  for (size_t t = 0; t < hr.size(); ++t)
    hessian_to_.push_back(Entry(position_[hr[t]], position_[hc[t]]));
  const auto& jr = problem.jacobian_rows();
  const auto& jc = problem.jacobian_cols();
  for (size_t t = 0; t < jr.size(); ++t) {
    jacobian_to_.push_back(Entry(position_[n_ + jr[t]], position_[jc[t]]));
  }
  for (int i = 0; i < n_ + m_; ++i) diagonal_to_.push_back(Entry(position_[i], position_[i]));
}

double* StageKkt::Entry(int a, int b) {
  if (a < b) std::swap(a, b);
  const int ka = block_of_[a], kb = block_of_[b];
  const int la = a - ldlt_.offset(ka), lb = b - ldlt_.offset(kb);
  if (ka == kb) return &ldlt_.diagonal(ka)(la, lb);
  if (ka == kb + 1) return &ldlt_.lower(ka)(la, lb);
  throw std::logic_error("StageKkt: an entry couples stages that are not neighbours");
}

void StageKkt::Assemble(const double* hessian, const double* jacobian, const double* primal,
                        const double* row) {
  ldlt_.SetZero();
  for (size_t t = 0; t < hessian_to_.size(); ++t) *hessian_to_[t] += hessian[t];
  for (size_t t = 0; t < jacobian_to_.size(); ++t) *jacobian_to_[t] += jacobian[t];
  for (int j = 0; j < n_; ++j) *diagonal_to_[j] += primal[j];
  for (int i = 0; i < m_; ++i) *diagonal_to_[n_ + i] += row[i];
}

void StageKkt::Solve(Eigen::Ref<Eigen::VectorXd> rhs) {
  for (int i = 0; i < size(); ++i) staged_[position_[i]] = rhs[i];
  ldlt_.Solve(staged_);
  for (int i = 0; i < size(); ++i) rhs[i] = staged_[position_[i]];
}

void StageKkt::Multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) {
  for (int i = 0; i < size(); ++i) staged_[position_[i]] = x[i];
  ldlt_.Multiply(staged_, staged_out_);
  for (int i = 0; i < size(); ++i) y[i] = staged_out_[position_[i]];
}

}  // namespace evacsim::guidance
