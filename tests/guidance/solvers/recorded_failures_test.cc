// Solves the structured backend once failed in the Table I sweep (recorded
// with EVACSIM_RECORD_FAILED_SOLVES, labelled with the status and iterations
// they ended in, before the restoration phase and the cold attempt).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_case.h"
#include "guidance/nmpc/warm_start.h"
#include "guidance/solvers/interior_point_solver.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

constexpr double kCostTol = 1e-4;     // relative, as the agreement test
constexpr double kControlTol = 1e-3;  // first control, inf-norm

std::vector<SolveCase> RecordedFailures(const NmpcParams& params) {
  std::ifstream file(std::string(EVACSIM_SOURCE_DIR) +
                     "/tests/guidance/solvers/data/recorded_failures.txt");
  return ReadSolveCases(file, params);
}

std::string Describe(size_t i, const SolveCase& c, const SolveResult& ipopt,
                     const SolveResult& ours) {
  return "case " + std::to_string(i) + " (once " + c.label + "): ipopt " + ToString(ipopt.status) +
         " in " + std::to_string(ipopt.iterations) + ", structured " + ToString(ours.status) +
         " in " + std::to_string(ours.iterations);
}

void ExpectSamePlan(const SolveResult& a, const SolveResult& b, const std::string& what) {
  const double cost = std::abs(a.objective - b.objective) / std::max(1.0, std::abs(a.objective));
  EXPECT_LE(cost, kCostTol) << what;
  EXPECT_LE((a.first_control - b.first_control).lpNorm<Eigen::Infinity>(), kControlTol) << what;
}

class RecordedFailuresTest : public testing::Test {
 protected:
  RecordedFailuresTest() : problem(NmpcParams{}), cases(RecordedFailures(NmpcParams{})) {
    StructuredSettings settings;
    settings.max_wall_s = 60.0;
    ours = MakeStructuredSolver(settings);
    a.Resize(problem);
    b.Resize(problem);
  }
  // The indices of the cases recorded with `label`.
  std::vector<size_t> Labelled(const std::string& label) const {
    std::vector<size_t> out;
    for (size_t i = 0; i < cases.size(); ++i) {
      if (cases[i].label == label) out.push_back(i);
    }
    return out;
  }
  NmpcProblem problem;
  std::vector<SolveCase> cases;
  std::unique_ptr<NmpcSolver> ours, ipopt = test_support::MakeTestSolver();
  SolveResult a, b;
};

// Warm starts whose first line search failed, where Ipopt enters its
// restoration phase: ours now does too, and ends where Ipopt ends.
TEST_F(RecordedFailuresTest, LineSearchFailuresEndInIpoptsStatusAndPlan) {
  const std::vector<size_t> line_search = Labelled("numerical_failure/0");
  for (const size_t i : line_search) {
    const SolveCase& c = cases[i];
    problem.SetInput(c.input, c.switch_step);
    ipopt->Solve(problem, c.start, &a);
    ours->Solve(problem, c.start, &b);
    const std::string what = Describe(i, c, a, b);
    EXPECT_EQ(b.status, a.status) << what;
    if (IsUsable(a.status) && IsUsable(b.status)) ExpectSamePlan(a, b, what);
  }
  EXPECT_GE(line_search.size(), 3u);
}

// Warm starts that hit the iteration cap, Ipopt's as well as ours: ours now
// goes on from a cold start and ends at Ipopt's cold plan.
TEST_F(RecordedFailuresTest, CappedWarmStartsEndAtIpoptsColdPlan) {
  Iterate cold;
  cold.Resize(problem);
  const std::vector<size_t> capped = Labelled("max_iterations/60");
  for (const size_t i : capped) {
    const SolveCase& c = cases[i];
    problem.SetInput(c.input, c.switch_step);
    ipopt->Solve(problem, c.start, &a);
    EXPECT_EQ(a.status, SolveStatus::kMaxIterations) << Describe(i, c, a, b);
    ColdStart(problem, c.input.initial, &cold);
    ipopt->Solve(problem, cold, &a);
    ours->Solve(problem, c.start, &b);
    const std::string what = Describe(i, c, a, b) + " (ipopt cold)";
    ASSERT_TRUE(IsUsable(a.status)) << what;
    EXPECT_TRUE(IsUsable(b.status)) << what;
    ExpectSamePlan(a, b, what);
  }
  EXPECT_GE(capped.size(), 3u);
}

}  // namespace
}  // namespace evacsim::guidance
