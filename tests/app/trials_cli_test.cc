// Tests of `evacsim trials` and `evacsim merge` (the real binary on a small
// scene): one process against two workers, shards merged against the whole
// sweep, and every bad input; and the bad inputs of `evacsim run` that the
// issue lists and no other CLI test covers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "engine/maps/map_server.h"
#include "engine/scene/scene.h"
#include "engine/sim/solver_kind.h"
#include "guidance/mapping/occupancy_grid.h"
#include "tests/app/run_evacsim.h"
#include "tests/app/sweep_rows.h"
#include "tests/grid_boxes.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using evacsim::testing::Evacsim;
using evacsim::testing::Fields;
using evacsim::testing::Lines;
using evacsim::testing::ListDir;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::TempDir;
using evacsim::testing::TrialNumbers;
using evacsim::testing::WithoutTiming;

using evacsim::testing::WriteText;

// A 12 x 6 m ellipse with the exit 3 m east of its centre: starts at least
// 5 m from the exit exist (its west end is 9 m away), and each trial takes a
// few simulated seconds.
fs::path WriteTinyScene(const TempDir& dir) {
  const fs::path path = dir / "tiny.yaml";
  WriteText(path,
            "world: {ellipses: [{center: [0, 0], axes: [6, 3]}]}\n"
            "goal: [3, 0]\n"
            "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n"
            "sim: {max_time: 30, seed: 3}\n");
  return path;
}

// `evacsim trials` on the tiny scene with 2 starts, 5 m from the exit.
std::string TrialsArgs(const fs::path& scene, const std::string& more, const fs::path& out) {
  return "trials " + Quote(scene) + " --starts 2 --min-distance 5 " + more + " --out " + Quote(out);
}

// The last line of stdout, as JSON.
nlohmann::json LastJson(const Output& o) {
  const std::vector<std::string> lines = Lines(o.out);
  if (lines.empty()) return nullptr;
  return nlohmann::json::parse(lines.back(), nullptr, /*allow_exceptions=*/false);
}

const std::vector<std::string> kSweepFiles = {"results.csv", "runs", "summary.json", "table.md"};

// Checks a finished `evacsim trials` run of `trials` trials on `jobs` workers.
void ExpectFinishedTrials(const Output& o, const fs::path& out, int trials, int jobs,
                          const std::string& shard) {
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(ListDir(out), kSweepFiles);  // and no temporaries
  // The seeds and settings first, then a progress line per trial, counting up.
  std::vector<std::string> err = Lines(o.err);
  ASSERT_FALSE(err.empty());
  EXPECT_THAT(err[0], StartsWith("evacsim trials: "));
  EXPECT_THAT(err[0], HasSubstr("seed 3"));
  err.erase(err.begin());
  ASSERT_EQ(err.size(), size_t(trials)) << o.err;
  for (int k = 0; k < trials; ++k) {
    EXPECT_THAT(err[k], StartsWith("trials: " + std::to_string(k + 1) + "/" +
                                   std::to_string(trials) + " "));
    EXPECT_THAT(err[k], HasSubstr("tiny.yaml zero start "));
    EXPECT_THAT(err[k], HasSubstr("eta "));
  }
  // The table, then the last line of stdout: JSON.
  EXPECT_THAT(o.out, HasSubstr("| Scene | Method | Trials |"));
  const nlohmann::json j = LastJson(o);
  ASSERT_TRUE(j.is_object()) << o.out;
  EXPECT_EQ(j.at("trials"), trials);
  EXPECT_EQ(j.at("jobs"), jobs);
  EXPECT_EQ(j.at("shard"), shard);
  EXPECT_EQ(j.at("not_reached"), 0);
  const double wall = j.at("wall_s").get<double>();
  EXPECT_GT(wall, 0.0);
  EXPECT_LT(wall, 300.0);
  EXPECT_NEAR(j.at("trials_per_minute").get<double>(), 60.0 * trials / wall, 1e-6 * trials / wall);
  // Every row has the header's fields.
  const std::string csv = ReadText(out / "results.csv");
  EXPECT_EQ(Lines(csv).size(), size_t(trials) + 1);
  WithoutTiming(csv);
}

// One test for every run that is compared, since CTest runs each test in a
// process of its own: 6 trials on one process, on two, as shards 0/2 and 1/2,
// and the shards merged.
TEST(TrialsCli, WorkersAndMergedShardsGiveTheSingleRunsFiles) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  const fs::path a = dir / "a", b = dir / "b", s0 = dir / "s0", s1 = dir / "s1", m = dir / "m";

  const Output one = Evacsim(TrialsArgs(scene, "--jobs 1", a));
  ExpectFinishedTrials(one, a, 6, 1, "0/1");
  const Output two = Evacsim(TrialsArgs(scene, "--jobs 2", b));
  ExpectFinishedTrials(two, b, 6, 2, "0/1");
  const Output shard0 = Evacsim(TrialsArgs(scene, "--jobs 1 --shard 0/2", s0));
  ExpectFinishedTrials(shard0, s0, 3, 1, "0/2");
  const Output shard1 = Evacsim(TrialsArgs(scene, "--jobs 2 --shard 1/2", s1));
  ExpectFinishedTrials(shard1, s1, 3, 2, "1/2");

  const std::string csv_a = ReadText(a / "results.csv");
  EXPECT_EQ(TrialNumbers(csv_a), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(Lines(csv_a)[0],
            "trial,scene,messiness,method,start,seed,human_x,human_y,human_yaw,uav_x,uav_y,uav_yaw,"
            "exit_distance_m,reached,tmt_s,attention_rate,collisions,geodesic_m,tmt_ratio,"
            "mpc_median_ms,mpc_p95_ms,steps,solves,fallbacks,brakes,regrown,held_pairs,relaxed,"
            "forward_out_of_reach,stalled,solver,solver_fallbacks,deadlock_breaks");
  // Two workers: the same files but for the measured solve times.
  EXPECT_EQ(WithoutTiming(ReadText(b / "results.csv")), WithoutTiming(csv_a));
  EXPECT_EQ(ReadText(b / "summary.json"), ReadText(a / "summary.json"));
  EXPECT_EQ(ReadText(b / "table.md"), ReadText(a / "table.md"));
  // The stdout table is table.md.
  EXPECT_THAT(one.out, StartsWith(ReadText(a / "table.md")));

  // The shards split the trials by parity.
  EXPECT_EQ(TrialNumbers(ReadText(s0 / "results.csv")), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(TrialNumbers(ReadText(s1 / "results.csv")), (std::vector<int>{1, 3, 5}));

  // Merged, they are the single run.
  const Output merged = Evacsim("merge " + Quote(s0) + " " + Quote(s1) + " --out " + Quote(m));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_THAT(merged.out, HasSubstr("merged 6 trials from 2 folders into " + m.string()));
  EXPECT_EQ(ListDir(m), kSweepFiles);
  const std::string csv_m = ReadText(m / "results.csv");
  EXPECT_EQ(WithoutTiming(csv_m), WithoutTiming(csv_a));
  EXPECT_EQ(ReadText(m / "summary.json"), ReadText(a / "summary.json"));
  EXPECT_EQ(ReadText(m / "table.md"), ReadText(a / "table.md"));
  // The merge keeps every shard's row as it was, timing included.
  std::vector<std::string> shard_rows, merged_rows;
  for (const fs::path& s : {s0, s1}) {
    const std::vector<std::string> lines = Lines(ReadText(s / "results.csv"));
    shard_rows.insert(shard_rows.end(), lines.begin() + 1, lines.end());
  }
  const std::vector<std::string> lines_m = Lines(csv_m);
  merged_rows.assign(lines_m.begin() + 1, lines_m.end());
  std::sort(shard_rows.begin(), shard_rows.end());
  std::sort(merged_rows.begin(), merged_rows.end());
  EXPECT_EQ(merged_rows, shard_rows);
  // In either order.
  const fs::path m2 = dir / "m2";
  const Output reversed = Evacsim("merge " + Quote(s1) + " " + Quote(s0) + " --out " + Quote(m2));
  ASSERT_EQ(reversed.exit_code, 0) << reversed.err;
  EXPECT_EQ(ReadText(m2 / "results.csv"), csv_m);
  EXPECT_EQ(ReadText(m2 / "summary.json"), ReadText(a / "summary.json"));

  // summary.json: per method, over both starts.
  const nlohmann::json summary = nlohmann::json::parse(ReadText(a / "summary.json"));
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0].at("method"), "context");
  EXPECT_EQ(summary[1].at("method"), "no-context");
  EXPECT_EQ(summary[2].at("method"), "hand-off");
  for (const nlohmann::json& g : summary) {
    EXPECT_EQ(g.at("scene"), scene.string());
    EXPECT_EQ(g.at("trials"), 2);
    EXPECT_EQ(g.at("success_rate"), 1.0);
    EXPECT_GE(g.at("mean_exit_distance_m").get<double>(), 5.0);
    EXPECT_EQ(g.at("solver"), evacsim::engine::ToString(evacsim::engine::kDefaultSolver));
    EXPECT_TRUE(g.contains("solver_fallbacks")) << g;
  }
  EXPECT_TRUE(summary[2].at("attention_rate").at("mean").is_null());
  EXPECT_GT(summary[0].at("attention_rate").at("mean").get<double>(), 0.5);
}

TEST(TrialsCli, SolverFlagOverridesTheScenesSolver) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  const fs::path out = dir / "out";
  const Output o = Evacsim("trials " + Quote(scene) +
                           " --starts 1 --min-distance 5 --methods context --jobs 1 "
                           "--solver structured --out " +
                           Quote(out));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(Lines(o.err)[0], HasSubstr("seed 3 solver structured"));
  const std::vector<std::string> lines = Lines(ReadText(out / "results.csv"));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> header = Fields(lines[0]), row = Fields(lines[1]);
  ASSERT_EQ(row.size(), header.size());
  ASSERT_GE(header.size(), 2u);
  ASSERT_GE(header.size(), 3u);
  EXPECT_EQ(header[header.size() - 3], "solver");
  EXPECT_EQ(header[header.size() - 2], "solver_fallbacks");
  EXPECT_EQ(header.back(), "deadlock_breaks");
  EXPECT_EQ(row[row.size() - 3], "structured");
  EXPECT_THAT(row[row.size() - 2], ::testing::MatchesRegex("[0-9]+"));  // counts
  EXPECT_THAT(row.back(), ::testing::MatchesRegex("[0-9]+"));
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].at("solver"), "structured");
  EXPECT_EQ(summary[0].at("solver_fallbacks"), std::stoi(row[row.size() - 2]));
  EXPECT_EQ(summary[0].at("deadlock_breaks"), std::stoi(row.back()));
  EXPECT_EQ(summary[0].at("success_rate"), 1.0);
}

// --repeat: the scene's own start, jittered, per repeat; one run folder per
// trial under runs/METHOD, which analyze takes as a group.
TEST(TrialsCli, RepeatsWriteARunFolderPerTrialThatAnalyzeReads) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir), out = dir / "out";
  const Output o = Evacsim("trials " + Quote(scene) +
                           " --repeat 3 --methods context,no-context --jobs 2 --out " + Quote(out));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(Lines(o.err)[0], HasSubstr("messiness the scenes', 3 repeats"));
  EXPECT_EQ(ListDir(out), kSweepFiles);
  EXPECT_EQ(ListDir(out / "runs"), (std::vector<std::string>{"context", "no-context"}));
  EXPECT_EQ(ListDir(out / "runs" / "context"),
            (std::vector<std::string>{"tiny-zero-0", "tiny-zero-1", "tiny-zero-2"}));
  const std::vector<std::string> lines = Lines(ReadText(out / "results.csv"));
  ASSERT_EQ(lines.size(), 7u);
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Fields(lines[i]);
    EXPECT_EQ(f[2], "zero");
    EXPECT_EQ(f[4], std::to_string((i - 1) / 2));  // the repeat
    // Within 0.5 m of the scene's start, (-2, 0).
    EXPECT_LE(std::hypot(std::stod(f[6]) + 2.0, std::stod(f[7])), 0.5 + 1e-9) << lines[i];
  }
  const Output a = Evacsim("analyze --group ctx=" + Quote(out / "runs" / "context") +
                           " --group noctx=" + Quote(out / "runs" / "no-context") + " --out " +
                           Quote(dir / "stats"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const nlohmann::json stats = nlohmann::json::parse(ReadText(dir / "stats" / "stats.json"));
  EXPECT_EQ(stats.at("groups").at("ctx").at("runs").size(), 3u);
  EXPECT_EQ(stats.at("groups").at("noctx").at("frechet_m").at("values").size(), 3u);
  // As two shards merged: the same rows and run folders.
  for (const char* shard : {"0", "1"}) {
    const Output part = Evacsim("trials " + Quote(scene) +
                                " --repeat 3 --methods context,no-context --jobs 1 --shard " +
                                shard + "/2 --out " + Quote(dir / ("s" + std::string(shard))));
    ASSERT_EQ(part.exit_code, 0) << part.err;
  }
  const Output merged = Evacsim("merge " + Quote(dir / "s0") + " " + Quote(dir / "s1") + " --out " +
                                Quote(dir / "m"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(WithoutTiming(ReadText(dir / "m" / "results.csv")),
            WithoutTiming(ReadText(out / "results.csv")));
  for (const char* method : {"context", "no-context"}) {
    EXPECT_EQ(ListDir(dir / "m" / "runs" / method), ListDir(out / "runs" / method));
  }
  EXPECT_EQ(ListDir(dir / "s0" / "runs"), (std::vector<std::string>{"context"}));  // even trials
}

// A sweep stopped part-way: its journal and run folders stay, and --resume
// runs only the trials not in them, giving the whole sweep's files.
TEST(TrialsCli, ResumeRunsOnlyTheTrialsAStoppedSweepHadNotFinished) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir), whole = dir / "whole", out = dir / "out";
  const Output full = Evacsim(TrialsArgs(scene, "--jobs 1", whole));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  // What a sweep killed after its first 4 trials leaves: 4 journal rows (the
  // fifth torn) and their run folders.
  const std::vector<std::string> rows = Lines(ReadText(whole / "results.csv"));
  std::string journal = rows[0] + "\n";
  for (int i = 1; i <= 4; ++i) journal += rows[i] + "\n";
  fs::create_directories(out / "runs.partial");
  WriteText(out / "results.partial.csv", journal + rows[5].substr(0, 12));
  for (const char* run : {"context/tiny-zero-0", "no-context/tiny-zero-0", "hand-off/tiny-zero-0",
                          "context/tiny-zero-1"}) {  // trials 0-3
    fs::create_directories((out / "runs.partial" / run).parent_path());
    fs::copy(whole / "runs" / run, out / "runs.partial" / run, fs::copy_options::recursive);
  }
  const Output resumed = Evacsim(TrialsArgs(scene, "--jobs 2 --resume", out));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const std::vector<std::string> err = Lines(resumed.err);
  EXPECT_THAT(err[0], HasSubstr("resuming after 4 finished trials"));
  ASSERT_EQ(err.size(), 3u) << resumed.err;  // trials 4 and 5 only
  EXPECT_THAT(err[1], StartsWith("trials: 1/2 "));
  EXPECT_EQ(ListDir(out), kSweepFiles);  // the journal gone
  EXPECT_EQ(WithoutTiming(ReadText(out / "results.csv")),
            WithoutTiming(ReadText(whole / "results.csv")));
  EXPECT_EQ(ReadText(out / "summary.json"), ReadText(whole / "summary.json"));
  for (const char* method : {"context", "no-context", "hand-off"}) {
    EXPECT_EQ(ListDir(out / "runs" / method), ListDir(whole / "runs" / method)) << method;
  }
  // Resuming a finished sweep runs nothing and keeps its files.
  const Output again = Evacsim(TrialsArgs(scene, "--jobs 2 --resume", out));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(Lines(again.err).size(), 1u) << again.err;
  EXPECT_EQ(WithoutTiming(ReadText(out / "results.csv")),
            WithoutTiming(ReadText(whole / "results.csv")));
  EXPECT_EQ(ListDir(out / "runs" / "context"), ListDir(whole / "runs" / "context"));
}

// The same, for real: a sweep killed (SIGKILL, no chance to tidy up) once
// its journal has three rows, then resumed.
TEST(TrialsCli, ASweepKilledPartWayIsResumedToTheWholeSweep) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir), whole = dir / "whole", out = dir / "out";
  const std::string args = "trials " + Quote(scene) + " --starts 6 --min-distance 5 --jobs 1";
  const Output full = Evacsim(args + " --out " + Quote(whole));
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const std::string journal = Quote(out / "results.partial.csv");
  const Output killed = evacsim::testing::RunCommand(
      "(" + Quote(EVACSIM_BINARY) + " " + args + " --out " + Quote(out) +
      " & pid=$!; for i in $(seq 600); do n=$(cat " + journal +
      " 2>/dev/null | wc -l); [ \"$n\" -ge 4 ] && break; sleep 0.01; done; kill -9 $pid; "
      "wait $pid; echo killed after $n lines)");
  ASSERT_THAT(killed.out, StartsWith("killed after ")) << killed.err;
  ASSERT_TRUE(fs::exists(out / "results.partial.csv")) << killed.out;
  EXPECT_FALSE(fs::exists(out / "results.csv")) << "the sweep finished before the kill";
  const size_t kept = Lines(ReadText(out / "results.partial.csv")).size() - 1;
  ASSERT_GE(kept, 3u);
  ASSERT_LT(kept, 18u);
  const Output resumed = Evacsim(args + " --resume --out " + Quote(out));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(Lines(resumed.err)[0], HasSubstr("resuming after " + std::to_string(kept)));
  EXPECT_EQ(WithoutTiming(ReadText(out / "results.csv")),
            WithoutTiming(ReadText(whole / "results.csv")));
  EXPECT_EQ(ListDir(out), kSweepFiles);
  for (const char* method : {"context", "no-context", "hand-off"}) {
    EXPECT_EQ(ListDir(out / "runs" / method), ListDir(whole / "runs" / method)) << method;
  }
}

// ---------------------------------------------------------------- bad input

// A failure: non-zero exit, one line on stderr starting "evacsim: " with each
// of `needles`, nothing on stdout, and no file in `out` (which is not even
// created unless `out_may_exist`: a sweep that fails after it started).
void ExpectFailsCleanly(const std::string& args, const fs::path& out,
                        const std::vector<std::string>& needles, bool out_may_exist = false) {
  const Output o = Evacsim(args);
  EXPECT_NE(o.exit_code, 0) << args;
  std::vector<std::string> lines = Lines(o.err);
  // A sweep that started has printed its settings line first.
  if (out_may_exist && !lines.empty() && lines[0].rfind("evacsim trials: ", 0) == 0) {
    lines.erase(lines.begin());
  }
  ASSERT_EQ(lines.size(), 1u) << args << "\n" << o.err;
  EXPECT_THAT(lines[0], StartsWith("evacsim: ")) << args;
  for (const std::string& needle : needles) EXPECT_THAT(lines[0], HasSubstr(needle)) << args;
  EXPECT_TRUE(o.out.empty()) << args << "\n" << o.out;
  if (out_may_exist && fs::exists(out)) {
    ASSERT_TRUE(fs::is_directory(out)) << out;
    EXPECT_TRUE(ListDir(out).empty()) << args;
  } else {
    EXPECT_FALSE(fs::exists(out)) << args << ": " << out << " was created";
  }
}

TEST(TrialsCliBadInput, SceneNamingAMissingMap) {
  const TempDir dir;
  const fs::path scene = dir / "nomap.yaml";
  WriteText(
      scene,
      "world: {map: nowhere.yaml}\ngoal: [1, 1]\nstart: {human: [0, 0, 0], uav: [1, 0, 0]}\n");
  ExpectFailsCleanly(TrialsArgs(scene, "", dir / "out"), dir / "out",
                     {scene.string() + ":1: world.map: ", "nowhere.yaml"});
  // A missing scene file, and one of two scenes.
  const fs::path tiny = WriteTinyScene(dir);
  ExpectFailsCleanly(
      "trials " + Quote(tiny) + " " + Quote(dir / "none.yaml") + " --out " + Quote(dir / "out"),
      dir / "out", {(dir / "none.yaml").string() + ": cannot read scene: No such file"});
}

TEST(TrialsCliBadInput, UnwritableOutputFolder) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  WriteText(dir / "somefile", "x");
  const fs::path out = dir / "somefile" / "out";
  ExpectFailsCleanly(TrialsArgs(scene, "", out), out, {"'" + out.string() + "'"});
  // --out naming the file itself.
  const Output o = Evacsim(TrialsArgs(scene, "", dir / "somefile"));
  EXPECT_NE(o.exit_code, 0);
  ASSERT_EQ(Lines(o.err).size(), 1u) << o.err;
  EXPECT_THAT(o.err, StartsWith("evacsim: "));
  EXPECT_THAT(o.err, HasSubstr("'" + (dir / "somefile").string() + "'"));
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_EQ(ReadText(dir / "somefile"), "x");
  EXPECT_EQ(ListDir(dir.path()), (std::vector<std::string>{"somefile", "tiny.yaml"}));
}

TEST(TrialsCliBadInput, BadShard) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  for (const std::string shard : {"2/2", "x", "1/0", "-1/2", "1/2/3", "1", "0/2x"}) {
    SCOPED_TRACE("--shard " + shard);
    ExpectFailsCleanly(TrialsArgs(scene, "--shard " + shard, dir / "out"), dir / "out",
                       {"--shard", "'" + shard + "'"});
  }
}

TEST(TrialsCliBadInput, BadMethods) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  ExpectFailsCleanly(TrialsArgs(scene, "--methods bogus", dir / "out"), dir / "out",
                     {"--methods", "'bogus'"});
  ExpectFailsCleanly(TrialsArgs(scene, "--methods context,bogus", dir / "out"), dir / "out",
                     {"--methods", "'bogus'"});
  ExpectFailsCleanly(TrialsArgs(scene, "--methods hand-off,context,hand-off", dir / "out"),
                     dir / "out", {"--methods", "'hand-off'", "twice"});
  ExpectFailsCleanly(TrialsArgs(scene, "--methods ''", dir / "out"), dir / "out",
                     {"--methods", "no method"});
}

TEST(TrialsCliBadInput, BadStartsAndDistances) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  const fs::path out = dir / "out";
  for (const std::string starts : {"0", "-3"}) {
    ExpectFailsCleanly("trials " + Quote(scene) + " --starts " + starts + " --out " + Quote(out),
                       out, {"starts"});
  }
  ExpectFailsCleanly("trials " + Quote(scene) + " --min-distance -1 --out " + Quote(out), out,
                     {"exit distance"});
  // No start 20 m from the exit of a 12 m ellipse: found once the sweep has
  // begun, on one process or in a worker.
  for (const std::string jobs : {"1", "2"}) {
    SCOPED_TRACE("--jobs " + jobs);
    ExpectFailsCleanly("trials " + Quote(scene) + " --starts 2 --min-distance 20 --jobs " + jobs +
                           " --out " + Quote(out),
                       out, {scene.string() + ": start ", "no free cell is 20"},
                       /*out_may_exist=*/true);
  }
}

TEST(TrialsCliBadInput, BadSolver) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir);
  ExpectFailsCleanly(TrialsArgs(scene, "--solver foo", dir / "out"), dir / "out",
                     {"--solver", "'foo'", "ipopt or structured"});
  const fs::path bad = dir / "bad.yaml";
  WriteText(bad, ReadText(scene) + "guidance: {solver: foo}\n");
  ExpectFailsCleanly(
      TrialsArgs(bad, "", dir / "out"), dir / "out",
      {bad.string() + ":5: 'guidance.solver' must be ipopt or structured (got 'foo')"});
}

std::string TwoRowCsv();

TEST(TrialsCliBadInput, BadMessinessRepeatResumeAndKeys) {
  const TempDir dir;
  const fs::path scene = WriteTinyScene(dir), out = dir / "out";
  ExpectFailsCleanly(TrialsArgs(scene, "--messiness medium", out), out,
                     {scene.string() + ": --messiness medium needs world.furniture"});
  ExpectFailsCleanly(TrialsArgs(scene, "--messiness zero,messy", out), out,
                     {"--messiness", "'messy'", "zero, medium or high"});
  ExpectFailsCleanly(TrialsArgs(scene, "--messiness zero,zero", out), out, {"twice"});
  ExpectFailsCleanly("trials " + Quote(scene) + " --repeat 2 --starts 3 --out " + Quote(out), out,
                     {"--repeat", "--starts"});
  ExpectFailsCleanly("trials " + Quote(scene) + " --repeat -2 --out " + Quote(out), out,
                     {"repeat"});
  ExpectFailsCleanly(TrialsArgs(scene, "--keys-dir " + Quote(dir.path()), out), out,
                     {"--keys-dir needs the key-file person (--human keys)"});
  ExpectFailsCleanly(TrialsArgs(scene, "--human keys --keys-dir " + Quote(dir / "nokeys"), out),
                     out, {"nokeys/context/tiny-zero-0.keys: no key file for trial 0"},
                     /*out_may_exist=*/true);
  // A stopped sweep's journal, without --resume: refused, nothing lost.
  fs::create_directories(out);
  WriteText(out / "results.partial.csv", "x\n");
  {
    const Output o = Evacsim(TrialsArgs(scene, "", out));
    EXPECT_NE(o.exit_code, 0);
    EXPECT_THAT(o.err, HasSubstr("results.partial.csv: a sweep was stopped here; --resume"));
    EXPECT_EQ(ReadText(out / "results.partial.csv"), "x\n");
  }
  // --resume over another sweep's journal: refused, the journal kept.
  fs::create_directories(out);
  const std::string other = TwoRowCsv();
  WriteText(out / "results.partial.csv", other);
  const Output o = Evacsim(TrialsArgs(scene, "--resume", out));
  EXPECT_NE(o.exit_code, 0);
  EXPECT_THAT(o.err,
              HasSubstr("trial 0 (s.yaml zero start 0 context seed 11) is not this sweep's"));
  EXPECT_EQ(ReadText(out / "results.partial.csv"), other);
}

// A results.csv with the header and two made-up rows.
std::string TwoRowCsv() {
  const std::string header =
      "trial,scene,messiness,method,start,seed,human_x,human_y,human_yaw,uav_x,uav_y,uav_yaw,"
      "exit_distance_m,reached,tmt_s,attention_rate,collisions,geodesic_m,tmt_ratio,"
      "mpc_median_ms,mpc_p95_ms,steps,solves,fallbacks,brakes,regrown,held_pairs,relaxed,"
      "forward_out_of_reach,stalled,solver,solver_fallbacks,deadlock_breaks\n";
  return header +
         "0,s.yaml,zero,context,0,11,-5,1,0,-3.5,1,0,8,1,7.3,1,0,8.2,0.89,6.9,9.7,73,73,0,0,0,0,0,"
         "0,"
         "0,structured,2,1\n"
         "1,s.yaml,zero,hand-off,0,11,-5,1,0,-3.5,1,0,8,1,9.5,,0,8.2,1.15,0,0,95,0,0,0,0,0,0,0,0,"
         "structured,0,0\n";
}

TEST(TrialsCliBadInput, MergeOfAFolderWithoutResults) {
  const TempDir dir;
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "good");
  WriteText(dir / "good" / "results.csv", TwoRowCsv());
  ExpectFailsCleanly(
      "merge " + Quote(dir / "good") + " " + Quote(dir / "empty") + " --out " + Quote(dir / "m"),
      dir / "m",
      {(dir / "empty" / "results.csv").string() + ": cannot read results: No such file"});
  ExpectFailsCleanly(
      "merge " + Quote(dir / "missing") + " --out " + Quote(dir / "m"), dir / "m",
      {(dir / "missing" / "results.csv").string() + ": cannot read results: No such file"});
  // The good folder alone merges.
  const Output o = Evacsim("merge " + Quote(dir / "good") + " --out " + Quote(dir / "m"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(ReadText(dir / "m" / "results.csv"), TwoRowCsv());
  // The solver columns come through into summary.json.
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "m" / "summary.json"));
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].at("solver"), "structured");
  EXPECT_EQ(summary[0].at("solver_fallbacks"), 2);
  EXPECT_EQ(summary[1].at("solver_fallbacks"), 0);
  EXPECT_EQ(summary[0].at("deadlock_breaks"), 1);
  EXPECT_EQ(summary[1].at("deadlock_breaks"), 0);
}

TEST(TrialsCliBadInput, MergeWithAMissingShard) {
  const TempDir dir;
  fs::create_directories(dir / "s0");
  std::string text = TwoRowCsv();  // trials 0 and 1: trial 1 becomes 2, so 1 is missing
  text.replace(text.find("\n1,s.yaml") + 1, 1, "2");
  WriteText(dir / "s0" / "results.csv", text);
  ExpectFailsCleanly("merge " + Quote(dir / "s0") + " --out " + Quote(dir / "m"), dir / "m",
                     {"trial 1 is in no shard given"});
}

TEST(TrialsCliBadInput, MergeOfTheSameShardTwice) {
  const TempDir dir;
  fs::create_directories(dir / "s0");
  WriteText(dir / "s0" / "results.csv", TwoRowCsv());
  ExpectFailsCleanly(
      "merge " + Quote(dir / "s0") + " " + Quote(dir / "s0") + " --out " + Quote(dir / "m"),
      dir / "m", {"trial 0 is in more than one shard"});
}

TEST(TrialsCliBadInput, MergeOfAMalformedResultsCsv) {
  const TempDir dir;
  fs::create_directories(dir / "good");
  WriteText(dir / "good" / "results.csv", TwoRowCsv());
  fs::create_directories(dir / "bad");
  const fs::path bad = dir / "bad" / "results.csv";
  std::string text = TwoRowCsv();
  text.replace(text.find(",9.5,"), 5, ",9.5s,");  // line 3
  WriteText(bad, text);
  ExpectFailsCleanly(
      "merge " + Quote(dir / "good") + " " + Quote(dir / "bad") + " --out " + Quote(dir / "m"),
      dir / "m", {bad.string() + ":3: ", "tmt_s", "'9.5s'"});
  // A short row, and a file that is not a results.csv at all.
  WriteText(bad, TwoRowCsv() + "4,s.yaml,zero,context,1\n");
  ExpectFailsCleanly("merge " + Quote(dir / "bad") + " --out " + Quote(dir / "m"), dir / "m",
                     {bad.string() + ":4: ", "expected 33 fields, got 5"});
  WriteText(bad, "t,x,y\n1,2,3\n");
  ExpectFailsCleanly("merge " + Quote(dir / "bad") + " --out " + Quote(dir / "m"), dir / "m",
                     {bad.string() + ":1: ", "not a results.csv"});
}

// ------------------------------------------------- evacsim run: bad scenes

// A 12 x 8 m map at 0.1 m: 0.2 m outer walls, a block at [5, 6] x [3, 5], and
// a closed room at [8, 11.5] x [5, 7.6] (free inside [8.3, 11.2] x [5.3, 7.3]).
void WriteRoomMap(const fs::path& yaml) {
  using evacsim::guidance::OccupancyGrid;
  OccupancyGrid g(120, 80, 0.1, Eigen::Vector2d::Zero(), OccupancyGrid::kFree);
  const auto fill = [&](double x0, double y0, double x1, double y1, std::uint8_t v) {
    evacsim::testing::FillBox(g, x0, y0, x1, y1, v);
  };
  fill(0.0, 0.0, 12.0, 8.0, OccupancyGrid::kOccupied);
  fill(0.2, 0.2, 11.8, 7.8, OccupancyGrid::kFree);
  fill(5.0, 3.0, 6.0, 5.0, OccupancyGrid::kOccupied);
  fill(8.0, 5.0, 11.5, 7.6, OccupancyGrid::kOccupied);
  fill(8.3, 5.3, 11.2, 7.3, OccupancyGrid::kFree);
  evacsim::engine::WritePgmMap(g, yaml);
}

// A scene on room.yaml: line 1 the world, 2 the goal, 4 the person, 5 the UAV.
std::string RoomScene(const std::string& goal = "10.0, 2.0",
                      const std::string& human = "1.5, 2.0, 0.0",
                      const std::string& uav = "3.0, 2.0, 0.0", const std::string& extra = "",
                      const std::string& map = "room.yaml") {
  return "world: {map: " + map + "}\ngoal: [" + goal + "]\nstart:\n  human: [" + human +
         "]\n  uav: [" + uav + "]\n" + extra;
}

class RunCliBadScene : public ::testing::Test {
 protected:
  void SetUp() override { WriteRoomMap(dir_ / "room.yaml"); }
  // Writes the scene and checks that `evacsim run` on it fails cleanly.
  void ExpectRunFails(const std::string& yaml, const std::vector<std::string>& needles) {
    const fs::path scene = dir_ / "scene.yaml";
    WriteText(scene, yaml);
    std::vector<std::string> with_file = {scene.string() + ":"};
    with_file.insert(with_file.end(), needles.begin(), needles.end());
    ExpectFailsCleanly("run " + Quote(scene) + " --out " + Quote(out()), out(), with_file);
  }
  fs::path out() const { return dir_ / "out"; }

  TempDir dir_;
};

TEST_F(RunCliBadScene, TheBaseSceneIsValid) {
  // So that each failure below is down to the one thing changed.
  WriteText(dir_ / "scene.yaml", RoomScene());
  EXPECT_NO_THROW(evacsim::engine::LoadScene(dir_ / "scene.yaml"));
  WriteText(dir_ / "scene.yaml", RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0",
                                           "human: {speed: 1.2, fov_deg: 120}\n"));
  EXPECT_NO_THROW(evacsim::engine::LoadScene(dir_ / "scene.yaml"));
}

TEST_F(RunCliBadScene, MissingMap) {
  ExpectRunFails(RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0", "", "nowhere.yaml"),
                 {":1: world.map: ", (dir_ / "nowhere.yaml").string(), "cannot read"});
}

TEST_F(RunCliBadScene, StartInsideAnObstacle) {
  ExpectRunFails(RoomScene("10.0, 2.0", "5.5, 4.0, 0.0"),
                 {":4: start.human: ", "(5.5, 4) is inside an obstacle"});
  ExpectRunFails(RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "5.5, 4.0, 0.0"),
                 {":5: start.uav: ", "(5.5, 4) is inside an obstacle"});
  // On the outer wall, and off the map.
  ExpectRunFails(RoomScene("10.0, 2.0", "0.05, 2.0, 0.0"), {":4: ", "inside an obstacle"});
  ExpectRunFails(RoomScene("10.0, 2.0", "-3.0, 2.0, 0.0"), {":4: ", "outside the map"});
}

TEST_F(RunCliBadScene, ExitInsideAnObstacle) {
  ExpectRunFails(RoomScene("5.5, 4.0"), {":2: ", "goal (5.5, 4) is inside an obstacle"});
  ExpectRunFails(RoomScene("13.0, 2.0"), {":2: ", "goal (13, 2) is outside the map"});
}

TEST_F(RunCliBadScene, UnreachableExit) {
  // Inside the closed room.
  ExpectRunFails(RoomScene("9.75, 6.3"), {":2: ", "goal (9.75, 6.3) cannot be reached"});
  // Between two ellipses that do not overlap.
  ExpectRunFails(
      "world: {ellipses: [{center: [0, 0], axes: [5, 3]}, {center: [20, 0], axes: [5, 3]}]}\n"
      "goal: [20, 0]\n"
      "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n",
      {":2: goal (20, 0) cannot be reached"});
}

TEST_F(RunCliBadScene, StartOutsideAnEllipseWorld) {
  ExpectRunFails(
      "world: {ellipses: [{center: [0, 0], axes: [5, 3]}]}\n"
      "goal: [3, 0]\n"
      "start:\n  human: [-2, 4, 0]\n  uav: [-0.5, 0, 0]\n",
      {":4: start.human (-2, 4) is outside the free space"});
}

TEST_F(RunCliBadScene, NegativeSpeedOrFieldOfView) {
  ExpectRunFails(RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0", "human: {speed: -1}\n"),
                 {":6: 'human.speed' must be >= 0 (got '-1')"});
  ExpectRunFails(
      RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0", "human: {fov_deg: -90}\n"),
      {":6: 'human.fov_deg' must be in (0, 360] (got '-90')"});
  ExpectRunFails(RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0", "human: {fov_deg: 0}\n"),
                 {":6: 'human.fov_deg'"});
  ExpectRunFails(RoomScene("10.0, 2.0", "1.5, 2.0, 0.0", "3.0, 2.0, 0.0", "human: {range: -2}\n"),
                 {":6: 'human.range'"});
}

TEST_F(RunCliBadScene, OutputFolderThatIsAFile) {
  // (An --out under a regular file is Cli.UnwritableOutputFolderFailsBeforeTheRun.)
  WriteText(dir_ / "scene.yaml", RoomScene());
  WriteText(dir_ / "taken", "x");
  const Output o = Evacsim("run " + Quote(dir_ / "scene.yaml") + " --out " + Quote(dir_ / "taken"));
  EXPECT_NE(o.exit_code, 0);
  const std::vector<std::string> lines = Lines(o.err);
  ASSERT_EQ(lines.size(), 1u) << o.err;
  EXPECT_THAT(lines[0], StartsWith("evacsim: "));
  EXPECT_THAT(lines[0], HasSubstr("'" + (dir_ / "taken").string() + "'"));
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_EQ(ReadText(dir_ / "taken"), "x");
  EXPECT_EQ(ListDir(dir_.path()),
            (std::vector<std::string>{"room.pgm", "room.yaml", "scene.yaml", "taken"}));
}

}  // namespace
