// The Table I sweep: seeded starts, trial seeds and scenes, the sweep over
// processes and shards, results.csv both ways, and the summary and table on
// hand-made rows.
#include "engine/batch/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/batch/results_csv.h"
#include "engine/batch/sweep_summary.h"
#include "engine/common/csv_cells.h"
#include "engine/common/statistics.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "tests/engine/batch/sweep_rows.h"
#include "tests/figures.h"

namespace evacsim::engine {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::RecordFigure;
using ::testing::StartsWith;

const Scene& OpenArea() {
  static const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  return scene;
}
const WorldModel& OpenAreaModel() {
  static const WorldModel model = BuildWorldModel(OpenArea());
  return model;
}

StartSampling Sampling(int count, double min_exit_distance_m) {
  StartSampling s;
  s.count = count;
  s.min_exit_distance_m = min_exit_distance_m;
  return s;
}

SweepOptions TinyOptions(int jobs, int shard = 0, int shards = 1) {
  SweepOptions o;
  o.sampling = Sampling(2, 5.0);
  o.jobs = jobs;
  o.shard = shard;
  o.shards = shards;
  return o;
}

// ------------------------------------------------------------------ starts

TEST(SampleStart, IsDeterministicAndTheSameWhateverOtherStartsAreSampled) {
  const StartSampling sampling = Sampling(6, 25.0);
  std::vector<StartPose> in_order;
  for (int k = 0; k < 6; ++k)
    in_order.push_back(SampleStart(OpenArea(), OpenAreaModel(), sampling, k));
  // Backwards, alone, and with another count: the same poses.
  for (int k = 5; k >= 0; --k) {
    SCOPED_TRACE("start " + std::to_string(k));
    const StartPose again = SampleStart(OpenArea(), OpenAreaModel(), sampling, k);
    ExpectSamePose(again.human, in_order[k].human);
    ExpectSamePose(again.uav, in_order[k].uav);
  }
  const StartPose alone = SampleStart(OpenArea(), OpenAreaModel(), Sampling(40, 25.0), 4);
  ExpectSamePose(alone.human, in_order[4].human);
  // The model is rebuilt from the same scene: still the same.
  const WorldModel rebuilt = BuildWorldModel(OpenArea());
  ExpectSamePose(SampleStart(OpenArea(), rebuilt, sampling, 2).human, in_order[2].human);
  // Different starts differ, and another scene seed gives other starts.
  std::set<std::pair<double, double>> distinct;
  for (const StartPose& p : in_order) distinct.insert({p.human.position.x(), p.human.position.y()});
  EXPECT_EQ(distinct.size(), 6u);
  Scene reseeded = OpenArea();
  reseeded.sim.seed += 1;
  const StartPose other = SampleStart(reseeded, OpenAreaModel(), sampling, 0);
  EXPECT_NE(other.human.position, in_order[0].human.position);
}

// The largest distance from open_area's exit of a free cell centre.
double FarthestFromTheOpenAreaExit() {
  const WorldModel& model = OpenAreaModel();
  double farthest = 0.0;
  for (int y = 0; y < model.grid->height; ++y) {
    for (int x = 0; x < model.grid->width; ++x) {
      const Eigen::Vector2d c = model.grid->CellCenter(x, y);
      if (model.grid->Free(x, y)) farthest = std::max(farthest, (c - OpenArea().goal).norm());
    }
  }
  return farthest;
}

// The checks of one start: both free, in sight, the gap apart, the person
// facing the UAV and far enough from the exit, the exit in reach.
void ExpectValidStart(const Scene& scene, const WorldModel& model, const StartPose& p, double gap_m,
                      double min_exit_distance_m) {
  const Eigen::Vector2d h = p.human.position, u = p.uav.position;
  EXPECT_FALSE(model.world->UavCollides(h));
  EXPECT_FALSE(model.world->UavCollides(u));
  EXPECT_TRUE(model.world->IsFree(h));
  EXPECT_TRUE(model.world->LineOfSight(h, u));
  EXPECT_NEAR((u - h).norm(), gap_m, 1e-12);
  EXPECT_GE((h - scene.goal).norm(), min_exit_distance_m) << "person at " << h.transpose();
  // The person faces the UAV; the UAV faces the same way (away from them).
  const Eigen::Vector2d facing(std::cos(p.human.yaw), std::sin(p.human.yaw));
  EXPECT_NEAR(facing.dot((u - h).normalized()), 1.0, 1e-12);
  EXPECT_EQ(p.uav.yaw, p.human.yaw);
  EXPECT_LE(std::abs(p.human.yaw), M_PI);
  EXPECT_NO_THROW(MakeTrialSetup(TrialScene(scene, p, GuidanceMethod::kContext, 1), model));
}

TEST(SampleStart, PosesAreFreeInSightApartByTheGapAndFarFromTheExit) {
  // open_area's far west end is 34.4 m from its exit (33, 16): starts 30 m
  // or more away are in a crescent there.
  const double farthest = FarthestFromTheOpenAreaExit();
  EXPECT_GT(farthest, 34.0);
  EXPECT_LT(farthest, 35.0);
  for (const double min_distance : {30.0, 33.0}) {
    const StartSampling sampling = Sampling(10, min_distance);
    for (int k = 0; k < sampling.count; ++k) {
      SCOPED_TRACE("min distance " + std::to_string(min_distance) + ", start " + std::to_string(k));
      ExpectValidStart(OpenArea(), OpenAreaModel(),
                       SampleStart(OpenArea(), OpenAreaModel(), sampling, k), 1.5, min_distance);
    }
  }
  // Another gap.
  StartSampling wide = Sampling(3, 20.0);
  wide.gap_m = 3.0;
  for (int k = 0; k < wide.count; ++k) {
    ExpectValidStart(OpenArea(), OpenAreaModel(), SampleStart(OpenArea(), OpenAreaModel(), wide, k),
                     3.0, 20.0);
  }
}

TEST(SampleStart, ThePersonIsNeverCloserThanTheLeastDistanceAtTheRegionsEdge) {
  // Only the cells within 2 cm of the farthest are far enough: a start drawn
  // anywhere in such a cell can be up to half a cell diagonal (3.5 cm) too
  // near. (A scan of 400 starts at 33 m found 3 below, by up to 2.5 cm.)
  const double min_distance = FarthestFromTheOpenAreaExit() - 0.02;
  const StartSampling sampling = Sampling(10, min_distance);
  for (int k = 0; k < sampling.count; ++k) {
    const StartPose p = SampleStart(OpenArea(), OpenAreaModel(), sampling, k);
    EXPECT_GE((p.human.position - OpenArea().goal).norm(), min_distance)
        << "start " << k << ": person at " << p.human.position.transpose();
  }
}

TEST(SampleStart, FailsNamingTheSceneWhenNoCellIsFarEnough) {
  try {
    SampleStart(OpenArea(), OpenAreaModel(), Sampling(2, 35.0), 1);
    FAIL() << "a start 35 m from the exit was found";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), StartsWith(OpenArea().file + ": start 1: no free cell is 35"));
  }
  EXPECT_THROW(SampleStart(OpenArea(), OpenAreaModel(), Sampling(0, 5.0), 0),
               std::invalid_argument);
  StartSampling bad_gap = Sampling(2, 5.0);
  bad_gap.gap_m = 0.0;
  EXPECT_THROW(SampleStart(OpenArea(), OpenAreaModel(), bad_gap, 0), std::invalid_argument);
}

TEST(SampleStart, SimpleMapStartsAreValidAndAverageThePapersDistance) {
  // sweep.h: 38 m gives a mean start distance of 45.1-45.7 m over 40 starts
  // on simple (the paper's is 45.5 m).
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/simple.yaml");
  const WorldModel model = BuildWorldModel(scene);
  const StartSampling sampling;  // the defaults: 40 starts, 38 m, 1.5 m gap
  double sum = 0.0;
  for (int k = 0; k < sampling.count; ++k) {
    SCOPED_TRACE("start " + std::to_string(k));
    const StartPose p = SampleStart(scene, model, sampling, k);
    ExpectValidStart(scene, model, p, 1.5, 38.0);
    sum += (p.human.position - scene.goal).norm();
  }
  const double mean = sum / sampling.count;
  RecordFigure("starts", sampling.count);
  RecordFigure("mean_start_distance_m", mean);
  EXPECT_GT(mean, 45.0);
  EXPECT_LT(mean, 46.0);
}

// ------------------------------------------------------------ seeds, scenes

TEST(TrialSeed, IsDeterministicPerStartAndSceneSeed) {
  const Scene a = Tiny(3), b = Tiny(4);
  Scene same_seed = OpenArea();  // another scene, with a's seed
  same_seed.sim.seed = a.sim.seed;
  std::set<std::uint64_t> seeds;
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(TrialSeed(same_seed, k), TrialSeed(a, k));  // the seed and the start alone
    EXPECT_LT(TrialSeed(a, k), std::uint64_t(1) << 63);   // a YAML-safe integer
    seeds.insert(TrialSeed(a, k));
    seeds.insert(TrialSeed(b, k));
  }
  EXPECT_EQ(seeds.size(), 100u);
}

TEST(TrialScene, HasTheStartMethodAndSeedAndKeepsTheRest) {
  const Scene base = OpenArea();
  const StartPose pose{{{1.0, 2.0}, 0.5}, {{2.0, 3.0}, -0.25}};
  const Scene s = TrialScene(base, pose, GuidanceMethod::kHandoff, 12345);
  ExpectSamePose(s.human_start, pose.human);
  ExpectSamePose(s.uav_start, pose.uav);
  EXPECT_EQ(s.guidance.method, GuidanceMethod::kHandoff);
  EXPECT_EQ(s.sim.seed, 12345u);
  EXPECT_EQ(s.lines.human_start, 0);  // no line of the file holds them now
  EXPECT_EQ(s.lines.uav_start, 0);
  EXPECT_EQ(s.lines.goal, 0);
  EXPECT_EQ(s.file, base.file);
  EXPECT_EQ(s.goal, base.goal);
  EXPECT_EQ(s.world.ellipses.size(), base.world.ellipses.size());
  EXPECT_EQ(s.sim.max_time_s, base.sim.max_time_s);
  EXPECT_EQ(s.human.cone.speed_mps, base.human.cone.speed_mps);
}

// ------------------------------------------------------------------- sweeps

// One test for the three sweeps that are compared, since CTest runs each
// test in a process of its own.
TEST(RunSweep, OneProcessTwoWorkersAndThreeShardsGiveTheSameRows) {
  const Scene scene = Tiny();
  const std::vector<TrialRow> rows = RunSweep({scene}, TinyOptions(1));
  ASSERT_EQ(rows.size(), 6u);
  const GuidanceMethod methods[] = {GuidanceMethod::kContext, GuidanceMethod::kNoContext,
                                    GuidanceMethod::kHandoff};
  const WorldModel model = BuildWorldModel(scene);
  for (int i = 0; i < 6; ++i) {
    const TrialRow& r = rows[i];
    SCOPED_TRACE("trial " + std::to_string(i));
    EXPECT_EQ(r.trial, i);
    EXPECT_EQ(r.scene, "tiny.yaml");
    EXPECT_EQ(r.start, i / 3);
    EXPECT_EQ(r.method, methods[i % 3]);
    EXPECT_EQ(r.seed, TrialSeed(scene, r.start));
    const StartPose p = SampleStart(scene, model, TinyOptions(1).sampling, r.start);
    ExpectSamePose(r.pose.human, p.human);
    ExpectSamePose(r.pose.uav, p.uav);
    EXPECT_EQ(r.exit_distance_m, (p.human.position - scene.goal).norm());
    EXPECT_GE(r.exit_distance_m, 5.0);
    // In one ellipse the geodesic is the straight line (within a 5 cm cell).
    EXPECT_NEAR(r.summary.geodesic_m, r.exit_distance_m, 0.05);
    EXPECT_TRUE(r.summary.reached);
    EXPECT_EQ(r.summary.collisions, 0);
    EXPECT_GT(r.summary.steps, 0);
    ASSERT_TRUE(r.summary.tmt_ratio.has_value());
    EXPECT_NEAR(*r.summary.tmt_ratio, r.summary.tmt_s / r.summary.geodesic_m, 1e-12);
    if (r.method == GuidanceMethod::kHandoff) {
      EXPECT_FALSE(r.summary.attention_rate.has_value());
      EXPECT_EQ(r.summary.solves, 0);
    } else {
      ASSERT_TRUE(r.summary.attention_rate.has_value());
      EXPECT_GT(*r.summary.attention_rate, 0.5);
      EXPECT_GT(r.summary.solves, 0);
      EXPECT_GT(r.summary.mpc_median_ms, 0.0);
    }
  }
  // The methods of a start share its pose and seed; the starts differ.
  EXPECT_NE(rows[0].pose.human.position, rows[3].pose.human.position);
  EXPECT_NE(rows[0].seed, rows[3].seed);
  // results.csv reads back as the same rows.
  ExpectSameRows(ParseResultsCsv(ResultsCsv(rows), "r.csv"), rows, /*timing=*/true);

  // Two worker processes: everything but the measured solve times, which are
  // wall clock. Progress comes once per trial.
  std::vector<int> done;
  std::set<int> reported;
  const std::vector<TrialRow> two =
      RunSweep({scene}, TinyOptions(2), [&](const TrialRow& row, int n, int total) {
        EXPECT_EQ(total, 6);
        reported.insert(row.trial);
        done.push_back(n);
      });
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(reported, (std::set<int>{0, 1, 2, 3, 4, 5}));
  {
    SCOPED_TRACE("two workers");
    ExpectSameRows(two, rows, /*timing=*/false);
  }

  // Shards 0/3, 1/3 and 2/3, joined.
  std::vector<TrialRow> joined;
  for (int shard = 0; shard < 3; ++shard) {
    SCOPED_TRACE("shard " + std::to_string(shard));
    const std::vector<TrialRow> part = RunSweep({scene}, TinyOptions(1, shard, 3));
    ASSERT_EQ(part.size(), 2u);
    for (const TrialRow& r : part) {
      EXPECT_EQ(r.trial % 3, shard);
      joined.push_back(r);
    }
  }
  std::sort(joined.begin(), joined.end(),
            [](const TrialRow& a, const TrialRow& b) { return a.trial < b.trial; });
  SCOPED_TRACE("shards");
  ExpectSameRows(joined, rows, /*timing=*/false);
}

TEST(RunSweep, TrialsNumberOnAcrossScenesAndShardsCanBeEmpty) {
  // Hand-off only: no solver, fast.
  SweepOptions o = TinyOptions(1);
  o.methods = {GuidanceMethod::kHandoff};
  o.sampling.count = 2;
  Scene other = Tiny(9);
  other.file = "other.yaml";
  const std::vector<TrialRow> rows = RunSweep({Tiny(), other}, o);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].scene, "tiny.yaml");
  EXPECT_EQ(rows[2].trial, 2);
  EXPECT_EQ(rows[2].scene, "other.yaml");
  EXPECT_EQ(rows[2].start, 0);
  EXPECT_EQ(rows[3].start, 1);
  EXPECT_EQ(rows[3].seed, TrialSeed(other, 1));
  // Row 1 is tiny's start 1, run by hand.
  const Scene tiny = Tiny();
  const WorldModel model = BuildWorldModel(tiny);
  TrialRow expected;
  expected.trial = 1;
  expected.scene = "tiny.yaml";
  expected.method = GuidanceMethod::kHandoff;
  expected.start = 1;
  expected.seed = TrialSeed(tiny, 1);
  expected.pose = SampleStart(tiny, model, o.sampling, 1);
  expected.exit_distance_m = (expected.pose.human.position - tiny.goal).norm();
  const Scene trial = TrialScene(tiny, expected.pose, GuidanceMethod::kHandoff, expected.seed);
  const TrialSetup setup = MakeTrialSetup(trial, model);
  expected.summary = Summarize(setup, RunSetupTrial(setup));
  ExpectSameRow(rows[1], expected, /*timing=*/true);
  o.shard = 5;
  o.shards = 6;  // trials 0..3: none is 5 mod 6
  EXPECT_TRUE(RunSweep({Tiny(), other}, o).empty());
}

TEST(RunSweep, BadOptionsNameTheField) {
  // The message of Validate() on the tiny options changed by `change`.
  const auto error = [](int jobs, int shard, int shards,
                        const std::function<void(SweepOptions*)>& change = {}) {
    SweepOptions o = TinyOptions(jobs, shard, shards);
    if (change) change(&o);
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error(1, 2, 3), "(no error)");
  EXPECT_THAT(error(0, 0, 1), HasSubstr("jobs"));
  EXPECT_THAT(error(1, 3, 3), HasSubstr("shard"));
  EXPECT_THAT(error(1, -1, 3), HasSubstr("shard"));
  EXPECT_THAT(error(1, 0, 0), HasSubstr("shards"));
  EXPECT_THAT(error(1, 0, 1, [](SweepOptions* o) { o->methods.clear(); }), HasSubstr("method"));
  EXPECT_THAT(error(1, 0, 1, [](SweepOptions* o) { o->sampling.count = 0; }), HasSubstr("starts"));
  EXPECT_THAT(error(1, 0, 1, [](SweepOptions* o) { o->sampling.min_exit_distance_m = -1.0; }),
              HasSubstr("exit distance"));
  EXPECT_THROW(RunSweep({Tiny()}, TinyOptions(0)), std::invalid_argument);
}

TEST(RunSweep, AStartThatCannotBePlacedFailsTheSweepNamingTheScene) {
  for (const int jobs : {1, 2}) {
    SweepOptions o = TinyOptions(jobs);
    o.sampling.min_exit_distance_m = 20.0;  // the ellipse is 12 m long
    try {
      RunSweep({Tiny()}, o);
      FAIL() << jobs << " jobs: no error";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), StartsWith("tiny.yaml: start ")) << jobs << " jobs";
      EXPECT_THAT(e.what(), HasSubstr("no free cell is 20")) << jobs << " jobs";
    }
  }
}

TEST(RunSweep, EveryRowHasItsScenesSolverAndTheStructuredOneIsTheSameOnTwoWorkers) {
  Scene scene = Tiny();
  scene.guidance.solver = SolverKind::kStructured;
  SweepOptions options = TinyOptions(1);
  options.methods = {GuidanceMethod::kContext, GuidanceMethod::kHandoff};
  const std::vector<TrialRow> rows = RunSweep({scene}, options);
  ASSERT_EQ(rows.size(), 4u);
  for (const TrialRow& r : rows) {
    SCOPED_TRACE("trial " + std::to_string(r.trial));
    EXPECT_EQ(r.solver, SolverKind::kStructured);
    EXPECT_TRUE(r.summary.reached);
    EXPECT_LE(r.summary.solver_fallbacks, r.summary.solves);
  }
  EXPECT_GT(rows[0].summary.solves, 0);
  EXPECT_EQ(rows[1].summary.solver_fallbacks, 0);  // hand-off: nothing solved
  ExpectSameRows(ParseResultsCsv(ResultsCsv(rows), "r.csv"), rows, /*timing=*/true);
  // No wall-clock limit in a simulation: the rows do not depend on the load.
  options.jobs = 2;
  ExpectSameRows(RunSweep({scene}, options), rows, /*timing=*/false);
}

// -------------------------------------------------------------- results.csv

// Rows with every kind of value: optional fields empty and set, an infinite
// geodesic, numbers that need all 17 digits.
std::vector<TrialRow> HandMadeRows() {
  std::vector<TrialRow> rows(3);
  rows[0].trial = 0;
  rows[0].scene = "scenes/simple.yaml";
  rows[0].method = GuidanceMethod::kContext;
  rows[0].start = 0;
  rows[0].seed = (std::uint64_t(1) << 63) - 1;
  rows[0].pose = {{{0.1, 1.0 / 3.0}, -M_PI}, {{1e-300, -2.5e17}, M_PI / 7}};
  rows[0].exit_distance_m = 45.123456789012345;
  rows[0].summary.reached = true;
  rows[0].summary.tmt_s = 140.39999999999998;
  rows[0].summary.attention_rate = 0.87431693989071035;
  rows[0].summary.collisions = 2;
  rows[0].summary.geodesic_m = 61.7;
  rows[0].summary.tmt_ratio = 2.2755267423014586;
  rows[0].summary.mpc_median_ms = 6.3;
  rows[0].summary.mpc_p95_ms = 10.549999999999999;
  rows[0].summary.steps = 1404;
  rows[0].summary.solves = 1404;
  rows[0].summary.fallbacks = 1;
  rows[0].summary.brakes = 3;
  rows[0].summary.regrown = 5;
  rows[0].summary.held_pairs = 6;
  rows[0].summary.relaxed = 7;
  rows[0].summary.forward_out_of_reach = 8;
  rows[0].solver = SolverKind::kStructured;
  rows[0].summary.solver_fallbacks = 4;
  rows[1] = rows[0];
  rows[1].trial = 7;
  rows[1].method = GuidanceMethod::kHandoff;
  rows[1].summary.attention_rate = std::nullopt;  // hand-off: no guide
  rows[1].summary.solves = 0;
  rows[1].summary.mpc_median_ms = 0.0;
  rows[1].summary.solver_fallbacks = 0;
  rows[2] = rows[0];
  rows[2].trial = 12;
  rows[2].scene = "maze with spaces.yaml";
  rows[2].messiness = Messiness::kHigh;
  rows[2].method = GuidanceMethod::kNoContext;
  rows[2].summary.reached = false;
  rows[2].summary.stalled = true;
  rows[2].summary.geodesic_m = std::numeric_limits<double>::infinity();
  rows[2].summary.tmt_ratio = std::nullopt;
  rows[2].summary.attention_rate = 0.0;
  rows[2].seed = 0;
  rows[2].solver = SolverKind::kIpopt;
  rows[2].summary.solver_fallbacks = 0;
  return rows;
}

TEST(ResultsCsv, RoundTripsExactly) {
  const std::vector<TrialRow> rows = HandMadeRows();
  const std::string csv = ResultsCsv(rows);
  const std::vector<TrialRow> back = ParseResultsCsv(csv, "r.csv");
  ExpectSameRows(back, rows, /*timing=*/true);
  EXPECT_EQ(ResultsCsv(back), csv);
  // An empty sweep is the header alone.
  EXPECT_TRUE(ParseResultsCsv(ResultsCsv({}), "r.csv").empty());
  const std::string empty = ResultsCsv({});
  EXPECT_EQ(std::count(empty.begin(), empty.end(), '\n'), 1);
}

TEST(ResultsCsv, HasTheHeaderAndEmptyFieldsForWhatIsNotThere) {
  const std::string csv = ResultsCsv(HandMadeRows());
  std::istringstream in(csv);
  std::string header, first, handoff, failed;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, handoff);
  std::getline(in, failed);
  EXPECT_EQ(header,
            "trial,scene,messiness,method,start,seed,human_x,human_y,human_yaw,uav_x,uav_y,uav_yaw,"
            "exit_distance_m,reached,tmt_s,attention_rate,collisions,geodesic_m,tmt_ratio,"
            "mpc_median_ms,mpc_p95_ms,steps,solves,fallbacks,brakes,regrown,held_pairs,relaxed,"
            "forward_out_of_reach,stalled,solver,solver_fallbacks,deadlock_breaks");
  EXPECT_THAT(first, StartsWith("0,scenes/simple.yaml,zero,context,0,9223372036854775807,0.1,"));
  EXPECT_THAT(failed, StartsWith("12,maze with spaces.yaml,high,no-context,"));
  EXPECT_THAT(first, EndsWith(",1404,1404,1,3,5,6,7,8,0,structured,4,0"));
  EXPECT_THAT(failed, EndsWith(",5,6,7,8,1,ipopt,0,0"));
  EXPECT_THAT(handoff, HasSubstr(",hand-off,"));
  EXPECT_THAT(handoff, HasSubstr(",140.39999999999998,,2,61.7,"));     // no attention
  EXPECT_THAT(failed, HasSubstr(",0,140.39999999999998,0,2,,,6.3,"));  // no geodesic, no ratio
}

TEST(ResultsCsv, SceneNamesWithACommaAreRefused) {
  std::vector<TrialRow> rows = HandMadeRows();
  rows[0].scene = "a,b.yaml";
  EXPECT_THROW(ResultsCsv(rows), std::invalid_argument);
}

// The message of ParseResultsCsv's error on `text`.
std::string ParseError(const std::string& text) {
  try {
    ParseResultsCsv(text, "shard/results.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ResultsCsv, MalformedInputNamesTheFileAndLine) {
  const std::string good = ResultsCsv(HandMadeRows());
  const size_t header_end = good.find('\n') + 1;
  const std::string header = good.substr(0, header_end);
  std::vector<std::string> lines;
  {
    std::istringstream in(good.substr(header_end));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 3u);
  const auto with_line3 = [&](const std::string& third) {
    return header + lines[0] + "\n" + third + "\n" + lines[2] + "\n";
  };
  EXPECT_THAT(ParseError(""), StartsWith("shard/results.csv:1: not a results.csv"));
  EXPECT_THAT(ParseError("trial,scene\n" + lines[0] + "\n"),
              StartsWith("shard/results.csv:1: not a results.csv"));
  // Line 3 (the second row) broken in turn.
  std::string short_row = lines[1].substr(0, lines[1].rfind(','));
  EXPECT_EQ(ParseError(with_line3(short_row)), "shard/results.csv:3: expected 33 fields, got 32");
  EXPECT_EQ(ParseError(with_line3(lines[1] + ",1")),
            "shard/results.csv:3: expected 33 fields, got 34");
  std::string bad_number = lines[1];
  bad_number.replace(bad_number.find(",0.1,"), 5, ",0.1x,");
  EXPECT_EQ(ParseError(with_line3(bad_number)),
            "shard/results.csv:3: column human_x: not a number ('0.1x')");
  std::string bad_integer = lines[1];
  bad_integer.replace(0, 1, "seven");
  EXPECT_EQ(ParseError(with_line3(bad_integer)),
            "shard/results.csv:3: column trial: not an integer ('seven')");
  std::string bad_method = lines[1];
  bad_method.replace(bad_method.find(",hand-off,"), 10, ",greedy,");
  EXPECT_EQ(ParseError(with_line3(bad_method)), "shard/results.csv:3: unknown method 'greedy'");
  std::string bad_seed = lines[1];
  bad_seed.replace(bad_seed.find(",9223372036854775807,"), 21, ",-1,");
  EXPECT_EQ(ParseError(with_line3(bad_seed)), "shard/results.csv:3: bad seed");
  std::string bad_solver = lines[1];
  bad_solver.replace(bad_solver.rfind(",structured,"), 12, ",foo,");
  EXPECT_EQ(ParseError(with_line3(bad_solver)), "shard/results.csv:3: unknown solver 'foo'");
  std::string bad_count = lines[1];
  bad_count.replace(bad_count.rfind(',') + 1, std::string::npos, "x");
  EXPECT_EQ(ParseError(with_line3(bad_count)),
            "shard/results.csv:3: column deadlock_breaks: not an integer ('x')");
  // Rows no sweep writes: NaN and infinity, negative counts, a flag of 7, a
  // trial number beyond int (once truncated to trial 0).
  const auto field_set = [&](const char* column, const std::string& value) {
    std::vector<std::string> cells = CsvCells(lines[1]),
                             names = CsvCells(header.substr(0, header.size() - 1));
    const size_t i = std::find(names.begin(), names.end(), column) - names.begin();
    cells.at(i) = value;
    std::string row;
    for (const std::string& c : cells) row += (row.empty() ? "" : ",") + c;
    return ParseError(with_line3(row));
  };
  EXPECT_EQ(field_set("tmt_s", "nan"),
            "shard/results.csv:3: column tmt_s: not a finite number ('nan')");
  EXPECT_EQ(field_set("human_x", "inf"),
            "shard/results.csv:3: column human_x: not a finite number ('inf')");
  EXPECT_EQ(field_set("collisions", "-2"),
            "shard/results.csv:3: column collisions: must be from 0 to 2147483647 (got -2)");
  EXPECT_EQ(field_set("trial", "4294967296"),
            "shard/results.csv:3: column trial: must be from 0 to 2147483647 (got 4294967296)");
  EXPECT_EQ(field_set("reached", "7"),
            "shard/results.csv:3: column reached: must be 0 or 1 (got '7')");
  EXPECT_EQ(field_set("stalled", ""),
            "shard/results.csv:3: column stalled: must be 0 or 1 (got '')");
  EXPECT_EQ(field_set("steps", std::string(100, '9')),
            "shard/results.csv:3: column steps: must be from 0 to 2147483647 (got " +
                std::string(24, '9') + "...)");
  // A results.csv from before the solver columns is refused, not misread.
  std::string old_header = header;
  old_header.replace(old_header.find(",solver,solver_fallbacks"), 24, "");
  EXPECT_THAT(ParseError(old_header), StartsWith("shard/results.csv:1: not a results.csv"));
  // Every message is one line.
  EXPECT_EQ(ParseError(with_line3(bad_number)).find('\n'), std::string::npos);
}

// ------------------------------------------------------------ summary, table

// A row of `scene` and `method` with the figures that the summary reads.
TrialRow Row(const std::string& scene, GuidanceMethod method, bool reached, double tmt,
             std::optional<double> attention, std::optional<double> ratio, double distance,
             int collisions = 0, int fallbacks = 0, int solver_fallbacks = 0) {
  TrialRow r;
  r.scene = scene;
  r.method = method;
  r.exit_distance_m = distance;
  r.summary.reached = reached;
  r.summary.tmt_s = tmt;
  r.summary.attention_rate = attention;
  r.summary.tmt_ratio = ratio;
  r.summary.collisions = collisions;
  r.summary.fallbacks = fallbacks;
  r.summary.solver_fallbacks = solver_fallbacks;
  r.solver = method == GuidanceMethod::kNoContext ? SolverKind::kStructured : SolverKind::kIpopt;
  return r;
}

std::vector<TrialRow> SummaryRows() {
  const GuidanceMethod ctx = GuidanceMethod::kContext, off = GuidanceMethod::kHandoff,
                       noc = GuidanceMethod::kNoContext;
  return {
      Row("scenes/simple.yaml", ctx, true, 100.0, 0.8, 1.2, 40.0, 1, 2),
      Row("scenes/simple.yaml", off, true, 200.0, std::nullopt, 2.0, 40.0),
      Row("scenes/simple.yaml", ctx, true, 120.0, 0.9, 1.4, 50.0),
      Row("scenes/simple.yaml", ctx, false, 600.0, 0.5, 5.0, 45.0, 2, 0),  // not reached
      Row("scenes/simple.yaml", ctx, true, 150.0, 1.0, 1.6, 45.0),
      Row("maps/maze.yaml", noc, false, 600.0, 0.25, std::nullopt, 30.0, 0, 0, 7),
      Row("forest.yaml", ctx, true, 10.0, 1.0, std::nullopt, 20.0),
      Row("elsewhere/hall.yaml", noc, true, 33.0, 0.75, 1.1, 12.0),
  };
}

TEST(SweepSummary, GivesTheMeansMediansAndRatesOfEachSceneAndMethod) {
  const nlohmann::ordered_json s = SweepSummary(SummaryRows());
  ASSERT_EQ(s.size(), 5u);  // in the order they first appear
  const nlohmann::ordered_json& ctx = s[0];
  EXPECT_EQ(ctx["scene"], "scenes/simple.yaml");
  EXPECT_EQ(ctx["method"], "context");
  EXPECT_EQ(ctx["trials"], 4);
  EXPECT_DOUBLE_EQ(ctx["success_rate"].get<double>(), 0.75);
  // Attention over all four: 0.8, 0.9, 0.5, 1.0.
  EXPECT_DOUBLE_EQ(ctx["attention_rate"]["mean"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(ctx["attention_rate"]["median"].get<double>(), 0.85);
  // TMT and its ratio over the three that reached the exit.
  EXPECT_DOUBLE_EQ(ctx["tmt_s"]["mean"].get<double>(), 370.0 / 3.0);
  EXPECT_DOUBLE_EQ(ctx["tmt_s"]["median"].get<double>(), 120.0);
  EXPECT_DOUBLE_EQ(ctx["tmt_ratio"]["mean"].get<double>(), 1.4);
  EXPECT_DOUBLE_EQ(ctx["tmt_ratio"]["median"].get<double>(), 1.4);
  EXPECT_EQ(ctx["collisions"], 3);
  EXPECT_EQ(ctx["fallbacks"], 2);
  EXPECT_EQ(ctx["solver"], "ipopt");
  EXPECT_EQ(ctx["solver_fallbacks"], 0);
  EXPECT_DOUBLE_EQ(ctx["mean_exit_distance_m"].get<double>(), 45.0);

  const nlohmann::ordered_json& off = s[1];
  EXPECT_EQ(off["method"], "hand-off");
  EXPECT_EQ(off["trials"], 1);
  EXPECT_TRUE(off["attention_rate"]["mean"].is_null());
  EXPECT_TRUE(off["attention_rate"]["median"].is_null());
  EXPECT_DOUBLE_EQ(off["tmt_s"]["median"].get<double>(), 200.0);

  const nlohmann::ordered_json& maze = s[2];
  EXPECT_EQ(maze["scene"], "maps/maze.yaml");
  EXPECT_EQ(maze["method"], "no-context");
  EXPECT_EQ(maze["solver"], "structured");
  EXPECT_EQ(maze["solver_fallbacks"], 7);
  EXPECT_DOUBLE_EQ(maze["success_rate"].get<double>(), 0.0);
  EXPECT_TRUE(maze["tmt_s"]["mean"].is_null());  // none reached
  EXPECT_TRUE(maze["tmt_ratio"]["median"].is_null());
  EXPECT_DOUBLE_EQ(maze["attention_rate"]["mean"].get<double>(), 0.25);
  EXPECT_TRUE(s[3]["tmt_ratio"]["mean"].is_null());  // reached, but no geodesic
  EXPECT_DOUBLE_EQ(s[3]["tmt_s"]["mean"].get<double>(), 10.0);
  EXPECT_TRUE(SweepSummary({}).empty());
}

// The table line of `scene` and `method`.
std::string TableLine(const std::string& table, const std::string& scene,
                      const std::string& method) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| " + scene + " | " + method + " |", 0) == 0) return line;
  }
  return "(no line for " + scene + " " + method + ")";
}

TEST(SweepTable, PutsOursBesideThePapersTableI) {
  const std::string t = SweepTable(SummaryRows());
  EXPECT_THAT(t,
              StartsWith("| Scene | Method | Trials | Success | Mean attention % | "
                         "Median attention % | Mean TMT s | Median TMT s | Median tmt_ratio | "
                         "Mean start distance m |\n|---|---|---|---|---|---|---|---|---|---|\n"));
  EXPECT_EQ(TableLine(t, "simple", "context"),
            "| simple | context | 4 | 3/4 | 80.0 (87.4) | 85.0 (90.3) | 123.3 (140.4) | "
            "120.0 (116.3) | 1.40 | 45.0 |");
  EXPECT_EQ(
      TableLine(t, "simple", "hand-off"),
      "| simple | hand-off | 1 | 1/1 | - (-) | - (-) | 200.0 (204.6) | 200.0 (203.7) | 2.00 | "
      "40.0 |");
  EXPECT_EQ(
      TableLine(t, "maze", "no-context"),
      "| maze | no-context | 1 | 0/1 | 25.0 (88.1) | 25.0 (87.6) | - (209.3) | - (128.5) | - | "
      "30.0 |");
  EXPECT_EQ(TableLine(t, "forest", "context"),
            "| forest | context | 1 | 1/1 | 100.0 (87.9) | 100.0 (91.1) | 10.0 (542.2) | "
            "10.0 (518.0) | - | 20.0 |");
  EXPECT_EQ(TableLine(t, "hall", "no-context"),
            "| hall | no-context | 1 | 1/1 | 75.0 (-) | 75.0 (-) | 33.0 (-) | 33.0 (-) | 1.10 | "
            "12.0 |");
  // The rest of the paper's numbers, through one row each.
  std::vector<TrialRow> rows;
  for (const char* scene : {"simple", "maze", "forest"}) {
    for (const GuidanceMethod m :
         {GuidanceMethod::kHandoff, GuidanceMethod::kNoContext, GuidanceMethod::kContext}) {
      rows.push_back(Row(std::string(scene) + ".yaml", m, true, 1.0, 0.5, 1.0, 1.0));
    }
  }
  const std::string all = SweepTable(rows);
  const char* paper[][3] = {
      {"simple", "no-context", "50.0 (86.7) | 50.0 (90.3) | 1.0 (181.5) | 1.0 (123.5)"},
      {"simple", "context", "50.0 (87.4) | 50.0 (90.3) | 1.0 (140.4) | 1.0 (116.3)"},
      {"maze", "hand-off", "50.0 (-) | 50.0 (-) | 1.0 (195.3) | 1.0 (194.7)"},
      {"maze", "context", "50.0 (87.3) | 50.0 (92.5) | 1.0 (189.3) | 1.0 (120.6)"},
      {"forest", "hand-off", "50.0 (-) | 50.0 (-) | 1.0 (274.3) | 1.0 (273.6)"},
      {"forest", "no-context", "50.0 (84.5) | 50.0 (88.6) | 1.0 (570.6) | 1.0 (479.6)"},
  };
  for (const auto& p : paper) EXPECT_THAT(TableLine(all, p[0], p[1]), HasSubstr(p[2])) << p[0];
  EXPECT_THAT(all, Not(HasSubstr("Table II")));  // no campus
}

TEST(SweepTable, PutsTheCampusLevelsBesideThePapersTableII) {
  const GuidanceMethod ctx = GuidanceMethod::kContext, noc = GuidanceMethod::kNoContext;
  std::vector<TrialRow> rows = {
      Row("scenes/campus.yaml", ctx, true, 100.0, 0.9, 1.2, 110.0),
      Row("scenes/campus.yaml", ctx, true, 120.0, 0.7, 1.4, 110.0),
      Row("scenes/campus.yaml", noc, true, 90.0, 0.6, 1.1, 110.0),
      Row("scenes/campus.yaml", ctx, false, 600.0, 0.2, std::nullopt, 110.0),
      Row("scenes/campus.yaml", noc, true, 200.0, 0.5, 2.0, 110.0),
  };
  rows[3].messiness = rows[4].messiness = Messiness::kHigh;
  const std::string t = SweepTable(rows);
  // Table I's layout names the level of each group.
  EXPECT_EQ(TableLine(t, "campus (zero)", "context"),
            "| campus (zero) | context | 2 | 2/2 | 80.0 (-) | 80.0 (-) | 110.0 (-) | 110.0 (-) | "
            "1.30 | 110.0 |");
  EXPECT_THAT(TableLine(t, "campus (high)", "no-context"),
              StartsWith("| campus (high) | no-context | 1 | 1/1 |"));
  // Table II: mean TMT of the trials that reached the exit, the paper's beside.
  EXPECT_THAT(t, HasSubstr("| | Zero messiness | Medium messiness | High messiness |\n"));
  EXPECT_THAT(t, HasSubstr("| Without context | 90.0 (167.0) | - (269.2) | 200.0 (470.7) |\n"));
  EXPECT_THAT(t, HasSubstr("| With context | 110.0 (188.7) | - (222.7) | - (321.2) |\n"));
  // Per cell: trials, success, attention, TMT and tmt_ratio.
  EXPECT_THAT(t, HasSubstr("| context | zero | 2 | 2/2 | 80.0 | 110.0 | 1.30 |\n"));
  EXPECT_THAT(t, HasSubstr("| context | high | 1 | 0/1 | 20.0 | - | - |\n"));
  EXPECT_THAT(t, Not(HasSubstr("| context | medium |")));  // no trial there
  // summary.json groups by level too.
  const nlohmann::ordered_json s = SweepSummary(rows);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[2]["messiness"], "high");
  EXPECT_EQ(s[2]["method"], "context");
  EXPECT_EQ(s[0]["messiness"], "zero");
}

}  // namespace
}  // namespace evacsim::engine
