#include "guidance/nmpc/guide.h"

#include <algorithm>
#include <cmath>

#include "guidance/nmpc/warm_start.h"

namespace evacsim::guidance {

const char* ToString(CommandSource source) {
  switch (source) {
    case CommandSource::kPlan: return "plan";
    case CommandSource::kFallbackPlan: return "fallback_plan";
    case CommandSource::kBrake: return "brake";
  }
  return "unknown";
}

namespace {

// Where the agent would come to rest braking straight ahead at full
// deceleration.
Eigen::Vector2d RestPoint(const UnicycleBounds& b, const unicycle::State& w) {
  const double v = std::max(0.0, w[unicycle::kV]);
  const double stop = b.a_max > 0.0 ? v * v / (2.0 * b.a_max) : 0.0;
  const double theta = w[unicycle::kTheta];
  return w.head<2>() + stop * Eigen::Vector2d(std::cos(theta), std::sin(theta));
}

// The same current and next ellipses (by centre: a grown ellipse keeps its
// ellipse's centre).
bool SamePair(const NmpcInput& a, const NmpcInput& b) {
  return a.current.center == b.current.center && a.next.center == b.next.center;
}

// At s = 1 only knot 0 and the first midpoint are held in the current
// ellipse. Once the agent is inside the next one too, that first stretch
// may still leave the current ellipse (the agent at its edge, flying on
// into the next): the switch is complete, and the next ellipse holds it all.
bool SwitchComplete(const NmpcInput& input, int switch_step) {
  return switch_step == 1 && input.next.Level(input.initial.head<2>()) < 1.0;
}

}  // namespace

// NmpcProblem::ChooseSwitchStep, but for two cases. When no knot of the
// start reaches the next ellipse and the goal lies in it, within half the
// horizon's flight at full speed, the last knot is held there: the warm start
// of an agent pinned against its current ellipse's edge, with the goal and
// the viewpoint just across in the next one, never enters the next ellipse,
// so the switch step would never let it. And while a deadlock is being
// broken, a switch planned at knot s comes at s - 1 or sooner in the next
// solve. Else it can be put off for good: the plan holds the knots before s
// in the current ellipse, so it crosses exactly at s; the start, the plan
// moved on by one period (0.1 s) of a knot's 0.125 s, has knot s - 1 short of
// the crossing, and the next plan crosses at s again. The agent hovers at the
// current ellipse's edge with a crossing always the same time ahead (the
// Table I sweep's deadlocks, DESIGN.md "Breaking a deadlock").
int Guide::SwitchStep(const NmpcInput& input, bool bring_forward, bool* brought_forward) const {
  int s = problem_.ChooseSwitchStep(input.next, start_.z.data());
  const int n = problem_.steps();
  const NmpcParams& p = problem_.params();
  const double reach = 0.5 * p.bounds.v_max * p.horizon_s;
  if (s > n && input.next.Contains(input.goal) &&
      (input.goal - input.initial.head<2>()).norm() <= reach) {
    s = n;
  }
  const NmpcInput& last = problem_.input();
  const int last_s = problem_.switch_step();
  const bool same_switch = has_plan_ && last_s <= n && SamePair(last, input);
  const bool forward = bring_forward && input.breaking_deadlock && same_switch && s >= last_s;
  if (brought_forward) *brought_forward = forward;
  return forward ? std::max(1, last_s - 1) : s;
}

const NmpcInput& Guide::SetProblem(const NmpcInput& input, bool bring_forward) {
  const int s = SwitchStep(input, bring_forward, &brought_forward_);
  if (SwitchComplete(input, s)) {
    switched_ = input;
    switched_.current = input.next;
    problem_.SetInput(switched_, problem_.steps() + 1);
    return switched_;
  }
  problem_.SetInput(input, s);
  return input;
}

Guide::Guide(const NmpcParams& params, std::unique_ptr<NmpcSolver> solver,
             std::unique_ptr<NmpcSolver> fallback)
    : problem_(params), solver_(std::move(solver)), fallback_(std::move(fallback)) {
  if (!solver_) throw std::invalid_argument("Guide needs a solver");
  results_[0].Resize(problem_);
  results_[1].Resize(problem_);
  start_.Resize(problem_);
}

void Guide::Reset() {
  has_plan_ = false;
  has_solved_ = false;
  plan_age_s_ = 0.0;
  stats_ = {};
  command_ = {};
}

const GuideCommand& Guide::Step(const NmpcInput& given, double since_last_s) {
  ++stats_.steps;
  if (has_plan_) plan_age_s_ += std::isfinite(since_last_s) ? std::max(0.0, since_last_s) : 0.0;
  const int slot = has_plan_ ? 1 - plan_ : plan_;
  if (!CheckInput(given).empty()) {
    ++stats_.invalid_inputs;
    command_.status = SolveStatus::kInvalidInput;
  } else {
    command_.status = Solve(given, slot);
  }
  ChooseSource(given, slot);
  command_.control = ControlAt(0.0);
  return command_;
}

SolveStatus Guide::Solve(const NmpcInput& given, int slot) {
  const NmpcInput& input = HoldingAgent(given);
  PrepareStart(input);
  const NmpcInput& posed = SetProblem(input);
  SolveResult& result = results_[slot];
  solver_->Solve(problem_, start_, &result);
  ++stats_.solves;
  if (!IsUsable(result.status)) Recover(posed, &result);
  if (IsUsable(result.status)) {
    solved_ = problem_.input();
    solved_grown_ = grown_;
    has_solved_ = true;
  }
  last_ = slot;
  return result.status;
}

// The steps after a failed solve of `posed`, in order, until one solves.
void Guide::Recover(const NmpcInput& posed, SolveResult* result) {
  if (brought_forward_ && has_plan_) {
    // A deadlock break asked for the crossing a knot sooner than the agent
    // can reach it. The plan in hand crosses in real time, a period sooner
    // each period, where a plan solved again at the later knot would put
    // the crossing off once more (SwitchStep): it is flown on.
    ++stats_.forward_out_of_reach;
    return;
  }
  if (Relax(posed, result)) {
    ++stats_.relaxed;
    return;
  }
  if (fallback_) {
    // The same problem from the same start: what the primary could not
    // solve, not an easier problem, so that the count is of its failures.
    SolveAgain(*fallback_, result);
    ++stats_.solver_fallbacks;
  }
  if (!IsUsable(result->status) && start_.has_duals) {
    // A safety net: a warm start far from the new solution (the person
    // turned, sight was regained) can stall the solver where a cold start
    // converges. It fires rarely (README, "The NMPC solvers and their
    // benchmark"). It is left to the fallback backend when there is one:
    // the primary failed here.
    ColdStart(problem_, posed.initial, &start_);
    SetProblem(posed, false);  // this period's switch was brought forward once already
    SolveAgain(fallback_ ? *fallback_ : *solver_, result);
    ++stats_.cold_retries;
  }
}

// Nearly every problem the primary fails has no solution: Ipopt finds the
// same ones locally infeasible (DESIGN.md "Problems with no plan"). A
// crossing is posed that the agent cannot reach by its knot, or the pair of
// ellipses has just changed (sight lost, the route turned back) under an
// agent too fast to stop in the new current one. Both ellipses of a pair
// are free space, so a later crossing, and the last pair solved, ask less of
// the agent and stay as safe. (The last pair is offered even if its current
// ellipse was grown: it was flown a period ago, and leaving it out gave 7
// collision steps in the Table I sweep.) On failure the problem is `posed`
// again, for the fallback solver.
bool Guide::Relax(const NmpcInput& posed, SolveResult* result) {
  const int n = problem_.steps();
  const int s = problem_.switch_step();
  for (int later = 1; s + later <= n; later *= 2) {
    if (SolveWithSwitch(posed, s + later, result)) return true;
  }
  if (has_solved_ && !SamePair(solved_, posed)) {
    NmpcInput last_pair = posed;
    last_pair.current = solved_.current;
    last_pair.next = solved_.next;
    int last_s = problem_.ChooseSwitchStep(last_pair.next, start_.z.data());
    if (SwitchComplete(last_pair, last_s)) {
      last_pair.current = last_pair.next;
      last_s = n + 1;
    }
    if (SolveWithSwitch(last_pair, last_s, result)) return true;
  }
  problem_.SetInput(posed, s);
  return false;
}

bool Guide::SolveWithSwitch(const NmpcInput& input, int switch_step, SolveResult* result) {
  problem_.SetInput(input, switch_step);
  SolveAgain(*solver_, result);
  return IsUsable(result->status);
}

// An agent outside its current ellipse (it flew a fallback plan across an
// ellipse switch) has no feasible plan: the first stretch of the horizon must
// lie in that ellipse. The ellipse is grown about its centre, for this solve
// only, until it holds the agent and the point where the agent would stop
// braking straight ahead (at levels 0.99 and 0.9: room to brake a little
// short of full); holding the agent alone leaves no plan when it flies
// outward. The knots from the switch step on are held in the next ellipse as
// given, which leads the agent back into the map's free space. An agent
// inside is never grown for: the switch step lets it fly on into the next
// ellipse, and a grown ellipse reaches past the map's free space, where a
// plan in it can fly into walls. For the same reason an agent that a new
// pair of ellipses does not hold (the route stepped back to an ellipse it
// was flying out of), but an ellipse of the last pair solved does, is held
// in that one, with the new current ellipse as the next.
const NmpcInput& Guide::HoldingAgent(const NmpcInput& given) {
  const Eigen::Vector2d agent = given.initial.head<2>();
  const double level = given.current.Level(agent);
  grown_ = false;
  if (level <= 1.0) return given;
  if (has_solved_ && !solved_grown_ && !SamePair(solved_, given) &&
      (solved_.current.Contains(agent) || solved_.next.Contains(agent))) {
    adjusted_ = given;
    adjusted_.current = solved_.current.Contains(agent) ? solved_.current : solved_.next;
    adjusted_.next = given.current;
    ++stats_.held_pairs;
    return adjusted_;
  }
  grown_ = true;
  const double rest = given.current.Level(RestPoint(problem_.params().bounds, given.initial));
  adjusted_ = given;
  adjusted_.current.shape /= std::max(level / kRegrowLevel, rest / kRestLevel);
  ++stats_.regrown;
  return adjusted_;
}

void Guide::PrepareStart(const NmpcInput& input) {
  if (has_plan_ && warm_start_) {
    ShiftIterate(problem_, results_[plan_].iterate, plan_age_s_, input.initial, &start_);
    // Multipliers belong to one ellipse assignment and one viewpoint rule;
    // after a change of either, the shifted ones mislead more than help.
    const NmpcInput& last = problem_.input();
    if (last.human_lost != input.human_lost || last.breaking_deadlock != input.breaking_deadlock ||
        !SamePair(last, input)) {
      start_.has_duals = false;
    }
  } else {
    ColdStart(problem_, input.initial, &start_);
  }
}

// A solve after a failed one reports the time and iterations of both, so
// that the period's figures are what it cost.
void Guide::SolveAgain(NmpcSolver& solver, SolveResult* result) {
  const double before_ms = result->solve_ms;
  const int before_iterations = result->iterations;
  solver.Solve(problem_, start_, result);
  result->solve_ms += before_ms;
  result->iterations += before_iterations;
}

// A usable solve is flown as the new plan; otherwise the previous plan while
// it lasts, and then a brake.
void Guide::ChooseSource(const NmpcInput& given, int slot) {
  if (IsUsable(command_.status)) {
    plan_ = slot;
    has_plan_ = true;
    plan_age_s_ = 0.0;
    command_.source = CommandSource::kPlan;
    return;
  }
  ++stats_.fallbacks;
  const double horizon = problem_.params().horizon_s;
  if (has_plan_ && plan_age_s_ < horizon - problem_.params().step_s()) {
    command_.source = CommandSource::kFallbackPlan;
  } else {
    has_plan_ = false;
    ++stats_.brakes;
    command_.source = CommandSource::kBrake;
    Brake(given.initial);
  }
}

void Guide::Brake(const unicycle::State& w) {
  // Take out speed and turn rate over about half a second, within the bounds.
  constexpr double kBrakeTime = 0.5;
  const UnicycleBounds& b = problem_.params().bounds;
  brake_.setZero();
  if (!w.allFinite()) return;
  brake_[unicycle::kA] = std::clamp(-w[unicycle::kV] / kBrakeTime, -b.a_max, b.a_max);
  brake_[unicycle::kAlpha] =
      std::clamp(-w[unicycle::kOmega] / kBrakeTime, -b.alpha_max, b.alpha_max);
}

unicycle::Control Guide::ControlAt(double t) const {
  if (command_.source == CommandSource::kBrake || !has_plan_) return brake_;
  const SolveResult& plan = results_[plan_];
  const int n = problem_.steps();
  if (!std::isfinite(t)) t = 0.0;  // NaN would pass the clamp and index out of range
  const double pos =
      std::clamp((plan_age_s_ + t) / problem_.params().step_s(), 0.0, static_cast<double>(n));
  const int j = std::min(static_cast<int>(pos), n - 1);
  const double s = pos - j;
  return (1.0 - s) * plan.controls.col(j) + s * plan.controls.col(j + 1);
}

}  // namespace evacsim::guidance
