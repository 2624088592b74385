// The Ipopt backend on real problems: Ipopt's own derivative checker, the
// collocation against an RK4 integration of the returned controls, the
// feasibility of the returned plan across an ellipse switch, and the
// behaviour the paper's cost asks for.
#include "guidance/solvers/ipopt_solver.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/nmpc/solve_result.h"
#include "guidance/nmpc/stage_cost.h"
#include "guidance/nmpc/warm_start.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

using test_support::LeadInput;
using test_support::MakeTestSolver;

using unicycle::kNx;

struct Solved {
  NmpcProblem problem;
  SolveResult result;
};

// One cold solve of `input` with no switch (or `switch_step`).
void SolveCold(const NmpcInput& input, Solved* s, int switch_step = -1) {
  s->problem.SetInput(input, switch_step < 0 ? s->problem.steps() + 1 : switch_step);
  Iterate start;
  start.Resize(s->problem);
  ColdStart(s->problem, input.initial, &start);
  s->result.Resize(s->problem);
  MakeTestSolver()->Solve(s->problem, start, &s->result);
}

Eigen::Vector2d EndPosition(const SolveResult& r) {
  return r.states.col(r.states.cols() - 1).head<2>();
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(IpoptSolverTest, NameIsIpopt) {
  EXPECT_STREQ(MakeIpoptSolver()->name(), "ipopt");
}

// Runs Ipopt's second-order derivative checker on a problem of `steps`
// intervals (distinct rotated ellipses, a switch in the middle, a context
// term: every part of the transcription) and returns Ipopt's log.
std::string RunIpoptDerivativeChecker(int steps, SolveStatus* status) {
  NmpcParams params;
  params.steps = steps;
  NmpcProblem problem(params);
  const NmpcInput in = test_support::GenericInput();
  problem.SetInput(in, steps / 2);

  const std::string log = ::testing::TempDir() + "evacsim_ipopt_derivative_test_" +
                          std::to_string(::getpid()) + "_" + std::to_string(steps) + ".log";
  std::remove(log.c_str());
  IpoptSettings settings;
  settings.derivative_test = true;
  settings.output_file = log;
  settings.max_wall_s = 120.0;
  Iterate start;
  start.Resize(problem);
  ColdStart(problem, in.initial, &start);
  SolveResult result;
  result.Resize(problem);
  {
    auto solver = MakeIpoptSolver(settings);
    solver->Solve(problem, start, &result);
  }  // the solver closes its log
  *status = result.status;
  const std::string text = ReadFile(log);
  if (std::getenv("EVACSIM_KEEP_IPOPT_LOG") == nullptr) std::remove(log.c_str());
  return text;
}

// The errors the checker lists, one line each ("* grad_f[...] = ...").
std::string CheckerErrors(const std::string& text) {
  std::istringstream lines(text);
  std::string line, out;
  int count = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("* ", 0) == 0 && ++count <= 10) out += line + "\n";
  }
  return std::to_string(count) + " error line(s):\n" + out;
}

TEST(IpoptSolverTest, IpoptDerivativeCheckerFindsNoErrors) {
  // Ipopt's second-order check costs about n^3.5 (N = 40 takes some 40 s),
  // so it runs on a short horizon; the dense checks of nmpc_problem_test
  // cover N = 40.
  SolveStatus status = SolveStatus::kSolverError;
  const std::string text = RunIpoptDerivativeChecker(6, &status);
  ASSERT_FALSE(text.empty()) << "Ipopt wrote no log";
  EXPECT_NE(text.find("Starting derivative checker for second derivatives"), std::string::npos)
      << "the second-order checker did not run";
  EXPECT_NE(text.find("No errors detected by derivative checker"), std::string::npos)
      << CheckerErrors(text);
  EXPECT_TRUE(IsUsable(status)) << ToString(status);
}

TEST(IpoptSolverTest, IpoptDerivativeCheckerIsFreeOfFalseAlarmsAtALongerHorizon) {
  // With more knots the objective is larger (about 1e2 here, 1e3 at N = 40),
  // and the checker's forward differences with Ipopt's default perturbation
  // of 1e-8 carry a rounding error of about 1e-16 |f| / 1e-8, above the
  // derivative_test_tol of 1e-5 that ipopt_solver.cc sets: the checker then
  // reports correct gradient entries (the control entries 2 g u) as errors.
  // nmpc_problem_test shows with central differences that they are right.
  SolveStatus status = SolveStatus::kSolverError;
  const std::string text = RunIpoptDerivativeChecker(12, &status);
  ASSERT_FALSE(text.empty()) << "Ipopt wrote no log";
  EXPECT_NE(text.find("No errors detected by derivative checker"), std::string::npos)
      << CheckerErrors(text);
  EXPECT_TRUE(IsUsable(status)) << ToString(status);
}

TEST(IpoptSolverTest, CollocationAgreesWithRk4OfTheReturnedControls) {
  NmpcInput in = LeadInput();
  in.initial << 2.0, 0.0, 0.6, 0.5, -0.2;  // turning at start: a curved plan
  in.goal = {4.5, 2.0};
  Solved s{NmpcProblem{NmpcParams{}}, {}};
  SolveCold(in, &s);
  ASSERT_TRUE(IsUsable(s.result.status)) << ToString(s.result.status);
  const int n = s.problem.steps();
  const double h = s.problem.params().step_s();
  EXPECT_EQ(s.result.states.cols(), n + 1);
  EXPECT_LT((s.result.states.col(0) - in.initial).norm(), 1e-6);
  EXPECT_EQ(s.result.first_control, s.result.controls.col(0));
  // The plan must actually move, or the comparison says nothing.
  EXPECT_GT((EndPosition(s.result) - in.initial.head<2>()).norm(), 0.5);

  constexpr int kSub = 16;
  unicycle::State w = in.initial;
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const unicycle::Control u0 = s.result.controls.col(k), u1 = s.result.controls.col(k + 1);
    for (int i = 0; i < kSub; ++i) {
      const double a = static_cast<double>(i) / kSub, b = static_cast<double>(i + 1) / kSub;
      w = unicycle::Rk4Step(w, (1 - a) * u0 + a * u1, (1 - b) * u0 + b * u1, h / kSub);
    }
    const double err = (w.head<2>() - s.result.states.col(k + 1).head<2>()).norm();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-3) << "knot " << k + 1;
  }
  RecordProperty("worst_knot_error_m", std::to_string(worst));
}

// Feasibility of the returned point: bounds, equalities, and every knot and
// collocation midpoint inside its active ellipse.
void ExpectFeasible(const NmpcProblem& p, const Eigen::VectorXd& z, double tol) {
  std::vector<double> lo(p.num_variables()), hi(p.num_variables());
  p.VariableBounds(lo.data(), hi.data());
  for (int i = 0; i < p.num_variables(); ++i) {
    EXPECT_GE(z[i], lo[i] - 1e-9) << "variable " << i;
    EXPECT_LE(z[i], hi[i] + 1e-9) << "variable " << i;
  }
  std::vector<double> g(p.num_constraints());
  p.Constraints(z.data(), g.data());
  for (int r = 0; r < 5 * (p.steps() + 1); ++r) EXPECT_NEAR(g[r], 0.0, tol) << "row " << r;
  for (int k = 1; k <= p.steps(); ++k) {
    const Eigen::Vector2d pk = p.StateAt(z.data(), k).head<2>();
    EXPECT_LE(p.ActiveEllipse(k).Level(pk), 1.0 + tol) << "knot " << k;
  }
  // The midpoint of interval k goes with its start knot k.
  for (int k = 0; k < p.steps(); ++k) {
    const Eigen::Vector2d pc = p.MidpointState(z.data(), k).head<2>();
    EXPECT_LE(p.ActiveEllipse(k).Level(pc), 1.0 + tol) << "midpoint " << k;
  }
}

TEST(IpoptSolverTest, PlanStaysInItsActiveEllipsesAcrossASwitch) {
  // Two overlapping ellipses: a horizontal one holding the agent and a
  // vertical one holding the goal. The overlap is around (4, 0.5).
  NmpcInput in;
  in.initial << 3.0, 0.0, 0.0, 0.0, 0.0;
  in.human = {1.0, 0.0};
  in.human_yaw = 0.0;
  in.goal = {4.5, 3.5};
  in.current = EllipseFromAxes({0.0, 0.0}, 5.0, 1.5);
  in.next = EllipseFromAxes({4.5, 4.0}, 2.0, 5.0);
  ASSERT_FALSE(in.current.Contains(in.goal));
  ASSERT_TRUE(in.next.Contains(in.goal));
  ASSERT_FALSE(in.next.Contains(in.initial.head<2>()));

  NmpcProblem problem{NmpcParams{}};
  const int n = problem.steps();
  auto solver = MakeTestSolver();
  Iterate start;
  start.Resize(problem);
  SolveResult result;
  result.Resize(problem);

  // A cold start lies wholly in the current ellipse: no switch.
  ColdStart(problem, in.initial, &start);
  EXPECT_EQ(problem.ChooseSwitchStep(in.next, start.z.data()), n + 1);
  problem.SetInput(in, n + 1);
  solver->Solve(problem, start, &result);
  ASSERT_TRUE(IsUsable(result.status)) << ToString(result.status);
  ExpectFeasible(problem, result.iterate.z, 1e-6);

  // Fly each plan for one period and re-plan from its shifted warm start
  // until the plan heads into the next ellipse part-way along the horizon.
  const double dt = 0.1;
  int switched = 0;
  for (int period = 1; period <= 30 && switched == 0; ++period) {
    const unicycle::State w = unicycle::Rk4Step(
        in.initial, result.controls.col(0),
        0.2 * result.controls.col(0) + 0.8 * result.controls.col(1), dt);  // dt = 0.8 h
    in.initial = w;
    ShiftIterate(problem, result.iterate, dt, w, &start);
    const int s = problem.ChooseSwitchStep(in.next, start.z.data());
    // The documented rule: s is the first knot (1..N) of the warm start
    // inside the next ellipse, N + 1 if there is none.
    for (int k = 1; k < std::min(s, n + 1); ++k) {
      ASSERT_FALSE(in.next.Contains(problem.StateAt(start.z.data(), k).head<2>())) << k;
    }
    if (s <= n) {
      ASSERT_TRUE(in.next.Contains(problem.StateAt(start.z.data(), s).head<2>()));
    }
    problem.SetInput(in, s);
    solver->Solve(problem, start, &result);
    ASSERT_TRUE(IsUsable(result.status))
        << ToString(result.status) << " in period " << period << " with switch step " << s;
    EXPECT_EQ(problem.switch_step(), s);
    ExpectFeasible(problem, result.iterate.z, 1e-6);
    if (s > 1 && s <= n) ++switched;
  }
  ASSERT_EQ(switched, 1) << "no plan across the switch";
  // After the switch the plan goes on into the next ellipse, toward the goal.
  const Eigen::Vector2d end = EndPosition(result);
  EXPECT_TRUE(in.next.Contains(end, 1e-6));
  EXPECT_FALSE(in.current.Contains(end));
}

TEST(IpoptSolverTest, SwitchStepOfAFeasibleWarmStartKeepsTheProblemFeasible) {
  // The agent flies along a corridor at 0.75 m/s, 6 cm before the next
  // ellipse begins (the receding-horizon situation in which the switch step
  // reaches 1). The warm start is its straight constant-speed flight:
  // an exact solution of the dynamics inside the union of the ellipses.
  NmpcParams params;
  NmpcProblem problem(params);
  const int n = problem.steps();
  const double h = params.step_s();
  NmpcInput in;
  in.initial << 6.44, 0.0, 0.0, 0.75, 0.0;
  in.human = {4.44, 0.0};
  in.human_yaw = 0.0;
  in.goal = {8.0, 0.0};
  in.current = EllipseFromAxes({4.0, 0.0}, 5.5, 1.5);  // x in [-1.5, 9.5]
  in.next = EllipseFromAxes({12.0, 0.0}, 5.5, 1.5);    // x in [6.5, 17.5]
  ASSERT_FALSE(in.next.Contains(in.initial.head<2>()));
  Iterate warm;
  warm.Resize(problem);
  for (int k = 0; k <= n; ++k) {
    unicycle::State w = in.initial;
    w[unicycle::kX] += 0.75 * h * k;
    warm.z.segment<unicycle::kNx>(NmpcProblem::KnotOffset(k)) = w;
  }
  const int s = problem.ChooseSwitchStep(in.next, warm.z.data());
  EXPECT_EQ(s, 1);  // knot 1 is at x = 6.534
  problem.SetInput(in, s);

  // The ellipse assignment chosen for this warm start holds on it: knots
  // and midpoints (each midpoint with its start knot) are in their ellipses.
  // Under the earlier rule (midpoint of interval k with knot k + 1) the
  // midpoint of interval 0 (x = 6.487) went to the next ellipse, which with
  // knot 0 fixed no plan can satisfy (at a_max it reaches x = 6.488 at most);
  // the solve was infeasible every time the switch reached knot 1.
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector2d pk = problem.StateAt(warm.z.data(), k).head<2>();
    EXPECT_LE(problem.ActiveEllipse(k).Level(pk), 1.0) << "the warm start's knot " << k;
  }
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d pc = problem.MidpointState(warm.z.data(), k).head<2>();
    EXPECT_LE(problem.ActiveEllipse(k).Level(pc), 1.0)
        << "the warm start's midpoint " << k << " at x = " << pc.x()
        << " is outside the ellipse assigned to it (switch step " << s << ")";
  }
  auto solver = MakeTestSolver();
  SolveResult result;
  result.Resize(problem);
  solver->Solve(problem, warm, &result);
  ASSERT_TRUE(IsUsable(result.status)) << ToString(result.status) << " with switch step " << s;
  ExpectFeasible(problem, result.iterate.z, 1e-6);
  EXPECT_TRUE(in.next.Contains(EndPosition(result)));
}

TEST(IpoptSolverTest, WarmStartOfTheSameProblemTakesFewerIterations) {
  const NmpcInput in = LeadInput();
  NmpcProblem problem{NmpcParams{}};
  problem.SetInput(in, problem.steps() + 1);
  auto solver = MakeTestSolver();
  Iterate start;
  start.Resize(problem);
  ColdStart(problem, in.initial, &start);
  SolveResult cold, warm;
  cold.Resize(problem);
  warm.Resize(problem);
  solver->Solve(problem, start, &cold);
  ASSERT_TRUE(IsUsable(cold.status));
  ASSERT_TRUE(cold.iterate.has_duals);
  solver->Solve(problem, cold.iterate, &warm);  // from the solution itself
  ASSERT_TRUE(IsUsable(warm.status));
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-4 * std::max(1.0, std::abs(cold.objective)));
}

// --- Behaviour of the cost ---------------------------------------------------------

TEST(NmpcBehaviourTest, AgentInViewLeadsTowardTheGoal) {
  const NmpcInput in = LeadInput();
  Solved s{NmpcProblem{NmpcParams{}}, {}};
  SolveCold(in, &s);
  ASSERT_TRUE(IsUsable(s.result.status)) << ToString(s.result.status);
  const Eigen::Vector2d start = in.initial.head<2>(), end = EndPosition(s.result);
  // It sets off toward the goal (+x) ...
  EXPECT_GT(s.result.first_control[unicycle::kA], 0.0);
  EXPECT_GT(s.result.states(unicycle::kX, 8), start.x());
  // ... and the end of the horizon is clearly closer to the goal, ahead of
  // the viewpoint (leading, not waiting).
  RecordProperty("end_x_m", std::to_string(end.x()));
  EXPECT_LT((end - in.goal).norm(), (start - in.goal).norm() - 0.5);
  EXPECT_GT(end.x(), 2.5);
  // It stays within sight: d_human stays a few m^2 at most.
  const Eigen::Vector2d vp = Viewpoint(in.human, in.human_yaw, 2.0);
  EXPECT_LT((end - vp).squaredNorm(), 4.0);
}

TEST(NmpcBehaviourTest, AgentFarFromTheViewpointComesBack) {
  // 5 m to the side of the viewpoint, with the goal where the agent already
  // is: only the human term can move it.
  NmpcInput in;
  in.initial << 2.0, 5.0, 0.0, 0.0, 0.0;
  in.human = {0.0, 0.0};
  in.human_yaw = 0.0;
  in.goal = {2.0, 5.0};
  in.current = EllipseFromAxes({2.0, 2.0}, 10.0, 10.0);
  in.next = in.current;
  const Eigen::Vector2d vp = Viewpoint(in.human, in.human_yaw, 2.0);
  const double d0 = (in.initial.head<2>() - vp).norm();
  ASSERT_NEAR(d0, 5.0, 1e-12);
  EXPECT_GT(BalanceWeight(d0 * d0, 4.0, 4.0).h, 0.99);

  Solved s{NmpcProblem{NmpcParams{}}, {}};
  SolveCold(in, &s);
  ASSERT_TRUE(IsUsable(s.result.status)) << ToString(s.result.status);
  const double mid = (s.result.states.col(20).head<2>() - vp).norm();
  const double end = (EndPosition(s.result) - vp).norm();
  RecordProperty("mid_distance_m", std::to_string(mid));
  RecordProperty("end_distance_m", std::to_string(end));
  EXPECT_LT(mid, 0.8 * d0);
  EXPECT_LT(end, 0.7 * d0);
}

TEST(NmpcBehaviourTest, ContextKeepsTheAgentCloserToTheViewpoint) {
  NmpcInput in = LeadInput();
  const Eigen::Vector2d vp = Viewpoint(in.human, in.human_yaw, 2.0);
  Solved plain{NmpcProblem{NmpcParams{}}, {}}, context{NmpcProblem{NmpcParams{}}, {}};
  in.context_sum = 0.0;
  SolveCold(in, &plain);
  in.context_sum = 0.6;
  SolveCold(in, &context);
  ASSERT_TRUE(IsUsable(plain.result.status));
  ASSERT_TRUE(IsUsable(context.result.status));
  const double d_plain = (EndPosition(plain.result) - vp).norm();
  const double d_context = (EndPosition(context.result) - vp).norm();
  RecordProperty("end_distance_plain_m", std::to_string(d_plain));
  RecordProperty("end_distance_context_m", std::to_string(d_context));
  EXPECT_LT(d_context, d_plain - 0.05) << d_plain << " vs " << d_context;
  // Both still lead.
  EXPECT_GT(EndPosition(context.result).x(), vp.x());
}

}  // namespace
}  // namespace evacsim::guidance
