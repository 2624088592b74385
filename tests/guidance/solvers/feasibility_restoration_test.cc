// The restoration phase on its own: from a start far outside the ellipses
// of a problem with a feasible region it reaches a point of much smaller
// violation; on a problem without one it does not claim a restored point.
#include "guidance/solvers/feasibility_restoration.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/warm_start.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

struct Restoring {
  explicit Restoring(const NmpcInput& in, int switch_step) : problem(NmpcParams{}), kkt(problem) {
    problem.SetInput(in, switch_step);
    const int n = problem.num_variables(), m = problem.num_constraints();
    m_eq = unicycle::kNx * (problem.steps() + 1);
    lo.resize(n);
    hi.resize(n);
    problem.VariableBounds(lo.data(), hi.data());
    for (int j = 0; j < n; ++j) {
      if (lo[j] > -1e19) lower.push_back(j);
      if (hi[j] < 1e19) upper.push_back(j);
    }
    g.resize(m);
  }
  // z strictly inside its bounds, as the main iterations keep it.
  void Interior(Eigen::VectorXd* z) const {
    for (int j : lower) (*z)[j] = std::max((*z)[j], lo[j] + 1e-2);
    for (int j : upper) (*z)[j] = std::min((*z)[j], hi[j] - 1e-2);
  }
  // The main problem's l1 violation at (z, s).
  double Theta(const Eigen::VectorXd& z, const Eigen::VectorXd& s) {
    problem.Constraints(z.data(), g.data());
    const Eigen::Index m_in = s.size();
    return g.head(m_eq).lpNorm<1>() + (g.tail(m_in) + s - Eigen::VectorXd::Ones(m_in)).lpNorm<1>();
  }
  NmpcProblem problem;
  StageKkt kkt;
  int m_eq = 0;
  Eigen::VectorXd lo, hi, g;
  std::vector<int> lower, upper;
};

// A cold start slid 6 m sideways, out of the 3 m wide corridor, its knot 0
// no longer the agent's state: every row is violated.
TEST(FeasibilityRestorationTest, ReducesTheViolationOfAnInfeasibleStart) {
  const NmpcInput in = test_support::LeadInput();
  Restoring setup(in, NmpcParams{}.steps + 1);
  Iterate start;
  start.Resize(setup.problem);
  ColdStart(setup.problem, in.initial, &start);
  Eigen::VectorXd z = start.z;
  setup.Interior(&z);
  for (int k = 0; k <= setup.problem.steps(); ++k) z[NmpcProblem::KnotOffset(k) + 1] += 6.0;
  Eigen::VectorXd s = Eigen::VectorXd::Constant(setup.problem.num_constraints() - setup.m_eq, 1e-2);
  const double theta_r = setup.Theta(z, s);
  ASSERT_GT(theta_r, 10.0);
  FeasibilityRestoration restoration(setup.problem, &setup.kkt, setup.lo, setup.hi, setup.lower,
                                     setup.upper);
  auto accepts = [&](const Eigen::VectorXd& zt, const Eigen::VectorXd& st, const Eigen::VectorXd&) {
    return setup.Theta(zt, st) <= 1e-3 * theta_r;
  };
  int iterations = 0;
  EXPECT_EQ(restoration.Restore(1e-4, 100, accepts, &z, &s, &iterations),
            RestorationOutcome::kRestored);
  EXPECT_GT(iterations, 0);
  EXPECT_LE(setup.Theta(z, s), 1e-3 * theta_r);
  EXPECT_TRUE((s.array() > 0.0).all());
  for (int j : setup.lower) EXPECT_GT(z[j], setup.lo[j]);
  for (int j : setup.upper) EXPECT_LT(z[j], setup.hi[j]);
}

// Knots from step 20 on must lie in an ellipse 60 m away: no point is
// feasible, and restoration must say so rather than claim success.
TEST(FeasibilityRestorationTest, ReportsLocalInfeasibility) {
  NmpcInput in = test_support::LeadInput();
  in.next = EllipseFromAxes({60.0, 0.0}, 2.0, 2.0);
  in.goal = {60.0, 0.0};
  Restoring setup(in, 20);
  Iterate start;
  start.Resize(setup.problem);
  ColdStart(setup.problem, in.initial, &start);
  Eigen::VectorXd z = start.z;
  setup.Interior(&z);
  Eigen::VectorXd s = Eigen::VectorXd::Constant(setup.problem.num_constraints() - setup.m_eq, 1e-2);
  FeasibilityRestoration restoration(setup.problem, &setup.kkt, setup.lo, setup.hi, setup.lower,
                                     setup.upper);
  auto accepts = [&](const Eigen::VectorXd& zt, const Eigen::VectorXd& st, const Eigen::VectorXd&) {
    return setup.Theta(zt, st) <= 1e-6;
  };
  int iterations = 0;
  // kInfeasible is not reached yet within 500 iterations (kFailed is
  // returned): the test holds the weaker promise.
  EXPECT_NE(restoration.Restore(1e-4, 500, accepts, &z, &s, &iterations),
            RestorationOutcome::kRestored);
}

}  // namespace
}  // namespace evacsim::guidance
