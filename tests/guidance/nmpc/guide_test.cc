// The receding-horizon guide: fallback and braking when the solver fails,
// the fallback solver, a failed crossing posed later, an agent held in the
// last pair of ellipses, invalid input, the switch-step rule in the loop, and a closed loop with a
// following human along a long corridor.
#include "guidance/nmpc/guide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "guidance/nmpc/route_follower.h"
#include "guidance/nmpc/stage_cost.h"
#include "guidance/nmpc/warm_start.h"
#include "guidance/solvers/interior_point_solver.h"
#include "tests/guidance/test_support.h"

namespace evacsim::guidance {
namespace {

using test_support::LeadInput;
using test_support::MakeTestSolver;

// Delegates to Ipopt, but after `successes` usable solves reports `failure`
// (keeping the delegate's otherwise plausible plan, which must not be flown).
class FailingSolver : public NmpcSolver {
 public:
  FailingSolver(SolveStatus failure, int successes)
      : failure_(failure), successes_(successes), inner_(MakeTestSolver()) {}
  const char* name() const override { return "failing"; }
  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    ++calls;
    inner_->Solve(problem, start, result);
    if (successes_ <= 0) {
      result->status = failure_;
    } else if (IsUsable(result->status)) {
      --successes_;
    }
  }
  int calls = 0;

 private:
  SolveStatus failure_;
  int successes_;
  std::unique_ptr<NmpcSolver> inner_;
};

// Delegates to Ipopt and records each call's start and result; `fail(call,
// start)` (call counted from 0) says whether to report kInfeasible instead.
class ScriptedSolver : public NmpcSolver {
 public:
  using Script = std::function<bool(int call, const Iterate& start)>;
  explicit ScriptedSolver(Script fail) : fail_(std::move(fail)), inner_(MakeTestSolver()) {}
  const char* name() const override { return "scripted"; }
  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    starts.push_back(start);
    inner_->Solve(problem, start, result);
    if (fail_(int(iterations.size()), start)) result->status = SolveStatus::kInfeasible;
    iterations.push_back(result->iterations);
    solve_ms.push_back(result->solve_ms);
    first_controls.push_back(result->first_control);
  }
  int calls() const { return int(iterations.size()); }
  std::vector<Iterate> starts;
  std::vector<int> iterations;
  std::vector<double> solve_ms;
  std::vector<unicycle::Control> first_controls;

 private:
  Script fail_;
  std::unique_ptr<NmpcSolver> inner_;
};

TEST(GuideTest, ToStringOfEveryCommandSourceIsDistinct) {
  std::set<std::string> names;
  for (CommandSource s :
       {CommandSource::kPlan, CommandSource::kFallbackPlan, CommandSource::kBrake}) {
    const std::string name = ToString(s);
    EXPECT_FALSE(name.empty());
    EXPECT_TRUE(names.insert(name).second) << name;
  }
}

TEST(GuideTest, ConstructorRejectsBadParametersAndNoSolver) {
  NmpcParams bad;
  bad.steps = 0;
  EXPECT_THROW((Guide{bad, MakeTestSolver()}), std::invalid_argument);
  EXPECT_THROW((Guide{NmpcParams{}, nullptr}), std::invalid_argument);
}

TEST(GuideTest, FreshPlanIsFlownAndItsFirstOrderHoldIsTheControl) {
  Guide guide(NmpcParams{}, MakeTestSolver());
  const GuideCommand& cmd = guide.Step(LeadInput(), 0.1);
  ASSERT_EQ(cmd.status, SolveStatus::kSuccess) << ToString(cmd.status);
  EXPECT_EQ(cmd.source, CommandSource::kPlan);
  ASSERT_NE(guide.plan(), nullptr);
  const SolveResult& plan = *guide.plan();
  EXPECT_EQ(&plan, &guide.last_solve());
  EXPECT_EQ(cmd.control, plan.first_control);
  const double h = guide.problem().params().step_s();
  // Half-way through interval 3.
  const unicycle::Control want = 0.5 * (plan.controls.col(3) + plan.controls.col(4));
  EXPECT_LT((guide.ControlAt(3.5 * h) - want).norm(), 1e-12);
  // Past the horizon the last control is held.
  EXPECT_LT((guide.ControlAt(100.0) - plan.controls.col(plan.controls.cols() - 1)).norm(), 1e-12);
  EXPECT_EQ(guide.stats().steps, 1);
  EXPECT_EQ(guide.stats().solves, 1);
  EXPECT_EQ(guide.stats().fallbacks, 0);
}

TEST(GuideTest, AnAgentOutsideItsEllipseGetsItGrownForTheSolve) {
  // The agent at (2, 0) is 20 % outside the current ellipse (it drifted on a
  // fallback plan) and outside the next one, which leads on from their
  // overlap. (An agent inside the next ellipse is held in that one instead:
  // AtSwitchStepOneAnAgentInsideTheNextEllipseIsHeldInIt.)
  NmpcInput in = LeadInput();
  in.current = EllipseFromAxes({0.0, 0.0}, 2.0 / std::sqrt(1.2), 1.0);
  in.next = EllipseFromAxes({0.0, 2.5}, 3.0, 2.0);  // overlaps it, but not at the agent
  in.goal = {0.0, 3.0};
  ASSERT_GT(in.next.Level(in.initial.head<2>()), 1.0);
  ASSERT_NEAR(in.current.Level(in.initial.head<2>()), 1.2, 1e-12);
  Guide guide(NmpcParams{}, MakeTestSolver());
  const GuideCommand& cmd = guide.Step(in, 0.1);
  EXPECT_EQ(cmd.status, SolveStatus::kSuccess) << ToString(cmd.status);
  EXPECT_EQ(cmd.source, CommandSource::kPlan);
  EXPECT_EQ(guide.stats().regrown, 1);
  // The grown ellipse is the one solved, about the same centre; the agent,
  // at rest, is its own stopping point, at level 0.9 in it.
  const Ellipse& solved = guide.problem().input().current;
  EXPECT_EQ(solved.center, in.current.center);
  EXPECT_NEAR(solved.Level(in.initial.head<2>()), 0.9, 1e-12);
  // The knots from the switch step on are in the next ellipse as given.
  const SolveResult& plan = *guide.plan();
  for (int k = guide.problem().switch_step(); k < plan.states.cols(); ++k) {
    EXPECT_LE(in.next.Level(plan.states.col(k).head<2>()), 1.0 + 1e-6) << k;
  }
  // Inside its ellipse the agent's input is solved as given.
  in.current = EllipseFromAxes({0.0, 0.0}, 4.0, 1.0);
  guide.Step(in, 0.1);
  EXPECT_EQ(guide.stats().regrown, 1);
  EXPECT_EQ(guide.problem().input().current.shape, in.current.shape);
}

TEST(GuideTest, AnAgentOutsideItsEllipseFlyingOutGetsItGrownToItsStop) {
  // Outside, at level 1.02 on the long axis, flying outward at 1.2 m/s: it
  // needs 0.48 m to stop at a_max = 1.5 m/s^2. Grown only to hold the agent
  // at 0.99, the ellipse leaves it 1.5 cm: no plan (the bench corridor's
  // infeasible solves).
  NmpcInput in = LeadInput();
  in.current = EllipseFromAxes({0.0, 0.0}, 2.0 / std::sqrt(1.02), 1.0);
  in.next = EllipseFromAxes({0.0, 2.5}, 3.0, 2.0);  // to the side: no help there
  in.goal = {0.0, 3.0};
  in.initial[unicycle::kV] = 1.2;
  ASSERT_GT(in.current.Level(in.initial.head<2>()), 1.0);
  const Eigen::Vector2d rest = in.initial.head<2>() + Eigen::Vector2d(0.48, 0.0);
  Guide guide(NmpcParams{}, MakeTestSolver());
  const GuideCommand& cmd = guide.Step(in, 0.1);
  EXPECT_TRUE(IsUsable(cmd.status)) << ToString(cmd.status);
  EXPECT_EQ(guide.stats().regrown, 1);
  EXPECT_NEAR(guide.problem().input().current.Level(rest), 0.9, 1e-9);
  // Grown to hold the agent alone, the same problem has no solution.
  NmpcInput agent_only = in;
  agent_only.current.shape *= 0.99 / in.current.Level(in.initial.head<2>());
  NmpcProblem problem{NmpcParams{}};
  problem.SetInput(agent_only, problem.steps());
  Iterate start;
  start.Resize(problem);
  ColdStart(problem, in.initial, &start);
  SolveResult r;
  r.Resize(problem);
  MakeTestSolver()->Solve(problem, start, &r);
  EXPECT_FALSE(IsUsable(r.status)) << ToString(r.status);
  // Inside its ellipse, even flying out fast, the agent's ellipse is not grown.
  in.current = EllipseFromAxes({0.0, 0.0}, 2.0 / std::sqrt(0.98), 1.0);
  guide.Step(in, 0.1);
  EXPECT_EQ(guide.stats().regrown, 1);
  EXPECT_EQ(guide.problem().input().current.shape, in.current.shape);
}

TEST(GuideTest, AtSwitchStepOneAnAgentInsideTheNextEllipseIsHeldInIt) {
  // The agent is at the current ellipse's edge (level 0.999), inside the
  // next one, and flies on into it at 0.8 m/s: its first midpoint leaves the
  // current ellipse, so holding it there (s = 1) has no solution. The switch
  // is complete: the next ellipse holds the whole horizon.
  NmpcInput in = LeadInput();
  in.current = EllipseFromAxes({0.0, 0.0}, 2.0 / std::sqrt(0.999), 1.0);
  in.next = EllipseFromAxes({5.0, 0.0}, 4.0, 1.5);
  in.initial[unicycle::kV] = 0.3;  // stops inside the current one: not grown
  in.goal = {6.0, 0.0};
  ASSERT_LT(in.next.Level(in.initial.head<2>()), 1.0);
  Guide guide(NmpcParams{}, MakeTestSolver());
  // A warm start with knot 1 in the next ellipse puts the switch at 1.
  guide.Step(in, 0.1);
  ASSERT_TRUE(guide.plan() != nullptr);
  in.initial[unicycle::kV] = 0.8;
  const GuideCommand& cmd = guide.Step(in, 0.0);
  EXPECT_TRUE(IsUsable(cmd.status)) << ToString(cmd.status);
  EXPECT_EQ(guide.problem().input().current.center, in.next.center);
  EXPECT_EQ(guide.problem().switch_step(), guide.problem().steps() + 1);
  for (int k = 0; k < guide.plan()->states.cols(); ++k) {
    EXPECT_LE(in.next.Level(guide.plan()->states.col(k).head<2>()), 1.0 + 1e-6) << k;
  }
}

TEST(GuideTest, FailedSolveFallsBackOnThePreviousPlanThenBrakes) {
  auto owned = std::make_unique<FailingSolver>(SolveStatus::kInfeasible, 2);
  FailingSolver* solver = owned.get();
  Guide guide(NmpcParams{}, std::move(owned));
  NmpcInput in = LeadInput();
  const double dt = 0.1, h = guide.problem().params().step_s();
  const double horizon = guide.problem().params().horizon_s;
  // The agent flies each command for one period, as in the trial loop.
  auto fly = [&] {
    in.initial = unicycle::Rk4Step(in.initial, guide.ControlAt(0.0), guide.ControlAt(dt), dt);
  };

  ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);
  fly();
  ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);
  ASSERT_NE(guide.plan(), nullptr);
  const Eigen::MatrixXd controls = guide.plan()->controls;  // the plan to fall back on
  fly();

  int step = 2;
  double age = 0.0;
  // The plan is flown on, moved in time, while it has more than one step left.
  while (age + dt < horizon - h) {
    ++step;
    age += dt;
    const GuideCommand& cmd = guide.Step(in, dt);
    ASSERT_EQ(cmd.status, SolveStatus::kInfeasible);
    ASSERT_EQ(cmd.source, CommandSource::kFallbackPlan) << "step " << step << " age " << age;
    ASSERT_NE(guide.plan(), nullptr);
    EXPECT_EQ(guide.plan()->controls, controls) << "the failed solve replaced the plan";
    const double pos = age / h;
    const int j = static_cast<int>(pos);
    const Eigen::Vector2d want =
        (1.0 - (pos - j)) * controls.col(j) + (pos - j) * controls.col(j + 1);
    EXPECT_LT((cmd.control - want).norm(), 1e-9) << "step " << step;
    EXPECT_EQ(guide.stats().fallbacks, step - 2);
    EXPECT_EQ(guide.stats().brakes, 0);
    fly();
  }
  EXPECT_GT(step, 40);  // about 4.8 s of fallback at 0.1 s periods

  // The plan has run out: brake, from the measured state.
  in.initial[unicycle::kV] = 1.0;
  in.initial[unicycle::kOmega] = 0.4;
  const GuideCommand& brake = guide.Step(in, dt);
  ++step;
  EXPECT_EQ(brake.source, CommandSource::kBrake);
  EXPECT_EQ(guide.plan(), nullptr);
  const UnicycleBounds& b = guide.problem().params().bounds;
  EXPECT_DOUBLE_EQ(brake.control[unicycle::kA], -b.a_max);  // -1 / 0.5 s, clamped
  EXPECT_DOUBLE_EQ(brake.control[unicycle::kAlpha], -0.8);  // -0.4 / 0.5 s
  EXPECT_EQ(guide.ControlAt(0.05), brake.control);
  EXPECT_EQ(guide.stats().fallbacks, step - 2);
  EXPECT_EQ(guide.stats().brakes, 1);
  EXPECT_EQ(guide.stats().solves, step);
  EXPECT_EQ(solver->calls, guide.stats().solves + guide.stats().cold_retries);
  EXPECT_EQ(guide.stats().steps, step);
  EXPECT_EQ(guide.stats().solver_fallbacks, 0);  // there is no fallback solver
  EXPECT_EQ(guide.fallback_solver(), nullptr);

  // Without a plan every further failure brakes.
  EXPECT_EQ(guide.Step(in, dt).source, CommandSource::kBrake);
  EXPECT_EQ(guide.stats().brakes, 2);

  guide.Reset();
  EXPECT_EQ(guide.stats().steps, 0);
  EXPECT_EQ(guide.stats().fallbacks, 0);
  EXPECT_EQ(guide.plan(), nullptr);
}

TEST(GuideTest, FailureWithoutAnyPlanBrakes) {
  Guide guide(NmpcParams{}, std::make_unique<FailingSolver>(SolveStatus::kNumericalFailure, 0));
  NmpcInput in = LeadInput();
  in.initial[unicycle::kV] = 0.3;
  in.initial[unicycle::kOmega] = -0.5;
  const GuideCommand& cmd = guide.Step(in, 0.1);
  EXPECT_EQ(cmd.status, SolveStatus::kNumericalFailure);
  EXPECT_EQ(cmd.source, CommandSource::kBrake);
  EXPECT_EQ(guide.plan(), nullptr);
  EXPECT_DOUBLE_EQ(cmd.control[unicycle::kA], -0.6);
  EXPECT_DOUBLE_EQ(cmd.control[unicycle::kAlpha], 1.0);
  EXPECT_EQ(guide.stats().fallbacks, 1);
  EXPECT_EQ(guide.stats().brakes, 1);
  EXPECT_EQ(guide.stats().solves, 1);
}

TEST(GuideTest, TheFallbackSolverSolvesOnlyWhatThePrimaryFailsFromTheSameStart) {
  // The primary fails its third solve (the second warm one) only.
  auto primary_owned =
      std::make_unique<ScriptedSolver>([](int call, const Iterate&) { return call == 2; });
  auto fallback_owned = std::make_unique<ScriptedSolver>([](int, const Iterate&) { return false; });
  ScriptedSolver* primary = primary_owned.get();
  ScriptedSolver* fallback = fallback_owned.get();
  Guide guide(NmpcParams{}, std::move(primary_owned), std::move(fallback_owned));
  EXPECT_EQ(guide.fallback_solver(), fallback);
  NmpcInput in = LeadInput();
  const double dt = 0.1;
  auto fly = [&] {
    in.initial = unicycle::Rk4Step(in.initial, guide.ControlAt(0.0), guide.ControlAt(dt), dt);
  };

  for (int step = 0; step < 2; ++step) {
    ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);
    fly();
  }
  EXPECT_EQ(fallback->calls(), 0) << "called while the primary succeeded";
  EXPECT_EQ(guide.stats().solver_fallbacks, 0);

  const GuideCommand& cmd = guide.Step(in, dt);
  ASSERT_EQ(primary->calls(), 3);
  ASSERT_EQ(fallback->calls(), 1);
  // From the primary's warm start, not a cold one.
  EXPECT_TRUE(primary->starts[2].has_duals);
  EXPECT_EQ(fallback->starts[0].z, primary->starts[2].z);
  EXPECT_EQ(fallback->starts[0].lambda, primary->starts[2].lambda);
  EXPECT_TRUE(fallback->starts[0].has_duals);
  EXPECT_EQ(guide.last_start().z, fallback->starts[0].z);
  // The fallback's plan is flown, and the period costs both solves.
  EXPECT_EQ(cmd.status, SolveStatus::kSuccess) << ToString(cmd.status);
  EXPECT_EQ(cmd.source, CommandSource::kPlan);
  ASSERT_EQ(guide.plan(), &guide.last_solve());
  EXPECT_EQ(cmd.control, fallback->first_controls[0]);
  EXPECT_EQ(guide.last_solve().iterations, primary->iterations[2] + fallback->iterations[0]);
  EXPECT_DOUBLE_EQ(guide.last_solve().solve_ms, primary->solve_ms[2] + fallback->solve_ms[0]);
  EXPECT_EQ(guide.stats().solver_fallbacks, 1);
  EXPECT_EQ(guide.stats().cold_retries, 0);
  EXPECT_EQ(guide.stats().fallbacks, 0);
  EXPECT_EQ(guide.stats().solves, 3);
  fly();

  // The primary is asked first again at the next period.
  ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);
  EXPECT_EQ(primary->calls(), 4);
  EXPECT_EQ(fallback->calls(), 1);
  EXPECT_EQ(guide.stats().solver_fallbacks, 1);
}

TEST(GuideTest, WhenTheFallbackFailsTooItRetriesCold) {
  // The primary fails every warm start; the fallback too, but not cold.
  auto fail_warm = [](int, const Iterate& start) { return start.has_duals; };
  auto primary_owned = std::make_unique<ScriptedSolver>(fail_warm);
  auto fallback_owned = std::make_unique<ScriptedSolver>(fail_warm);
  ScriptedSolver* primary = primary_owned.get();
  ScriptedSolver* fallback = fallback_owned.get();
  Guide guide(NmpcParams{}, std::move(primary_owned), std::move(fallback_owned));
  NmpcInput in = LeadInput();
  const double dt = 0.1;
  ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);  // a cold start
  EXPECT_EQ(fallback->calls(), 0);
  in.initial = unicycle::Rk4Step(in.initial, guide.ControlAt(0.0), guide.ControlAt(dt), dt);

  const GuideCommand& cmd = guide.Step(in, dt);
  // Primary warm, fallback warm, then the fallback cold: not the primary,
  // which failed this problem.
  ASSERT_EQ(primary->calls(), 2);
  ASSERT_EQ(fallback->calls(), 2);
  EXPECT_TRUE(fallback->starts[0].has_duals);
  EXPECT_FALSE(fallback->starts[1].has_duals);
  EXPECT_EQ(guide.last_start().z, fallback->starts[1].z);
  EXPECT_EQ(cmd.status, SolveStatus::kSuccess) << ToString(cmd.status);
  EXPECT_EQ(cmd.source, CommandSource::kPlan);
  EXPECT_EQ(cmd.control, fallback->first_controls[1]);
  EXPECT_EQ(guide.last_solve().iterations,
            primary->iterations[1] + fallback->iterations[0] + fallback->iterations[1]);
  EXPECT_DOUBLE_EQ(guide.last_solve().solve_ms,
                   primary->solve_ms[1] + fallback->solve_ms[0] + fallback->solve_ms[1]);
  EXPECT_EQ(guide.stats().solver_fallbacks, 1);
  EXPECT_EQ(guide.stats().cold_retries, 1);
  EXPECT_EQ(guide.stats().fallbacks, 0);
}

TEST(GuideTest, WithoutAFallbackSolverTheColdRetryUsesThePrimary) {
  auto owned =
      std::make_unique<ScriptedSolver>([](int, const Iterate& start) { return start.has_duals; });
  ScriptedSolver* solver = owned.get();
  Guide guide(NmpcParams{}, std::move(owned));
  EXPECT_EQ(guide.fallback_solver(), nullptr);
  NmpcInput in = LeadInput();
  const double dt = 0.1;
  ASSERT_EQ(guide.Step(in, dt).source, CommandSource::kPlan);
  in.initial = unicycle::Rk4Step(in.initial, guide.ControlAt(0.0), guide.ControlAt(dt), dt);
  const GuideCommand& cmd = guide.Step(in, dt);
  ASSERT_EQ(solver->calls(), 3);
  EXPECT_FALSE(solver->starts[2].has_duals);
  EXPECT_EQ(cmd.source, CommandSource::kPlan);
  EXPECT_EQ(guide.last_solve().iterations, solver->iterations[1] + solver->iterations[2]);
  EXPECT_EQ(guide.stats().cold_retries, 1);
  EXPECT_EQ(guide.stats().solver_fallbacks, 0);
}

TEST(GuideTest, BothSolversFailingFallsBackOnThePreviousPlan) {
  auto primary_owned =
      std::make_unique<ScriptedSolver>([](int call, const Iterate&) { return call > 0; });
  auto fallback_owned = std::make_unique<ScriptedSolver>([](int, const Iterate&) { return true; });
  ScriptedSolver* fallback = fallback_owned.get();
  Guide guide(NmpcParams{}, std::move(primary_owned), std::move(fallback_owned));
  ASSERT_EQ(guide.Step(LeadInput(), 0.1).source, CommandSource::kPlan);
  const Eigen::MatrixXd controls = guide.plan()->controls;
  const GuideCommand& cmd = guide.Step(LeadInput(), 0.1);
  EXPECT_EQ(cmd.status, SolveStatus::kInfeasible);
  EXPECT_EQ(cmd.source, CommandSource::kFallbackPlan);
  EXPECT_EQ(guide.plan()->controls, controls);
  EXPECT_EQ(fallback->calls(), 2);  // warm, then cold
  EXPECT_EQ(guide.stats().solver_fallbacks, 1);
  EXPECT_EQ(guide.stats().cold_retries, 1);
  EXPECT_EQ(guide.stats().fallbacks, 1);
}

// A crossing into the next ellipse that the agent can reach: a plan from
// rest at (0.5, 0) toward a goal in the next ellipse, which the current one
// meets at x = 1 to 2.
NmpcInput CrossingInput() {
  NmpcInput in = LeadInput();
  in.initial << 0.5, 0.0, 0.0, 0.0, 0.0;
  in.human = {-1.0, 0.0};
  in.current = EllipseFromAxes({0.0, 0.0}, 2.0, 1.0);
  in.next = EllipseFromAxes({5.0, 0.0}, 4.0, 1.5);
  in.goal = {4.5, 0.0};  // within the horizon's reach: the first plan ends in the next ellipse
  return in;
}

// Two periods flown from `in`: the second plan's crossing is the warm
// start's, at knot guide->problem().switch_step().
void PlanACrossing(Guide* guide, NmpcInput* in) {
  for (int period = 0; period < 2; ++period) {
    ASSERT_EQ(guide->Step(*in, 0.1).source, CommandSource::kPlan);
    in->initial = unicycle::Rk4Step(in->initial, guide->ControlAt(0.0), guide->ControlAt(0.1), 0.1);
  }
  ASSERT_LE(guide->problem().switch_step(), 20);
}

// The structured backend, with Ipopt as the fallback, counted.
struct StructuredGuide {
  StructuredGuide() {
    auto fallback_owned =
        std::make_unique<ScriptedSolver>([](int, const Iterate&) { return false; });
    fallback = fallback_owned.get();
    guide =
        std::make_unique<Guide>(NmpcParams{}, MakeStructuredSolver(), std::move(fallback_owned));
  }
  ScriptedSolver* fallback;
  std::unique_ptr<Guide> guide;
};

TEST(GuideTest, ACrossingOutOfReachIsPosedLaterNotHandedToTheFallback) {
  StructuredGuide g;
  NmpcInput in = CrossingInput();
  ASSERT_NO_FATAL_FAILURE(PlanACrossing(g.guide.get(), &in));
  const int planned = g.guide->problem().switch_step();
  // Pushed 2 m back at rest: the warm start still crosses at `planned`,
  // which the agent can no longer reach (2.5 m from rest needs 1.8 s).
  in.initial << -1.5, 0.0, 0.0, 0.0, 0.0;
  const GuideCommand& cmd = g.guide->Step(in, 0.0);
  EXPECT_EQ(cmd.source, CommandSource::kPlan) << ToString(cmd.status);
  EXPECT_EQ(g.guide->stats().relaxed, 1);
  EXPECT_EQ(g.guide->stats().solver_fallbacks, 0);
  EXPECT_EQ(g.fallback->calls(), 0);
  const int later = g.guide->problem().switch_step();
  EXPECT_GT(later, planned);
  const SolveResult& plan = *g.guide->plan();
  for (int k = 0; k < plan.states.cols(); ++k) {
    const Ellipse& e = k < later ? in.current : in.next;
    EXPECT_LE(e.Level(plan.states.col(k).head<2>()), 1.0 + 1e-6) << k;
  }
}

TEST(GuideTest, ABreaksCrossingBroughtForwardOutOfReachFliesThePlanInHand) {
  StructuredGuide g;
  NmpcInput in = CrossingInput();
  in.breaking_deadlock = true;
  ASSERT_NO_FATAL_FAILURE(PlanACrossing(g.guide.get(), &in));
  const Eigen::MatrixXd controls = g.guide->plan()->controls;
  in.initial << -1.5, 0.0, 0.0, 0.0, 0.0;
  const GuideCommand& cmd = g.guide->Step(in, 0.0);
  EXPECT_EQ(cmd.source, CommandSource::kFallbackPlan) << ToString(cmd.status);
  EXPECT_EQ(g.guide->plan()->controls, controls);
  EXPECT_EQ(g.guide->stats().forward_out_of_reach, 1);
  EXPECT_EQ(g.guide->stats().relaxed, 0);
  EXPECT_EQ(g.fallback->calls(), 0);
}

TEST(GuideTest, AnAgentANewPairDoesNotHoldIsHeldInTheLastPairsEllipse) {
  // Flying east at 1.2 m/s inside A, it can brake there. The route then
  // offers the pair (B, A): B, north of A, does not hold the agent.
  const Ellipse a = EllipseFromAxes({0.0, 0.0}, 2.0, 1.0);
  const Ellipse b = EllipseFromAxes({0.0, 2.5}, 2.0, 2.0);
  NmpcInput in = LeadInput();
  in.initial << 1.0, 0.0, 0.0, 1.2, 0.0;
  in.human = {-1.0, 0.0};
  in.current = a;
  in.next = EllipseFromAxes({4.0, 0.0}, 2.5, 1.0);
  in.goal = {4.0, 0.0};
  Guide guide(NmpcParams{}, MakeStructuredSolver());
  ASSERT_EQ(guide.Step(in, 0.1).source, CommandSource::kPlan);
  in.current = b;
  in.next = a;
  in.goal = {0.0, 2.5};
  ASSERT_GT(b.Level(in.initial.head<2>()), 1.0);
  const GuideCommand& cmd = guide.Step(in, 0.0);
  EXPECT_EQ(cmd.source, CommandSource::kPlan) << ToString(cmd.status);
  EXPECT_EQ(guide.stats().held_pairs, 1);
  EXPECT_EQ(guide.stats().regrown, 0);  // not B grown past the free space
  const NmpcInput& posed = guide.problem().input();
  EXPECT_EQ(posed.current.center, a.center);
  EXPECT_EQ(posed.current.shape, a.shape);
  EXPECT_EQ(posed.next.center, b.center);
  const SolveResult& plan = *guide.plan();
  for (int k = 0; k < plan.states.cols(); ++k) {
    const Eigen::Vector2d p = plan.states.col(k).head<2>();
    EXPECT_LE(std::min(a.Level(p), b.Level(p)), 1.0 + 1e-6) << k;
  }
}

TEST(GuideTest, InvalidInputIsReportedNotSolvedAndDoesNotThrow) {
  auto owned = std::make_unique<FailingSolver>(SolveStatus::kInfeasible, 1);
  FailingSolver* solver = owned.get();
  Guide guide(NmpcParams{}, std::move(owned));
  NmpcInput bad = LeadInput();
  bad.initial[unicycle::kX] = std::numeric_limits<double>::quiet_NaN();
  GuideCommand cmd;
  EXPECT_NO_THROW(cmd = guide.Step(bad, 0.1));
  EXPECT_EQ(cmd.status, SolveStatus::kInvalidInput);
  EXPECT_EQ(cmd.source, CommandSource::kBrake);
  EXPECT_TRUE(cmd.control.allFinite());
  EXPECT_EQ(cmd.control, unicycle::Control::Zero());
  EXPECT_EQ(solver->calls, 0);
  EXPECT_EQ(guide.stats().solves, 0);
  EXPECT_EQ(guide.stats().invalid_inputs, 1);
  EXPECT_EQ(guide.stats().fallbacks, 1);

  // With a plan, an invalid input falls back on it. A NaN period length
  // does not poison the plan's clock either.
  ASSERT_EQ(guide.Step(LeadInput(), 0.1).source, CommandSource::kPlan);
  NmpcInput bad_ellipse = LeadInput();
  bad_ellipse.next.shape(0, 0) = -1.0;
  EXPECT_NO_THROW(cmd = guide.Step(bad_ellipse, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(cmd.status, SolveStatus::kInvalidInput);
  EXPECT_EQ(cmd.source, CommandSource::kFallbackPlan);
  EXPECT_TRUE(cmd.control.allFinite());
  EXPECT_EQ(cmd.control, guide.plan()->first_control);  // age 0: NaN counted as no time
  EXPECT_EQ(solver->calls, 1);
  EXPECT_EQ(guide.stats().invalid_inputs, 2);
}

TEST(GuideDeathTest, ControlAtANaNTimeGivesAFiniteControl) {
  // ControlAt(t) turns t into a knot index; a NaN must not become an
  // out-of-range index. Run in a child process, since it may crash.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Guide guide(NmpcParams{}, MakeTestSolver());
  ASSERT_EQ(guide.Step(LeadInput(), 0.1).source, CommandSource::kPlan);
  EXPECT_EXIT(
      {
        const unicycle::Control u = guide.ControlAt(std::numeric_limits<double>::quiet_NaN());
        std::exit(u.allFinite() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

// --- Closed loop along a long corridor ------------------------------------------

// A straight corridor along +x, 40 m long and 3 m wide, covered by five
// ellipses that overlap by 3 m; the waypoints are the overlap centres and
// the exit at the far end.
Route CorridorRoute() {
  Route route;
  for (int i = 0; i < 5; ++i) {
    route.ellipses.push_back(EllipseFromAxes({4.0 + 8.0 * i, 0.0}, 5.5, 1.5));
    route.waypoints.emplace_back(i < 4 ? 8.0 + 8.0 * i : 40.0, 0.0);
  }
  return route;
}

// The paper's simulated target without occlusion: it walks toward the agent
// at 1 m/s while the agent is more than 1 m away, facing where it walks.
struct FollowerHuman {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  void Step(const Eigen::Vector2d& agent, double dt) {
    const Eigen::Vector2d d = agent - position;
    if (d.norm() <= 1.0) return;
    yaw = std::atan2(d.y(), d.x());
    position += std::min(1.0 * dt, d.norm() - 1.0) * d.normalized();
  }
};

TEST(GuideTest, LeadsTheHumanTheWholeWayAlongALongCorridor) {
  const Route route = CorridorRoute();
  const Eigen::Vector2d exit = route.waypoints.back();
  RouteFollower follower(route, 3.0, 2.0);
  Guide guide(NmpcParams{}, MakeTestSolver());
  FollowerHuman human;
  unicycle::State uav;
  uav << 2.0, 0.0, 0.0, 0.0, 0.0;
  NmpcInput input;
  const double dt = 0.1;
  constexpr int kMaxSteps = 600;  // 60 s for 38 m at 1 m/s
  Iterate previous, expected_start;
  previous.Resize(guide.problem());
  expected_start.Resize(guide.problem());
  bool had_plan = false;
  int switches = 0, steps = 0, behind = 0;
  double max_gap = 0.0;

  for (; steps < kMaxSteps; ++steps) {
    input.initial = uav;
    input.human = human.position;
    input.human_yaw = human.yaw;
    follower.Update(uav.head<2>(), &input);
    const int retries_before = guide.stats().cold_retries;
    const GuideCommand& cmd = guide.Step(input, dt);
    ASSERT_EQ(cmd.source, CommandSource::kPlan)
        << "step " << steps << ": " << ToString(cmd.status) << " at x=" << uav.x();

    // The switch step is the documented rule applied to the start the plan
    // was solved from: the shifted previous plan, or a cold start when the
    // guide had to retry cold.
    const NmpcProblem& p = guide.problem();
    if (had_plan && guide.stats().cold_retries == retries_before) {
      ShiftIterate(p, previous, dt, uav, &expected_start);
    } else {
      ColdStart(p, uav, &expected_start);
    }
    // ...and, when no knot of that start reaches the next ellipse but the
    // goal is in it within 5 m (half the horizon at 2 m/s), the last knot.
    int expected_switch = p.ChooseSwitchStep(input.next, expected_start.z.data());
    if (expected_switch > p.steps() && input.next.Contains(input.goal) &&
        (input.goal - uav.head<2>()).norm() <= 5.0) {
      expected_switch = p.steps();
    }
    // ...and at 1 with the agent inside the next ellipse, none: the next
    // ellipse is then the current one too.
    if (expected_switch == 1 && input.next.Level(uav.head<2>()) < 1.0) {
      expected_switch = p.steps() + 1;
      EXPECT_EQ(p.input().current.center, input.next.center) << "step " << steps;
    }
    EXPECT_EQ(p.switch_step(), expected_switch) << "step " << steps;
    if (p.switch_step() > 1 && p.switch_step() <= p.steps()) ++switches;
    // Every knot of the flown plan is in its active ellipse.
    const Eigen::VectorXd& z = guide.plan()->iterate.z;
    for (int k = 1; k <= p.steps(); ++k) {
      ASSERT_LE(p.ActiveEllipse(k).Level(p.StateAt(z.data(), k).head<2>()), 1.0 + 1e-6)
          << "step " << steps << " knot " << k;
    }
    previous = guide.plan()->iterate;
    had_plan = true;

    uav = unicycle::Rk4Step(uav, guide.ControlAt(0.0), guide.ControlAt(dt), dt);
    human.Step(uav.head<2>(), dt);
    // Leading: the agent is ahead of the human, within the 7.5 m the human
    // can see.
    if (uav.x() < human.position.x()) ++behind;
    max_gap = std::max(max_gap, (uav.head<2>() - human.position).norm());
    // The agent stays in the corridor.
    bool inside = false;
    for (const Ellipse& e : route.ellipses) inside = inside || e.Contains(uav.head<2>(), 1e-3);
    ASSERT_TRUE(inside) << "step " << steps << " agent left the free space at " << uav.x() << ", "
                        << uav.y();
    if ((human.position - exit).norm() <= 2.0) break;
  }
  EXPECT_LT(steps, kMaxSteps) << "the human stopped at x=" << human.position.x()
                              << " and the agent at x=" << uav.x();
  EXPECT_LE((human.position - exit).norm(), 2.0);
  EXPECT_EQ(guide.stats().fallbacks, 0);
  EXPECT_EQ(guide.stats().brakes, 0);
  // Every warm-started solve succeeded, across each of the four ellipse
  // switches too (no cold retry was needed).
  EXPECT_EQ(guide.stats().cold_retries, 0);
  EXPECT_EQ(behind, 0);
  EXPECT_LT(max_gap, 7.5);
  EXPECT_EQ(follower.leg(), follower.legs() - 1);
  EXPECT_GT(switches, 0) << "the loop never planned across an ellipse switch";
  RecordProperty("steps", steps);
  RecordProperty("cold_retries", guide.stats().cold_retries);
}

}  // namespace
}  // namespace evacsim::guidance
