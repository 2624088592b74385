// SolveCase lines: what is written reads back, flags included.
#include "guidance/nmpc/solve_case.h"

#include <gtest/gtest.h>

#include <sstream>

#include "guidance/nmpc/warm_start.h"

namespace evacsim::guidance {
namespace {

TEST(SolveCase, TheInputsFlagsAndNumbersReadBackAsWritten) {
  const NmpcParams params;
  NmpcProblem problem(params);
  NmpcInput in;
  in.initial << 1.0, 2.0, 0.3, 0.5, -0.1;
  in.human = {0.25, 2.0};
  in.goal = {3.0, 2.0};
  in.current.center = {1.0, 2.0};
  in.next.center = {4.0, 2.0};
  in.next.shape *= 0.25;
  for (const bool lost : {false, true}) {
    for (const bool breaking : {false, true}) {
      in.human_lost = lost;
      in.breaking_deadlock = breaking;
      problem.SetInput(in, 7);
      Iterate start;
      start.Resize(problem);
      ColdStart(problem, in.initial, &start);
      std::stringstream text;
      WriteSolveCase(text, "label", problem, start);
      const std::vector<SolveCase> cases = ReadSolveCases(text, params);
      ASSERT_EQ(cases.size(), 1u);
      const SolveCase& c = cases[0];
      EXPECT_EQ(c.label, "label");
      EXPECT_EQ(c.switch_step, 7);
      EXPECT_EQ(c.input.human_lost, lost);
      EXPECT_EQ(c.input.breaking_deadlock, breaking);
      EXPECT_EQ(c.input.initial, in.initial);
      EXPECT_EQ(c.input.next.shape, in.next.shape);
      EXPECT_EQ(c.start.z, start.z);
    }
  }
}

}  // namespace
}  // namespace evacsim::guidance
