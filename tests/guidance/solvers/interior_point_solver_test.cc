// The structured backend against the Ipopt backend on 240 seeded random
// problems, warm and cold; the KKT conditions at its returned points,
// checked here from the problem alone; and its statuses when it cannot
// succeed.
#include "guidance/solvers/interior_point_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/nmpc/warm_start.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

constexpr double kCostTol = 1e-4;     // relative
constexpr double kControlTol = 1e-3;  // first control, inf-norm

std::unique_ptr<NmpcSolver> MakeStructured() {
  StructuredSettings settings;
  settings.max_wall_s = 60.0;  // the tests assert what is solved, not how fast
  return MakeStructuredSolver(settings);
}

// A random situation of the guide: the agent anywhere in an ellipse, moving
// at any speed and heading; a second ellipse that overlaps it at any angle;
// the human within 0.5-4 m, facing anywhere; the goal in the next ellipse;
// context on in half, the human lost in some, a wall short of the viewpoint
// in some.
NmpcInput RandomInput(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  NmpcInput in;
  const double rot = uniform(-M_PI, M_PI), a = uniform(2.5, 8.0), b = uniform(1.0, 3.0);
  in.current = EllipseFromAxes({0.0, 0.0}, a, b, rot);
  const Eigen::Vector2d axis(std::cos(rot), std::sin(rot)), normal(-axis.y(), axis.x());
  const Eigen::Vector2d next = axis * a * uniform(0.8, 1.3) + normal * uniform(-1.0, 1.0);
  in.next = EllipseFromAxes(next, uniform(1.5, 6.0), uniform(1.0, 3.0), rot + uniform(-1.5, 1.5));
  Eigen::Vector2d p;
  do {
    p = {uniform(-a, a), uniform(-a, a)};
  } while (in.current.Level(p) > 0.7);
  in.initial << p.x(), p.y(), uniform(-M_PI, M_PI), uniform(0.0, 1.5), uniform(-0.5, 0.5);
  const double d = uniform(0.5, 4.0), bearing = uniform(-M_PI, M_PI);
  in.human = p + d * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  in.human_yaw = uniform(-M_PI, M_PI);
  in.goal = next + Eigen::Vector2d(uniform(-0.5, 0.5), uniform(-0.5, 0.5));
  in.context_sum = unit(rng) < 0.5 ? 0.0 : uniform(0.0, 1.0);
  if (unit(rng) < 0.15) {
    in.human_lost = true;
    in.rejoin_point = p + Eigen::Vector2d(uniform(-2.0, 2.0), uniform(-2.0, 2.0));
  }
  if (unit(rng) < 0.3) in.viewpoint_reach = uniform(0.5, 2.0);
  return in;
}

struct Case {
  NmpcInput input;
  int switch_step = 0;
  Iterate start;
  std::string name;
};

std::string Describe(const Case& c, const SolveResult& ipopt, const SolveResult& ours) {
  char buf[512];
  const NmpcInput& in = c.input;
  std::snprintf(buf, sizeof buf,
                "%s: agent (%.3f %.3f %.3f %.3f %.3f) human (%.3f %.3f) yaw %.3f goal (%.3f %.3f)"
                " context %.3f lost %d reach %.3f switch %d | ipopt %s f=%.8g u0=(%.5f %.5f)"
                " | structured %s f=%.8g u0=(%.5f %.5f)",
                c.name.c_str(), in.initial[0], in.initial[1], in.initial[2], in.initial[3],
                in.initial[4], in.human.x(), in.human.y(), in.human_yaw, in.goal.x(), in.goal.y(),
                in.context_sum, int(in.human_lost), in.viewpoint_reach, c.switch_step,
                ToString(ipopt.status), ipopt.objective, ipopt.first_control[0],
                ipopt.first_control[1], ToString(ours.status), ours.objective,
                ours.first_control[0], ours.first_control[1]);
  return buf;
}

bool Agree(const SolveResult& a, const SolveResult& b) {
  const double cost = std::abs(a.objective - b.objective) / std::max(1.0, std::abs(a.objective));
  return cost <= kCostTol &&
         (a.first_control - b.first_control).lpNorm<Eigen::Infinity>() <= kControlTol;
}

// The KKT conditions of the NLP at r.iterate, from the problem's functions
// alone, with Ipopt's scaling of the dual residual (s_max = 100).
struct Kkt {
  double stationarity, feasibility, complementarity, sign;
};

Kkt Residuals(const NmpcProblem& problem, const Iterate& it) {
  const int n = problem.num_variables(), m = problem.num_constraints();
  const int m_eq = unicycle::kNx * (problem.steps() + 1);
  Eigen::VectorXd lo(n), hi(n), cl(m), cu(m), g(m), grad(n);
  problem.VariableBounds(lo.data(), hi.data());
  problem.ConstraintBounds(cl.data(), cu.data());
  problem.Constraints(it.z.data(), g.data());
  problem.ObjectiveGradient(it.z.data(), grad.data());
  Eigen::VectorXd jac(problem.jacobian_rows().size());
  problem.JacobianValues(it.z.data(), jac.data());
  Eigen::VectorXd r = grad - it.z_lower + it.z_upper;
  for (Eigen::Index t = 0; t < jac.size(); ++t) {
    r[problem.jacobian_cols()[t]] += jac[t] * it.lambda[problem.jacobian_rows()[t]];
  }
  Kkt k{};
  double multipliers = it.lambda.lpNorm<1>() + it.z_lower.lpNorm<1>() + it.z_upper.lpNorm<1>();
  const double sd = std::max(100.0, multipliers / (n + m)) / 100.0;
  k.stationarity = r.lpNorm<Eigen::Infinity>() / sd;
  for (int i = 0; i < m; ++i) {
    k.feasibility =
        std::max(k.feasibility, i < m_eq ? std::abs(g[i]) : std::max(0.0, g[i] - cu[i]));
    if (i >= m_eq) {
      k.complementarity = std::max(k.complementarity, std::abs(it.lambda[i] * (cu[i] - g[i])));
      k.sign = std::max(k.sign, -it.lambda[i]);
    }
  }
  for (int j = 0; j < n; ++j) {
    if (lo[j] > -1e19) {
      k.complementarity = std::max(k.complementarity, std::abs(it.z_lower[j] * (it.z[j] - lo[j])));
      k.feasibility = std::max(k.feasibility, lo[j] - it.z[j]);
    }
    if (hi[j] < 1e19) {
      k.complementarity = std::max(k.complementarity, std::abs(it.z_upper[j] * (hi[j] - it.z[j])));
      k.feasibility = std::max(k.feasibility, it.z[j] - hi[j]);
    }
    k.sign = std::max({k.sign, -it.z_lower[j], -it.z_upper[j]});
  }
  return k;
}

void ExpectKkt(const NmpcProblem& problem, const SolveResult& r, const std::string& what) {
  const Kkt k = Residuals(problem, r.iterate);
  const StructuredSettings s;
  // Success means the scaled error is below tol; acceptable, below
  // acceptable_tol. Complementarity is Ipopt's compl_inf_tol (1e-4), also
  // bounded by the scaled error.
  const double tol = r.status == SolveStatus::kSuccess ? s.tol : s.acceptable_tol;
  EXPECT_LE(k.stationarity, tol) << what;
  EXPECT_LE(k.feasibility, r.status == SolveStatus::kSuccess ? s.constr_viol_tol : 1e-4) << what;
  EXPECT_LE(k.complementarity, 1e-4) << what;
  EXPECT_LE(k.sign, 0.0) << what;
}

// test_support::GenericInput with its switch step, from a cold start.
void PoseGeneric(NmpcProblem* problem, Iterate* start) {
  const NmpcInput in = test_support::GenericInput();
  start->Resize(*problem);
  ColdStart(*problem, in.initial, start);
  problem->SetInput(in, problem->ChooseSwitchStep(in.next, start->z.data()));
}

TEST(InteriorPointSolverTest, NameIsStructured) {
  EXPECT_STREQ(MakeStructuredSolver()->name(), "structured");
}

// 120 cold and 120 warm problems. A warm case is a receding-horizon step:
// Ipopt's solution of a random problem, moved on one period to a perturbed
// measured state and human, as the guide does it. Both backends start from
// the same point.
TEST(InteriorPointSolverTest, AgreesWithIpoptOnRandomProblems) {
  const NmpcParams params;
  NmpcProblem problem(params);
  auto ipopt = test_support::MakeTestSolver();
  auto ours = MakeStructured();
  SolveResult a, b, again;
  a.Resize(problem);
  b.Resize(problem);
  again.Resize(problem);
  std::mt19937_64 rng(20261213);
  std::normal_distribution<double> noise(0.0, 1.0);
  int agreed = 0, both_failed = 0, other_minimum = 0, warm = 0, cold = 0;
  for (int i = 0; i < 240; ++i) {
    Case c;
    c.input = RandomInput(rng);
    c.start.Resize(problem);
    ColdStart(problem, c.input.initial, &c.start);
    c.switch_step = problem.ChooseSwitchStep(c.input.next, c.start.z.data());
    c.name = "cold case " + std::to_string(i);
    if (i % 2 == 1) {
      problem.SetInput(c.input, c.switch_step);
      ipopt->Solve(problem, c.start, &a);
      if (!IsUsable(a.status)) continue;  // no plan to move on
      unicycle::State measured = a.states.col(1);
      measured.head<2>() += 0.02 * Eigen::Vector2d(noise(rng), noise(rng));
      c.input.initial = measured;
      c.input.human += 0.05 * Eigen::Vector2d(noise(rng), noise(rng));
      ShiftIterate(problem, a.iterate, params.step_s(), measured, &c.start);
      c.switch_step = problem.ChooseSwitchStep(c.input.next, c.start.z.data());
      c.name = "warm case " + std::to_string(i);
    }
    ++(c.start.has_duals ? warm : cold);
    problem.SetInput(c.input, c.switch_step);
    ipopt->Solve(problem, c.start, &a);
    ours->Solve(problem, c.start, &b);
    const bool ipopt_ok = IsUsable(a.status), ours_ok = IsUsable(b.status);
    if (ours_ok) ExpectKkt(problem, b, c.name);
    if (!ipopt_ok && !ours_ok) {
      ++both_failed;
      continue;
    }
    if (ipopt_ok && ours_ok && Agree(a, b)) {
      ++agreed;
      continue;
    }
    // The cost is not convex: from a cold start, an agent that must turn
    // round can turn either way, and which local minimum a solver lands in
    // depends on its path. Such a case passes only if both points are KKT
    // points and ours, started from Ipopt's primal-dual solution, returns
    // Ipopt's plan: the two methods then solve the same local problem.
    RecordProperty("other_minimum_" + std::to_string(i), Describe(c, a, b));
    ASSERT_FALSE(c.start.has_duals) << "a warm case must agree: " << Describe(c, a, b);
    ASSERT_TRUE(ipopt_ok && ours_ok) << "one backend failed: " << Describe(c, a, b);
    ours->Solve(problem, a.iterate, &again);
    ASSERT_TRUE(IsUsable(again.status)) << c.name << " from Ipopt's solution";
    EXPECT_TRUE(Agree(a, again)) << c.name << " from Ipopt's solution: f " << again.objective
                                 << " against " << a.objective;
    ++other_minimum;
  }
  RecordProperty("warm", warm);
  RecordProperty("cold", cold);
  RecordProperty("agree", agreed);
  RecordProperty("both_failed", both_failed);
  RecordProperty("cold_at_another_local_minimum", other_minimum);
  EXPECT_GE(warm + cold, 200);
  EXPECT_LE(other_minimum, (cold + 9) / 10) << "more than a tenth of cold starts disagree";
}

TEST(InteriorPointSolverTest, WarmStartFromTheSolutionConvergesAtOnce) {
  NmpcProblem problem{NmpcParams{}};
  Iterate start;
  PoseGeneric(&problem, &start);
  auto solver = MakeStructured();
  SolveResult cold, warm;
  cold.Resize(problem);
  warm.Resize(problem);
  solver->Solve(problem, start, &cold);
  ASSERT_EQ(cold.status, SolveStatus::kSuccess);
  ASSERT_TRUE(cold.iterate.has_duals);
  solver->Solve(problem, cold.iterate, &warm);
  ASSERT_TRUE(IsUsable(warm.status));
  EXPECT_LE(warm.iterations, 3);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * std::abs(cold.objective));
  ExpectKkt(problem, warm, "warm from the solution");
}

// Knots from the switch step on must lie in an ellipse 50 m away: no plan
// within 5 s at 2 m/s can. The solver must say so, not call it a success.
TEST(InteriorPointSolverTest, InfeasibleProblemIsNotASuccess) {
  NmpcProblem problem{NmpcParams{}};
  NmpcInput in = test_support::LeadInput();
  in.next = EllipseFromAxes({60.0, 0.0}, 2.0, 2.0);
  in.goal = {60.0, 0.0};
  problem.SetInput(in, 20);
  Iterate start;
  start.Resize(problem);
  ColdStart(problem, in.initial, &start);
  StructuredSettings settings;
  settings.max_wall_s = 60.0;
  auto solver = MakeStructuredSolver(settings);
  SolveResult r;
  r.Resize(problem);
  solver->Solve(problem, start, &r);
  EXPECT_FALSE(IsUsable(r.status)) << ToString(r.status);
  EXPECT_GT(r.iterations, 0);
}

TEST(InteriorPointSolverTest, IterationAndTimeLimitsAreNotSuccesses) {
  NmpcProblem problem{NmpcParams{}};
  Iterate start;
  PoseGeneric(&problem, &start);
  SolveResult r;
  r.Resize(problem);
  StructuredSettings few;
  few.max_iter = 2;
  few.max_wall_s = 60.0;
  MakeStructuredSolver(few)->Solve(problem, start, &r);
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  StructuredSettings no_time;
  no_time.max_wall_s = 0.0;
  MakeStructuredSolver(no_time)->Solve(problem, start, &r);
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
}

// The same problem and start give the same iterate, bit for bit: a
// simulated run must be reproducible.
TEST(InteriorPointSolverTest, IsDeterministic) {
  NmpcProblem problem{NmpcParams{}};
  Iterate start;
  PoseGeneric(&problem, &start);
  auto solver = MakeStructured();
  SolveResult r1, r2;
  r1.Resize(problem);
  r2.Resize(problem);
  solver->Solve(problem, start, &r1);
  MakeStructured()->Solve(problem, start, &r2);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.iterate.z, r2.iterate.z);
  EXPECT_EQ(r1.iterate.lambda, r2.iterate.lambda);
}

}  // namespace
}  // namespace evacsim::guidance
