// Repeated sweeps (the paper's Table II and L-corridor): the scene's own
// start jittered per repeat, the cells' numbering and seeds, run folders,
// resuming from finished rows, and the key files of a key-file person.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/batch/run_folder.h"
#include "engine/batch/start_sampling.h"
#include "engine/batch/sweep.h"
#include "engine/scene/trial_builder.h"
#include "tests/engine/batch/sweep_rows.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using ::testing::HasSubstr;
using testing::ReadText;
using testing::TempDir;

double AngleDiff(double a, double b) {
  return std::remainder(a - b, 2.0 * M_PI);
}

SweepOptions RepeatOptions(int repeat, int jobs = 1) {
  SweepOptions o;
  o.methods = {GuidanceMethod::kContext, GuidanceMethod::kNoContext};
  o.repeat = repeat;
  o.jobs = jobs;
  return o;
}

TEST(JitterStart, MovesTheScenesStartByLittleKeepsThePairAndIsDeterministic) {
  const Scene scene = Tiny();
  const WorldModel model = BuildWorldModel(scene);
  const StartJitter jitter;
  const Eigen::Vector2d gap = scene.uav_start.position - scene.human_start.position;
  std::set<std::pair<double, double>> distinct;
  for (int k = 0; k < 20; ++k) {
    SCOPED_TRACE("repeat " + std::to_string(k));
    const StartPose p = JitterStart(scene, model, k);
    EXPECT_LE((p.human.position - scene.human_start.position).norm(), jitter.radius_m + 1e-12);
    const double turn = AngleDiff(p.human.yaw, scene.human_start.yaw);
    EXPECT_LE(std::abs(turn), jitter.yaw_deg * M_PI / 180.0 + 1e-12);
    // The UAV keeps its place relative to the person, turned with them.
    EXPECT_NEAR((p.uav.position - p.human.position).norm(), gap.norm(), 1e-12);
    EXPECT_NEAR(AngleDiff(p.uav.yaw, p.human.yaw), 0.0, 1e-12);
    EXPECT_NEAR(std::atan2((p.uav.position - p.human.position).y(),
                           (p.uav.position - p.human.position).x()),
                turn, 1e-12);
    EXPECT_FALSE(model.world->UavCollides(p.human.position));
    ExpectSamePose(JitterStart(scene, model, k).human, p.human);  // the same again
    distinct.insert({p.human.position.x(), p.human.position.y()});
  }
  EXPECT_EQ(distinct.size(), 20u);
  // Another scene seed, other jitter.
  EXPECT_NE(JitterStart(Tiny(4), model, 0).human.position.x(),
            JitterStart(scene, model, 0).human.position.x());
}

TEST(JitterStart, FailsNamingTheSceneWhenTheStartCannotBeMoved) {
  Scene scene = Tiny();
  scene.human_start.position = {5.8, 0.0};  // at the ellipse's east end, the UAV beyond it
  scene.uav_start.position = {7.3, 0.0};
  try {
    JitterStart(scene, BuildWorldModel(scene), 0);
    FAIL() << "placed";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiny.yaml: repeat 0: no start within 0.5"));
  }
}

TEST(CellScene, SetsTheLevelAndARepeatsSeed) {
  const Scene scene = Tiny();
  const Scene level = CellScene(scene, Messiness::kHigh, 2);
  EXPECT_EQ(level.messiness, Messiness::kHigh);
  EXPECT_EQ(level.sim.seed, TrialSeed(scene, 2));
  EXPECT_EQ(CellScene(scene, Messiness::kMedium, -1).sim.seed, scene.sim.seed);
}

TEST(RunSweep, RepeatsNumberCellsStartsThenMethodsFromTheScenesOwnStart) {
  const Scene scene = Tiny();
  const std::vector<TrialRow> rows = RunSweep({scene}, RepeatOptions(3));
  ASSERT_EQ(rows.size(), 6u);
  const WorldModel model = BuildWorldModel(scene);
  for (int t = 0; t < 6; ++t) {
    SCOPED_TRACE("trial " + std::to_string(t));
    const TrialRow& r = rows[t];
    EXPECT_EQ(r.trial, t);
    EXPECT_EQ(r.start, t / 2);
    EXPECT_EQ(r.method, t % 2 ? GuidanceMethod::kNoContext : GuidanceMethod::kContext);
    EXPECT_EQ(r.messiness, Messiness::kZero);
    EXPECT_EQ(r.seed, TrialSeed(scene, r.start));
    // The start is the repeat's jitter, drawn with the repeat's seed.
    ExpectSamePose(r.pose.human,
                   JitterStart(CellScene(scene, r.messiness, r.start), model, r.start).human);
    EXPECT_TRUE(r.summary.reached);
  }
  ExpectSamePose(rows[0].pose.human, rows[1].pose.human);  // the methods share a start
  EXPECT_NE(rows[0].pose.human.position.x(), rows[2].pose.human.position.x());
  // Two workers, the same rows.
  ExpectSameRows(RunSweep({scene}, RepeatOptions(3, 2)), rows, /*timing=*/false);
}

TEST(RunSweep, RunFoldersHoldEachTrialsTrajectoryAndSummary) {
  TempDir dir;
  SweepOptions o = RepeatOptions(2);
  o.runs_dir = dir / "runs";
  const std::vector<TrialRow> rows = RunSweep({Tiny()}, o);
  for (const TrialRow& r : rows) {
    const std::filesystem::path run = o.runs_dir / RunFolder(r);
    SCOPED_TRACE(run.string());
    const std::string csv = ReadText(run / "trajectory.csv");
    EXPECT_THAT(csv, ::testing::StartsWith("t,human_x,human_y,"));
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    EXPECT_NEAR(std::stod(last), r.summary.tmt_s, 1e-9);  // ends at the trial's TMT
    const nlohmann::json summary = nlohmann::json::parse(ReadText(run / "summary.json"));
    EXPECT_EQ(summary["trial"], r.trial);
    EXPECT_EQ(summary["method"], ToString(r.method));
    EXPECT_EQ(summary["seed"], r.seed);
    EXPECT_EQ(summary["tmt_s"], r.summary.tmt_s);
  }
  EXPECT_TRUE(std::filesystem::is_directory(o.runs_dir / "context" / "tiny-zero-1"));
  EXPECT_TRUE(std::filesystem::is_directory(o.runs_dir / "no-context" / "tiny-zero-0"));
  // Only whole folders: nothing built aside is left.
  for (const auto& e : std::filesystem::recursive_directory_iterator(o.runs_dir)) {
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  }
}

TEST(CommitRunFolders, KeepsOnlyTheRowsFoldersAndReplacesTheRunsBefore) {
  TempDir dir;
  SweepOptions o = RepeatOptions(1);
  o.runs_dir = dir / kPartialRunsFolder;
  const std::vector<TrialRow> rows = RunSweep({Tiny()}, o);
  // A folder of a sweep before, one half-built, and a runs/ before.
  std::filesystem::create_directories(o.runs_dir / "context" / "tiny-zero-7");
  std::filesystem::create_directories(o.runs_dir / "context" / ".tiny-zero-0.99.new");
  std::filesystem::create_directories(o.runs_dir / "hand-off" / "tiny-zero-0");
  std::filesystem::create_directories(dir / kRunsFolder / "old");
  CommitRunFolders(dir.path(), rows);
  EXPECT_EQ(testing::ListDir(dir.path()), (std::vector<std::string>{"runs"}));
  EXPECT_EQ(testing::ListDir(dir / "runs"), (std::vector<std::string>{"context", "no-context"}));
  EXPECT_EQ(testing::ListDir(dir / "runs" / "context"), (std::vector<std::string>{"tiny-zero-0"}));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "context" / "tiny-zero-0" / "summary.json"));
}

TEST(RunSweep, FinishedRowsAreKeptAndOnlyTheOthersRun) {
  const Scene scene = Tiny();
  const std::vector<TrialRow> all = RunSweep({scene}, RepeatOptions(2));
  SweepOptions o = RepeatOptions(2, 2);
  o.finished = {all[2], all[0]};
  o.finished[0].summary.tmt_s = 999.0;  // kept as it is: not run again
  std::vector<int> ran;
  const std::vector<TrialRow> rows = RunSweep({scene}, o, [&](const TrialRow& r, int, int total) {
    EXPECT_EQ(total, 2);
    ran.push_back(r.trial);
  });
  std::sort(ran.begin(), ran.end());
  EXPECT_EQ(ran, (std::vector<int>{1, 3}));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].summary.tmt_s, 999.0);
  std::vector<TrialRow> expected = all;
  expected[2].summary.tmt_s = 999.0;
  ExpectSameRows(rows, expected, /*timing=*/false);
}

TEST(RunSweep, AFinishedRowOfAnotherSweepIsRefusedNamingBoth) {
  const Scene scene = Tiny();
  SweepOptions o = RepeatOptions(2);
  TrialRow row;
  row.trial = 1;
  row.scene = scene.file;
  row.method = GuidanceMethod::kNoContext;
  row.start = 0;
  row.seed = 12345;  // not the start's seed
  o.finished = {row};
  o.finished_source = "out/results.partial.csv";
  try {
    RunSweep({scene}, o);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("out/results.partial.csv: trial 1 (tiny.yaml zero start 0 no-context seed "
                  "12345) is not this sweep's (here it is tiny.yaml zero start 0 "
                  "no-context seed " +
                  std::to_string(TrialSeed(scene, 0)) + ")"));
  }
  // The same identity with another start pose (other starts drawn): refused.
  const std::vector<TrialRow> all = RunSweep({scene}, RepeatOptions(2));
  row = all[1];
  row.pose.human.position.x() += 1e-9;
  o.finished = {row};
  try {
    RunSweep({scene}, o);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("here its start poses or solver differ"));
  }
  row = all[1];
  row.trial = 9;  // beyond the sweep's 4
  o.finished = {row};
  EXPECT_THROW(RunSweep({scene}, o), std::runtime_error);
  // Too many trials, before any is set up.
  SweepOptions huge = RepeatOptions(600000);
  EXPECT_THROW(RunSweep({scene}, huge), std::invalid_argument);
}

TEST(RunSweep, AKeyFilePersonReplaysEachTrialsKeyFileAndAMissingOneFailsFirst) {
  TempDir dir;
  Scene scene = Tiny();
  scene.human.model = HumanModel::kKeys;
  SweepOptions o = RepeatOptions(1);
  o.keys_dir = dir / "keys";
  std::filesystem::create_directories(o.keys_dir / "context");
  testing::WriteText(o.keys_dir / "context" / "tiny-zero-0.keys", "0.0 press forward\n");
  try {
    RunSweep({scene}, o);
    FAIL() << "ran without the no-context key file";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("keys/no-context/tiny-zero-0.keys: no key file for trial 1 "
                                    "(tiny.yaml zero start 0 no-context seed"));
  }
  // Standing still in one, walking in the other: different trials.
  std::filesystem::create_directories(o.keys_dir / "no-context");
  testing::WriteText(o.keys_dir / "no-context" / "tiny-zero-0.keys", "# stands still\n");
  const std::vector<TrialRow> rows = RunSweep({scene}, o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].summary.reached);
  EXPECT_FALSE(rows[1].summary.reached);
  // A malformed key file is refused before any trial, naming its line.
  testing::WriteText(o.keys_dir / "no-context" / "tiny-zero-0.keys", "0.0 press jump\n");
  try {
    RunSweep({scene}, o);
    FAIL() << "ran with a bad key file";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiny-zero-0.keys:1:"));
  }
}

}  // namespace
}  // namespace evacsim::engine
