#include "guidance/solvers/stage_kkt.h"

#include <stdexcept>

namespace evacsim::guidance {
namespace {

using unicycle::kNx;
using unicycle::kNz;

// The NLP indices (variables 0..n-1, then rows n..) of each stage's block,
// in the order they take inside it: the rows that fix knot k's state, then
// the knot, which is what couples with the next stage (BlockTridiagonalLdlt
// works on that tail alone).
std::vector<std::vector<int>> StageMembers(const NmpcProblem& p) {
  const int n = p.num_variables();
  std::vector<std::vector<int>> members(p.steps() + 1);
  for (int k = 0; k <= p.steps(); ++k) {
    // Rows kNx * k .. are the initial-state rows for k = 0 and the defect of
    // interval k - 1 otherwise (NmpcProblem's row order).
    for (int i = 0; i < kNx; ++i) members[k].push_back(n + kNx * k + i);
    for (int j = 0; j < kNz; ++j) members[k].push_back(NmpcProblem::KnotOffset(k) + j);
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
      m_eq_(kNx * (problem.steps() + 1)),
      position_(n_ + m_eq_, -1),
      ldlt_(Sizes(StageMembers(problem))),
      inequality_entries_(m_ - m_eq_),
      jacobian_(Eigen::Index(problem.jacobian_rows().size())),
      row_(m_),
      sigma_(m_ - m_eq_),
      staged_(n_ + m_eq_),
      staged_out_(n_ + m_eq_),
      work_(m_ - m_eq_) {
  const std::vector<std::vector<int>> members = StageMembers(problem);
  block_of_.resize(n_ + m_eq_);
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
  for (size_t t = 0; t < hr.size(); ++t) {
    hessian_to_.push_back(Entry(position_[hr[t]], position_[hc[t]]));
  }
  const auto& jr = problem.jacobian_rows();
  const auto& jc = problem.jacobian_cols();
  for (size_t t = 0; t < jr.size(); ++t) {
    if (jr[t] < m_eq_) {
      jacobian_to_.push_back(Entry(position_[n_ + jr[t]], position_[jc[t]]));
    } else {
      jacobian_to_.push_back(nullptr);
      inequality_entries_[jr[t] - m_eq_].emplace_back(int(t), jc[t]);
    }
  }
  for (int r = 0; r < m_ - m_eq_; ++r) {
    const auto& e = inequality_entries_[r];
    for (size_t a = 0; a < e.size(); ++a) {
      for (size_t b = 0; b <= a; ++b) {
        pairs_.push_back(
            {r, e[a].first, e[b].first, Entry(position_[e[a].second], position_[e[b].second])});
        if (a != b && e[a].second == e[b].second) {
          throw std::logic_error("StageKkt: a Jacobian entry is repeated");
        }
      }
    }
  }
  for (int i = 0; i < n_ + m_eq_; ++i) diagonal_to_.push_back(Entry(position_[i], position_[i]));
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
  std::copy_n(jacobian, jacobian_.size(), jacobian_.data());
  std::copy_n(row, m_, row_.data());
  for (size_t t = 0; t < hessian_to_.size(); ++t) *hessian_to_[t] += hessian[t];
  for (size_t t = 0; t < jacobian_to_.size(); ++t) {
    if (jacobian_to_[t] != nullptr) *jacobian_to_[t] += jacobian[t];
  }
  for (int j = 0; j < n_; ++j) *diagonal_to_[j] += primal[j];
  for (int i = 0; i < m_eq_; ++i) *diagonal_to_[n_ + i] += row[i];
  for (int r = 0; r < m_ - m_eq_; ++r) {
    if (!(row[m_eq_ + r] < 0.0)) {
      throw std::invalid_argument("StageKkt: an inequality row's diagonal must be negative");
    }
    sigma_[r] = -1.0 / row[m_eq_ + r];
  }
  // W += J_I' sigma J_I.
  for (const Pair& p : pairs_) *p.to += sigma_[p.row] * jacobian[p.a] * jacobian[p.b];
}

bool StageKkt::Factor(double pivot_tolerance) {
  const bool ok = ldlt_.Factor(pivot_tolerance);
  // Haynsworth: In(K) = In(diag(row_I)) + In(K / diag(row_I)).
  inertia_ = ldlt_.inertia();
  inertia_.negative += m_ - m_eq_;
  return ok;
}

void StageKkt::InequalityTimes(const double* x, double* out) const {
  for (int r = 0; r < m_ - m_eq_; ++r) {
    double sum = 0.0;
    for (const auto& [t, j] : inequality_entries_[r]) sum += jacobian_[t] * x[j];
    out[r] = sum;
  }
}

void StageKkt::Solve(Eigen::Ref<Eigen::VectorXd> rhs) {
  // [A, J_I'; J_I, D] with D = -1/sigma: (A + J_I' sigma J_I) x = r - J_I' D^-1 r_I,
  // then x_I = D^-1 (r_I - J_I x).
  const int m_in = m_ - m_eq_;
  for (int i = 0; i < n_ + m_eq_; ++i) staged_[position_[i]] = rhs[i];
  for (int r = 0; r < m_in; ++r) {
    const double w = sigma_[r] * rhs[n_ + m_eq_ + r];
    for (const auto& [t, j] : inequality_entries_[r]) staged_[position_[j]] += jacobian_[t] * w;
  }
  ldlt_.Solve(staged_);
  for (int i = 0; i < n_ + m_eq_; ++i) rhs[i] = staged_[position_[i]];
  InequalityTimes(rhs.data(), work_.data());
  for (int r = 0; r < m_in; ++r) {
    rhs[n_ + m_eq_ + r] = sigma_[r] * (work_[r] - rhs[n_ + m_eq_ + r]);
  }
}

void StageKkt::Multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) {
  // The blocks hold A + J_I' sigma J_I: take the added term out again.
  const int m_in = m_ - m_eq_;
  for (int i = 0; i < n_ + m_eq_; ++i) staged_[position_[i]] = x[i];
  ldlt_.Multiply(staged_, staged_out_);
  for (int i = 0; i < n_ + m_eq_; ++i) y[i] = staged_out_[position_[i]];
  InequalityTimes(x.data(), work_.data());
  for (int r = 0; r < m_in; ++r) {
    const double xr = x[n_ + m_eq_ + r];
    const double w = xr - sigma_[r] * work_[r];
    for (const auto& [t, j] : inequality_entries_[r]) y[j] += jacobian_[t] * w;
    y[n_ + m_eq_ + r] = work_[r] + row_[m_eq_ + r] * xr;
  }
}

}  // namespace evacsim::guidance
