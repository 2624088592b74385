// The solvers of a simulated trial, a trial whose primary solver fails and
// falls back on Ipopt, and the solver fallbacks in the trial's summary.
#include "engine/sim/evaluation.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/trial.h"
#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::engine {
namespace {

// A 12 x 6 m ellipse with the exit 5 m ahead of the person: a few seconds of
// simulated walking.
const char kShortYaml[] =
    "world: {ellipses: [{center: [0, 0], axes: [6, 3]}]}\n"
    "goal: [3, 0]\n"
    "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n"
    "sim: {max_time: 30, seed: 3}\n";

// Solves nothing: every call fails, as a backend that cannot solve at all.
class BrokenSolver : public guidance::NmpcSolver {
 public:
  const char* name() const override { return "broken"; }
  void Solve(const guidance::NmpcProblem&, const guidance::Iterate&,
             guidance::SolveResult* result) override {
    result->status = guidance::SolveStatus::kNumericalFailure;
    result->iterations = 0;
    result->solve_ms = 0.0;
  }
};

TEST(Evaluation, SimulationSolversAreIpoptAloneOrStructuredOverIpopt) {
  const GuideSolvers ipopt = MakeSimulationSolver(SolverKind::kIpopt);
  ASSERT_NE(ipopt.primary, nullptr);
  EXPECT_STREQ(ipopt.primary->name(), "ipopt");
  EXPECT_EQ(ipopt.fallback, nullptr);
  const GuideSolvers structured = MakeSimulationSolver(SolverKind::kStructured);
  ASSERT_NE(structured.primary, nullptr);
  ASSERT_NE(structured.fallback, nullptr);
  EXPECT_STREQ(structured.primary->name(), "structured");
  EXPECT_STREQ(structured.fallback->name(), "ipopt");
}

TEST(Evaluation, AFailingPrimaryFallsBackOnIpoptAndIsCounted) {
  const Scene scene = ParseScene(kShortYaml, "short.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  const TrialResult result =
      RunTrial(*setup.world, setup.route, setup.config,
               GuideSolvers(std::make_unique<BrokenSolver>(),
                            MakeSimulationSolver(SolverKind::kIpopt).primary));
  EXPECT_TRUE(result.reached);
  ASSERT_GT(result.guide.solves, 0);
  // Every solve went to the fallback, which flew every period.
  EXPECT_EQ(result.guide.solver_fallbacks, result.guide.solves);
  EXPECT_EQ(result.guide.fallbacks, 0);
  const TrialSummary summary = Summarize(setup, result);
  EXPECT_EQ(summary.solver_fallbacks, result.guide.solves);
  const nlohmann::ordered_json json = ToJson(summary);
  EXPECT_EQ(json.at("solver_fallbacks"), result.guide.solves);
  EXPECT_EQ(json.at("fallbacks"), 0);
}

TEST(Evaluation, IpoptAloneHasNoSolverFallbacks) {
  const Scene scene =
      ParseScene(kShortYaml + std::string("guidance: {solver: ipopt}\n"), "short.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  ASSERT_EQ(setup.config.solver, SolverKind::kIpopt);
  const TrialResult result = RunSetupTrial(setup);
  EXPECT_TRUE(result.reached);
  EXPECT_EQ(result.guide.solver_fallbacks, 0);
  EXPECT_EQ(ToJson(Summarize(setup, result)).at("solver_fallbacks"), 0);
}

TEST(Evaluation, TheScenesStructuredSolverGuidesTheTrialDeterministically) {
  Scene scene =
      ParseScene(kShortYaml + std::string("guidance: {solver: structured}\n"), "short.yaml");
  ASSERT_EQ(scene.guidance.solver, SolverKind::kStructured);
  const TrialSetup setup = MakeTrialSetup(scene);
  ASSERT_EQ(setup.config.solver, SolverKind::kStructured);
  const TrialResult a = RunSetupTrial(setup);
  EXPECT_TRUE(a.reached) << "tmt " << a.tmt_s;
  EXPECT_EQ(a.collisions, 0);
  EXPECT_GT(a.attention_rate, 0.5);
  EXPECT_LE(a.guide.solver_fallbacks, a.guide.solves);
  RecordProperty("solver_fallbacks", a.guide.solver_fallbacks);
  // No wall-clock limit: the same trial again is the same, step by step.
  const TrialResult b = RunSetupTrial(setup);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    ASSERT_EQ(a.steps[i].uav, b.steps[i].uav) << "step " << i;
    ASSERT_EQ(a.steps[i].status, b.steps[i].status) << "step " << i;
  }
  EXPECT_EQ(a.guide.solver_fallbacks, b.guide.solver_fallbacks);
}

}  // namespace
}  // namespace evacsim::engine
