// The regression set of issue 15: the 19 guided trials of the Table I sweep
// (scenes simple, maze and forest, 40 starts each) in which the paper's guide
// and the person stood for good before the guide learnt to break a deadlock
// (DESIGN.md, "Breaking a deadlock"). Each is run as the sweep runs it, from
// the same sampled start, and must reach the exit with no collision. Most
// get through by a break; some now need none (the guide holds an agent in
// the last pair of ellipses, DESIGN.md "Problems with no plan").
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "engine/batch/start_sampling.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"

namespace evacsim::engine {
namespace {

struct StalledTrial {
  const char* scene;
  int start;
  const char* method;
  double human_x, human_y;  // the start as sampled then, to see that it still is
};

// From the sweep's results.csv of 18 Dec 2026 (rows with stalled = 1).
constexpr StalledTrial kStalled[] = {
    {"simple", 12, "context", 7.089220918369079, 8.723689833723155},
    {"simple", 12, "no-context", 7.089220918369079, 8.723689833723155},
    {"maze", 3, "no-context", 19.661392619846346, 1.6010442665789304},
    {"maze", 9, "no-context", 4.5385909925654, 11.888025605909744},
    {"maze", 26, "context", 14.966010776529748, 13.254950284494207},
    {"maze", 26, "no-context", 14.966010776529748, 13.254950284494207},
    {"maze", 28, "context", 14.65658888023322, 50.65019663264571},
    {"maze", 28, "no-context", 14.65658888023322, 50.65019663264571},
    {"forest", 3, "context", 16.410209404954383, 10.050451142735376},
    {"forest", 7, "context", 4.396625416115067, 8.512274634925232},
    {"forest", 14, "context", 4.654078352074682, 40.32111462343038},
    {"forest", 14, "no-context", 4.654078352074682, 40.32111462343038},
    {"forest", 23, "context", 11.36088727972977, 41.918691099726345},
    {"forest", 26, "context", 1.6660107765297476, 14.454950284494206},
    {"forest", 26, "no-context", 1.6660107765297476, 14.454950284494206},
    {"forest", 27, "context", 2.732902689995296, 42.57080137813111},
    {"forest", 27, "no-context", 2.732902689995296, 42.57080137813111},
    {"forest", 28, "context", 4.2565888802332195, 51.25019663264571},
    {"forest", 28, "no-context", 4.2565888802332195, 51.25019663264571},
};

class DeadlockRegression : public ::testing::TestWithParam<StalledTrial> {};

TEST_P(DeadlockRegression, TheTrialThatStalledReachesTheExit) {
  const StalledTrial& t = GetParam();
  static std::map<std::string, std::pair<Scene, WorldModel>> scenes;
  auto it = scenes.find(t.scene);
  if (it == scenes.end()) {
    Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/" + t.scene + ".yaml");
    WorldModel model = BuildWorldModel(scene);
    it = scenes.emplace(t.scene, std::make_pair(std::move(scene), std::move(model))).first;
  }
  const auto& [scene, model] = it->second;
  const StartPose pose = SampleStart(scene, model, StartSampling{}, t.start);
  ASSERT_NEAR(pose.human.position.x(), t.human_x, 1e-9) << "the start sampler has changed";
  ASSERT_NEAR(pose.human.position.y(), t.human_y, 1e-9) << "the start sampler has changed";
  GuidanceMethod method;
  ASSERT_TRUE(ParseGuidanceMethod(t.method, &method)) << t.method;
  const Scene trial = TrialScene(scene, pose, method, TrialSeed(scene, t.start));
  const TrialSetup setup = MakeTrialSetup(trial, model);
  const TrialResult r = RunSetupTrial(setup);
  EXPECT_TRUE(r.reached) << t.scene << " start " << t.start << " " << t.method << ": tmt "
                         << r.tmt_s << ", stalled " << r.stalled;
  EXPECT_EQ(r.collisions, 0);
  ::testing::Test::RecordProperty("tmt_s", std::to_string(r.tmt_s));
  ::testing::Test::RecordProperty("deadlock_breaks", r.deadlock_breaks);
}

std::string Name(const ::testing::TestParamInfo<StalledTrial>& info) {
  std::string method = info.param.method;
  for (char& c : method) c = c == '-' ? '_' : c;
  return std::string(info.param.scene) + "_" + std::to_string(info.param.start) + "_" + method;
}

INSTANTIATE_TEST_SUITE_P(TableI, DeadlockRegression, ::testing::ValuesIn(kStalled), Name);

}  // namespace
}  // namespace evacsim::engine
