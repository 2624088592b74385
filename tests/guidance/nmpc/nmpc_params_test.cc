// Rejection of bad parameters, ellipses and inputs with messages that name
// the culprit; the status names.
#include "guidance/nmpc/nmpc_params.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "guidance/mapping/ellipse.h"
#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/solve_result.h"

namespace evacsim::guidance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the std::invalid_argument that `f` throws, or a note that
// it did not throw one.
std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    return "<threw something other than std::invalid_argument>";
  }
  return "<did not throw>";
}

std::string ParamsMessage(const std::function<void(NmpcParams&)>& edit) {
  NmpcParams p;
  edit(p);
  return ThrownMessage([&] { p.Validate(); });
}

#define EXPECT_MESSAGE_HAS(message, word)            \
  EXPECT_NE((message).find(word), std::string::npos) \
      << "message \"" << (message) << "\" does not name " << (word)

TEST(NmpcParamsTest, DefaultsAreValidAndMatchThePaper) {
  NmpcParams p;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_EQ(p.steps, 40);
  EXPECT_DOUBLE_EQ(p.horizon_s, 5.0);
  EXPECT_DOUBLE_EQ(p.beta, 4.0);
  EXPECT_DOUBLE_EQ(p.c, 4.0);
  EXPECT_DOUBLE_EQ(p.gamma, 0.95);
  EXPECT_DOUBLE_EQ(p.step_s(), 0.125);
}

TEST(NmpcParamsTest, RejectsTooFewSteps) {
  for (int steps : {1, 0, -3}) {
    const std::string m = ParamsMessage([&](NmpcParams& p) { p.steps = steps; });
    EXPECT_MESSAGE_HAS(m, "steps");
  }
  EXPECT_EQ(ParamsMessage([](NmpcParams& p) { p.steps = 2; }), "<did not throw>");
}

TEST(NmpcParamsTest, RejectsANonPositiveOrNonFiniteHorizon) {
  for (double v : {0.0, -1.0, kNaN, kInf}) {
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.horizon_s = v; }), "horizon_s");
  }
}

TEST(NmpcParamsTest, RejectsNegativeOrNaNWeights) {
  for (double v : {-0.1, kNaN, kInf}) {
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.beta = v; }), "beta");
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.control_weight = v; }),
                       "control_weight");
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.viewpoint_distance = v; }),
                       "viewpoint_distance");
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.c = v; }), "parameter c ");
  }
  // Zero weights are allowed.
  EXPECT_EQ(ParamsMessage([](NmpcParams& p) { p.control_weight = 0.0; }), "<did not throw>");
}

TEST(NmpcParamsTest, RejectsGammaOutsideTheUnitInterval) {
  for (double v : {-0.01, 1.01, kNaN}) {
    EXPECT_MESSAGE_HAS(ParamsMessage([&](NmpcParams& p) { p.gamma = v; }), "gamma");
  }
}

TEST(NmpcParamsTest, RejectsBadBounds) {
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.v_max = p.bounds.v_min; }),
                     "v_max");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) {
                       p.bounds.v_min = 1.0;
                       p.bounds.v_max = 0.5;
                     }),
                     "v_min");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.v_min = kNaN; }), "v_min");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.v_max = kNaN; }), "v_max");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.omega_max = 0.0; }), "omega_max");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.a_max = -1.0; }), "a_max");
  EXPECT_MESSAGE_HAS(ParamsMessage([](NmpcParams& p) { p.bounds.alpha_max = kNaN; }), "alpha_max");
}

TEST(NmpcParamsTest, NmpcProblemConstructorRejectsBadParameters) {
  NmpcParams p;
  p.control_weight = -1.0;
  EXPECT_MESSAGE_HAS(ThrownMessage([&] { NmpcProblem problem(p); }), "control_weight");
  p = {};
  p.steps = 1;
  EXPECT_MESSAGE_HAS(ThrownMessage([&] { NmpcProblem problem(p); }), "steps");
}

// --- Ellipses -----------------------------------------------------------------------

TEST(EllipseTest, LevelAndContains) {
  Ellipse e;
  e.center = {1.0, 2.0};
  e.shape << 0.25, 0.0, 0.0, 1.0;  // semi-axes 2 (x) and 1 (y)
  EXPECT_DOUBLE_EQ(e.Level({3.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(e.Level({1.0, 2.5}), 0.25);
  EXPECT_TRUE(e.Contains({3.0, 2.0}));
  EXPECT_FALSE(e.Contains({3.01, 2.0}));
  EXPECT_TRUE(e.Contains({3.01, 2.0}, 0.02));
  EXPECT_NO_THROW(ValidateEllipse(e, "map ellipse 3"));
}

TEST(EllipseTest, ValidateRejectsBadShapesNamingTheEllipse) {
  Ellipse asym;
  asym.shape << 1.0, 0.2, 0.1, 1.0;
  std::string m = ThrownMessage([&] { ValidateEllipse(asym, "route ellipse 7"); });
  EXPECT_MESSAGE_HAS(m, "route ellipse 7");
  EXPECT_MESSAGE_HAS(m, "symmetric");

  Ellipse indefinite;
  indefinite.shape << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  m = ThrownMessage([&] { ValidateEllipse(indefinite, "route ellipse 8"); });
  EXPECT_MESSAGE_HAS(m, "route ellipse 8");
  EXPECT_MESSAGE_HAS(m, "positive definite");

  Ellipse negative;
  negative.shape << -1.0, 0.0, 0.0, -1.0;  // det > 0 but not positive definite
  m = ThrownMessage([&] { ValidateEllipse(negative, "e9"); });
  EXPECT_MESSAGE_HAS(m, "e9");
  EXPECT_MESSAGE_HAS(m, "positive definite");

  Ellipse singular;
  singular.shape << 1.0, 0.0, 0.0, 0.0;
  EXPECT_MESSAGE_HAS(ThrownMessage([&] { ValidateEllipse(singular, "e10"); }), "e10");

  Ellipse nan_shape;
  nan_shape.shape(1, 1) = kNaN;
  m = ThrownMessage([&] { ValidateEllipse(nan_shape, "e11"); });
  EXPECT_MESSAGE_HAS(m, "e11");
  EXPECT_MESSAGE_HAS(m, "finite");

  Ellipse nan_center;
  nan_center.center.x() = kNaN;
  m = ThrownMessage([&] { ValidateEllipse(nan_center, "e12"); });
  EXPECT_MESSAGE_HAS(m, "e12");
  EXPECT_MESSAGE_HAS(m, "center");
}

// --- Inputs -------------------------------------------------------------------------

NmpcInput GoodInput() {
  NmpcInput in;
  in.initial << 1.0, 0.0, 0.0, 0.5, 0.0;
  in.human = {0.0, 0.0};
  in.goal = {3.0, 0.0};
  in.current.shape = Eigen::Matrix2d::Identity() * 0.04;
  in.next = in.current;
  in.next.center = {4.0, 0.0};
  in.context_sum = 0.1;
  return in;
}

TEST(CheckInputTest, GoodInputPasses) {
  EXPECT_EQ(CheckInput(GoodInput()), "");
}

TEST(CheckInputTest, NamesTheBadField) {
  NmpcInput in = GoodInput();
  in.initial[unicycle::kTheta] = kNaN;
  EXPECT_MESSAGE_HAS(CheckInput(in), "initial");

  in = GoodInput();
  in.human_yaw = kInf;
  EXPECT_MESSAGE_HAS(CheckInput(in), "human");

  in = GoodInput();
  in.goal.y() = kNaN;
  EXPECT_MESSAGE_HAS(CheckInput(in), "goal");

  in = GoodInput();
  in.context_sum = -0.1;
  EXPECT_MESSAGE_HAS(CheckInput(in), "context_sum");
  in.context_sum = kNaN;
  EXPECT_MESSAGE_HAS(CheckInput(in), "context_sum");

  in = GoodInput();
  in.current.shape(0, 0) = -1.0;
  std::string m = CheckInput(in);
  EXPECT_MESSAGE_HAS(m, "current");
  EXPECT_MESSAGE_HAS(m, "positive definite");

  in = GoodInput();
  in.next.shape(0, 1) = 0.5;  // not symmetric
  m = CheckInput(in);
  EXPECT_MESSAGE_HAS(m, "next");
  EXPECT_MESSAGE_HAS(m, "symmetric");

  in = GoodInput();
  in.next.center.x() = kNaN;
  EXPECT_MESSAGE_HAS(CheckInput(in), "next");
}

// --- Status names --------------------------------------------------------------------

TEST(SolveStatusTest, EveryStatusHasADistinctName) {
  const SolveStatus all[] = {SolveStatus::kSuccess,       SolveStatus::kAcceptable,
                             SolveStatus::kMaxIterations, SolveStatus::kTimeLimit,
                             SolveStatus::kInfeasible,    SolveStatus::kNumericalFailure,
                             SolveStatus::kInvalidInput,  SolveStatus::kSolverError};
  std::set<std::string> names;
  for (SolveStatus s : all) {
    const char* name = ToString(s);
    ASSERT_NE(name, nullptr);
    EXPECT_GT(std::string(name).size(), 0u);
    EXPECT_NE(std::string(name), "unknown");
    EXPECT_TRUE(names.insert(name).second) << "duplicate name " << name;
  }
  EXPECT_EQ(names.size(), 8u);
}

TEST(SolveStatusTest, OnlySuccessAndAcceptableAreUsable) {
  EXPECT_TRUE(IsUsable(SolveStatus::kSuccess));
  EXPECT_TRUE(IsUsable(SolveStatus::kAcceptable));
  for (SolveStatus s :
       {SolveStatus::kMaxIterations, SolveStatus::kTimeLimit, SolveStatus::kInfeasible,
        SolveStatus::kNumericalFailure, SolveStatus::kInvalidInput, SolveStatus::kSolverError}) {
    EXPECT_FALSE(IsUsable(s)) << ToString(s);
  }
}

}  // namespace
}  // namespace evacsim::guidance
