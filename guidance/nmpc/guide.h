// The receding-horizon guide: solves the NMPC once per control period,
// warm-started from its previous plan, and never fails to give a command.
#pragma once

#include <memory>

#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/nmpc/solve_result.h"

namespace evacsim::guidance {

enum class CommandSource {
  kPlan,          // this period's solve succeeded
  kFallbackPlan,  // it failed; the previous plan, moved on in time
  kBrake,         // it failed and no plan is left: slow to a hover
};
const char* ToString(CommandSource source);

struct GuideCommand {
  SolveStatus status = SolveStatus::kSolverError;  // of this period's solve
  CommandSource source = CommandSource::kBrake;
  unicycle::Control control = unicycle::Control::Zero();  // at the start of the period
};

struct GuideStats {
  int steps = 0;
  int solves = 0;        // periods solved (an invalid input is not solved)
  int cold_retries = 0;  // failed warm solves retried from a cold start
  // Failed solves of the primary solver solved again by the fallback solver
  // (not to be confused with `fallbacks`, which counts plans not flown).
  int solver_fallbacks = 0;
  int fallbacks = 0;  // periods not flown on a fresh plan (kFallbackPlan + kBrake)
  int brakes = 0;
  int invalid_inputs = 0;
  int regrown = 0;  // solves with the current ellipse grown to hold the agent and its stop (Step)
  int held_pairs = 0;  // solves held in an ellipse of the last pair solved (HoldingAgent)
  // Failed solves of the primary solver that it solved on the problem
  // relaxed (Relax): a later crossing, or the last solved pair of ellipses.
  int relaxed = 0;
  // Failed solves of a deadlock break's crossing brought forward, after
  // which the plan in hand is flown on (Recover).
  int forward_out_of_reach = 0;
};

class Guide {
 public:
  // Throws std::invalid_argument on bad parameters. `fallback`, if given,
  // solves again whatever `solver` fails to solve, from the same start: a
  // second backend as a safety net for the first.
  Guide(const NmpcParams& params, std::unique_ptr<NmpcSolver> solver,
        std::unique_ptr<NmpcSolver> fallback = nullptr);

  // One control period. `since_last_s` is the time since the previous Step,
  // by which the previous plan is moved on. Never throws; does not allocate
  // in this code (the solver backend may).
  const GuideCommand& Step(const NmpcInput& input, double since_last_s);
  // The command's control t seconds into the period: the plan's first-order
  // hold, or the braking control.
  unicycle::Control ControlAt(double t) const;

  // Off: every solve starts cold (for benchmarks and comparisons).
  void set_warm_start(bool on) { warm_start_ = on; }
  void Reset();

  const NmpcProblem& problem() const { return problem_; }
  const NmpcSolver& solver() const { return *solver_; }
  const NmpcSolver* fallback_solver() const { return fallback_.get(); }
  const SolveResult& last_solve() const { return results_[last_]; }
  // The start of the last solve (the cold one after a cold retry), with
  // problem().input() and problem().switch_step() the whole of what the
  // solver was given: enough to solve it again (benchmarks).
  const Iterate& last_start() const { return start_; }
  // The plan being flown, if any (valid until the next Step).
  const SolveResult* plan() const { return has_plan_ ? &results_[plan_] : nullptr; }
  const GuideStats& stats() const { return stats_; }

 private:
  // The steps of Step: the solve of a valid input into results_[slot], and
  // the command's source.
  SolveStatus Solve(const NmpcInput& given, int slot);
  // `given`, or adjusted_ with the current ellipse grown to hold the agent,
  // or with the last pair solved.
  const NmpcInput& HoldingAgent(const NmpcInput& given);
  void PrepareStart(const NmpcInput& input);  // start_, warm from the plan or cold
  void SolveAgain(NmpcSolver& solver, SolveResult* result);
  void Recover(const NmpcInput& posed, SolveResult* result);
  // After the primary failed on `posed`: the primary again on problems that
  // ask less of the agent; true if one is solved.
  bool Relax(const NmpcInput& posed, SolveResult* result);
  bool SolveWithSwitch(const NmpcInput& input, int switch_step, SolveResult* result);
  void ChooseSource(const NmpcInput& given, int slot);
  void Brake(const unicycle::State& state);
  // Sets the problem for `input` and start_ (the switch step and, at the
  // end of a switch, the next ellipse for both); returns the input posed.
  // bring_forward: a deadlock break may bring the switch forward (SwitchStep).
  const NmpcInput& SetProblem(const NmpcInput& input, bool bring_forward = true);
  // brought_forward, if given: whether it was.
  int SwitchStep(const NmpcInput& input, bool bring_forward, bool* brought_forward = nullptr) const;

  // Levels in a grown ellipse (HoldingAgent): of the agent, and of where it
  // would stop braking straight ahead.
  static constexpr double kRegrowLevel = 0.99;
  static constexpr double kRestLevel = 0.9;
  NmpcProblem problem_;
  NmpcInput adjusted_, switched_;  // inputs as posed (see HoldingAgent and SetProblem)
  NmpcInput solved_;               // the input of the last usable solve (HoldingAgent, Relax)
  bool has_solved_ = false;
  bool grown_ = false, solved_grown_ = false;  // the input was grown (HoldingAgent), and solved_'s
  bool brought_forward_ = false;               // the switch step of the problem set (SetProblem)
  std::unique_ptr<NmpcSolver> solver_;
  std::unique_ptr<NmpcSolver> fallback_;  // may be null
  SolveResult results_[2];                // the plan flown and the one being solved
  int plan_ = 0, last_ = 0;
  bool has_plan_ = false;
  double plan_age_s_ = 0.0;  // time since the plan's knot 0
  Iterate start_;
  bool warm_start_ = true;
  GuideCommand command_;
  unicycle::Control brake_ = unicycle::Control::Zero();
  GuideStats stats_;
};

}  // namespace evacsim::guidance
