// The residuals of an NmpcProblem's rows with the slacks of its inequality
// rows: r = [c_E(z); g_I(z) + s - 1]. The equality rows come first (m_eq of
// them) and every inequality row (an ellipse) is bounded above by 1. Both the
// main iterations and the restoration phase measure the violation theta by
// it, as its l1 norm.
#pragma once

#include <Eigen/Core>

namespace evacsim::guidance {

inline void SlackResiduals(const Eigen::VectorXd& g, const Eigen::VectorXd& s, int m_eq,
                           Eigen::VectorXd* r) {
  const Eigen::Index m_in = g.size() - m_eq;
  r->head(m_eq) = g.head(m_eq);
  r->tail(m_in) = g.tail(m_in) + s - Eigen::VectorXd::Ones(m_in);
}

}  // namespace evacsim::guidance
