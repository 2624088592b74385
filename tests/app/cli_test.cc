// Smoke tests of the evacsim command line: the real binary, run in a shell.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/sim/solver_kind.h"
#include "tests/app/run_evacsim.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using evacsim::testing::Evacsim;
using evacsim::testing::Lines;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::RunCommand;
using evacsim::testing::TempDir;

TEST(Cli, HelpPrintsUsageAndExitsZero) {
  const Output o = Evacsim("--help");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("Usage:"));
  EXPECT_THAT(o.out, HasSubstr("run"));
  EXPECT_THAT(o.out, HasSubstr("bench"));
}

TEST(Cli, RunHelpShowsTheDefaults) {
  const Output o = Evacsim("run --help");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("Usage:"));
  EXPECT_THAT(o.out, HasSubstr("=scenes/simple.yaml"));
  EXPECT_THAT(o.out, HasSubstr("--video"));
  EXPECT_THAT(o.out, HasSubstr("--out TEXT=out"));
  EXPECT_THAT(o.out, HasSubstr("--seed"));
  EXPECT_THAT(o.out, HasSubstr("--method"));
  EXPECT_THAT(o.out, HasSubstr("--solver"));
}

// A failure is one line on stderr, starting "evacsim: ".
void ExpectOneLineError(const Output& o) {
  EXPECT_NE(o.exit_code, 0);
  const std::vector<std::string> lines = Lines(o.err);
  ASSERT_EQ(lines.size(), 1u) << o.err;
  EXPECT_THAT(lines[0], StartsWith("evacsim: "));
}

TEST(Cli, UnknownFlagFailsWithOneLine) {
  const Output o = Evacsim("run --speeed 3");
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr("--speeed"));
}

TEST(Cli, UnknownSubcommandFailsWithOneLine) {
  ExpectOneLineError(Evacsim("fly"));
  ExpectOneLineError(Evacsim(""));
}

TEST(Cli, BadMethodFailsWithOneLine) {
  const Output o = Evacsim("run --method greedy");
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr("greedy"));
}

TEST(Cli, RunOnTheDefaultSceneWritesTrajectoryPictureAndSummary) {
  const TempDir dir;
  const fs::path out = dir / "run1";
  const Output o = Evacsim("run --out " + Quote(out.string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("evacsim run: scene scenes/simple.yaml seed 1"));

  const std::vector<std::string> csv = Lines(ReadText(out / "trajectory.csv"));
  ASSERT_GT(csv.size(), 100u);
  EXPECT_EQ(csv[0],
            "t,human_x,human_y,human_z,human_yaw,uav_x,uav_y,uav_z,uav_theta,uav_v,uav_omega,"
            "visible,goal_index,solve_status,solve_ms,iterations");

  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(summary.at("scene"), "scenes/simple.yaml");
  EXPECT_EQ(summary.at("method"), "context");
  EXPECT_EQ(summary.at("solver"), evacsim::engine::ToString(evacsim::engine::kDefaultSolver));
  EXPECT_EQ(summary.at("seed"), 1);
  EXPECT_EQ(summary.at("reached"), true);
  EXPECT_GT(summary.at("attention_rate").get<double>(), 0.8);
  EXPECT_EQ(summary.at("collisions"), 0);
  EXPECT_EQ(summary.at("steps").get<size_t>(), csv.size() - 1);
  // The office's exit is 56 m away as the crow flies; the corridors make the
  // walk longer, and no walk beats the geodesic at 1 m/s (less the 1 m exit
  // radius).
  const double geodesic = summary.at("geodesic_m").get<double>();
  EXPECT_GT(geodesic, 56.0);
  EXPECT_LT(geodesic, 80.0);
  EXPECT_NEAR(summary.at("tmt_ratio").get<double>(), summary.at("tmt_s").get<double>() / geodesic,
              1e-9);
  EXPECT_GT(summary.at("tmt_ratio").get<double>(), (geodesic - 1.0) / geodesic);
  for (const char* key : {"tmt_s", "mpc_median_ms", "mpc_p95_ms", "solves", "fallbacks", "brakes",
                          "regrown", "held_pairs", "relaxed", "forward_out_of_reach", "stalled",
                          "solver_fallbacks", "deadlock_breaks"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(ReadText(out / "trajectory.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  // The last line of stdout is the same summary, on one line.
  const std::vector<std::string> lines = Lines(o.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(nlohmann::json::parse(lines.back()), summary);
  // Nothing but the two files (no temporaries) is left.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"summary.json", "trajectory.csv", "trajectory.png"}));
}

// A short scene in a temp folder, for the flags and the failures.
std::string WriteShortScene(const TempDir& dir, const std::string& extra = "") {
  const fs::path path = dir / "short.yaml";
  std::ofstream(path) << "world: {ellipses: [{center: [0, 0], axes: [6, 3]}]}\n"
                         "goal: [3, 0]\n"
                         "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n"
                         "sim: {max_time: 30, seed: 3}\n"
                      << extra;
  return path.string();
}

TEST(Cli, SeedAndMethodFlagsOverrideTheScene) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  const fs::path out = dir / "o";
  const Output o = Evacsim("run " + Quote(scene) + " --seed 42 --method no-context --out " +
                           Quote(out.string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("seed 42"));
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(summary.at("seed"), 42);
  EXPECT_EQ(summary.at("method"), "no-context");
  EXPECT_EQ(summary.at("scene"), scene);
  // Without the flags the scene's own values hold.
  const Output o2 = Evacsim("run " + Quote(scene) + " --out " + Quote(out.string()));
  ASSERT_EQ(o2.exit_code, 0) << o2.err;
  const nlohmann::json summary2 = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(summary2.at("seed"), 3);
  EXPECT_EQ(summary2.at("method"), "context");
}

TEST(Cli, SolverFlagAndSceneKeyChooseTheBackend) {
  const TempDir dir;
  const fs::path out = dir / "o";
  const auto run = [&](const std::string& scene, const std::string& flags) {
    const Output o = Evacsim("run " + Quote(scene) + " " + flags + " --out " + Quote(out.string()));
    EXPECT_EQ(o.exit_code, 0) << o.err;
    const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
    EXPECT_EQ(nlohmann::json::parse(Lines(o.out).back()), summary);
    EXPECT_EQ(summary.at("reached"), true) << flags;
    EXPECT_LE(summary.at("solver_fallbacks").get<int>(), summary.at("solves").get<int>());
    const std::string solver = summary.at("solver");
    EXPECT_THAT(o.err, HasSubstr("solver " + solver));
    EXPECT_THAT(o.out, HasSubstr("mpc (" + solver + "): "));
    EXPECT_THAT(o.out, HasSubstr(" solver fallbacks, 0 deadlock breaks)"));
    return summary;
  };
  const std::string plain = WriteShortScene(dir);
  EXPECT_EQ(run(plain, "").at("solver"),
            evacsim::engine::ToString(evacsim::engine::kDefaultSolver));
  const nlohmann::json ipopt = run(plain, "--solver ipopt");
  EXPECT_EQ(ipopt.at("solver"), "ipopt");
  EXPECT_EQ(ipopt.at("solver_fallbacks"), 0);  // Ipopt alone has no fallback
  EXPECT_EQ(run(plain, "--solver structured").at("solver"), "structured");
  // The scene's key, and the flag over it.
  const TempDir other;
  const std::string structured = WriteShortScene(other, "guidance: {solver: structured}\n");
  EXPECT_EQ(run(structured, "").at("solver"), "structured");
  EXPECT_EQ(run(structured, "--solver ipopt").at("solver"), "ipopt");
}

TEST(Cli, BadSolverFailsWithOneLine) {
  const Output o = Evacsim("run --solver foo");
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr("--solver: must be ipopt or structured (got 'foo')"));
  EXPECT_TRUE(o.out.empty()) << o.out;
  const TempDir dir;
  const std::string scene = WriteShortScene(dir, "guidance: {solver: foo}\n");
  const Output bad = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "o").string()));
  ExpectOneLineError(bad);
  EXPECT_THAT(bad.err,
              HasSubstr(scene + ":5: 'guidance.solver' must be ipopt or structured (got 'foo')"));
  EXPECT_FALSE(fs::exists(dir / "o"));
  for (const std::string args : {"bench mpc --solver foo", "bench trials --solver foo",
                                 "trials scenes/simple.yaml --solver foo"}) {
    SCOPED_TRACE(args);
    const Output b = Evacsim(args);
    ExpectOneLineError(b);
    EXPECT_THAT(b.err, HasSubstr("'foo'"));
    EXPECT_TRUE(b.out.empty()) << b.out;
  }
  // --compare replays the structured solver's loop: another loop is refused.
  const Output compare = Evacsim("bench mpc --compare --solver ipopt");
  ExpectOneLineError(compare);
  EXPECT_THAT(compare.err, HasSubstr("--compare"));
  EXPECT_TRUE(compare.out.empty()) << compare.out;
}

// Numbers the command line once took silently (issue 17): a seed of -1 or
// 2^64 (wrapped round), negative jobs, and benchmark counts of 0 or below
// (bench map --repeats 0 crashed).
TEST(Cli, SeedsJobsAndBenchmarkCountsOutOfRangeFailWithOneLine) {
  const TempDir dir;
  const std::string out = " --out " + Quote((dir / "o").string());
  const std::pair<std::string, std::string> cases[] = {
      {"run --seed -1" + out,
       "--seed: must be an integer from 0 to 18446744073709551615 (got '-1')"},
      {"run --seed 18446744073709551616" + out, "(got '18446744073709551616')"},
      {"run --seed +3" + out, "(got '+3')"},
      {"bench mpc --seed -5", "--seed: must be an integer"},
      {"bench map --seed 1e3", "--seed: must be an integer"},
      {"bench world --seed -1", "--seed: must be an integer"},
      {"bench detect --seed x", "--seed: must be an integer"},
      {"bench trial3d --seed -1", "--seed: must be an integer"},
      {"bench map --repeats 0", "--repeats: Value 0 not in range 1 to 1000"},
      {"bench map --queries -1", "--queries: Value -1 not in range"},
      {"bench trials --jobs 0", "--jobs: Value 0 not in range 1 to 256"},
      {"trials scenes/simple.yaml --jobs -1" + out, "--jobs: Value -1 not in range 0 to 256"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const Output o = Evacsim(args);
    ExpectOneLineError(o);
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_THAT(o.err, HasSubstr(message));
    EXPECT_TRUE(o.out.empty()) << o.out;
  }
  EXPECT_FALSE(fs::exists(dir / "o"));
  // The largest seed is a seed.
  const std::string scene = WriteShortScene(dir, "");
  const Output big = Evacsim("run " + Quote(scene) + " --seed 18446744073709551615" + out);
  EXPECT_EQ(big.exit_code, 0) << big.err;
}

// A value of a megabyte, or a key of YAML's longest, is quoted cut short, its control bytes
// escaped: the message stays one short line (issue 17 found 1 MB of stderr).
TEST(Cli, AHugeValueOrKeyInASceneIsQuotedShort) {
  const TempDir dir;
  const std::string huge(1 << 20, 'x');
  for (const std::string extra :
       {"guidance: {method: " + huge + "}\n",
        "guidance: {" + std::string(1000, 'k') + ": 1}\n",  // YAML's longest key
        "guidance: {method: \"a\\tb\\u0001" + huge + "\"}\n", "human: {speed: " + huge + "}\n"}) {
    const std::string scene = WriteShortScene(dir, extra);
    const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "o").string()));
    ExpectOneLineError(o);
    EXPECT_THAT(o.err, HasSubstr(scene + ":5: "));
    ASSERT_LT(o.err.size(), 400u) << o.err.substr(0, 400);
    EXPECT_THAT(o.err, HasSubstr("..."));
    EXPECT_FALSE(fs::exists(dir / "o"));
  }
}

// Inputs that would be read without end or take gigabytes (issue 17):
// /dev/zero, a FIFO with no writer, a sparse file over kMaxInputFileBytes.
// Each is refused at once, before any byte is read into memory.
TEST(Cli, InputsThatAreNotRegularFilesOrTooLargeAreRefusedAtOnce) {
  const TempDir dir;
  const fs::path fifo = dir / "scene.fifo", sparse = dir / "sparse.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  { std::ofstream(sparse) << "x"; }
  fs::resize_file(sparse, 1LL << 31);  // 2 GiB, no block written
  fs::create_directories(dir / "shard");
  fs::create_symlink("/dev/zero", dir / "shard" / "results.csv");
  const std::string map = (dir / "zero_map.yaml").string();
  std::ofstream(map) << "image: /dev/zero\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string out = " --out " + Quote((dir / "o").string());
  const std::pair<std::string, std::string> cases[] = {
      {"run /dev/zero" + out, "/dev/zero: cannot read scene: not a regular file"},
      {"run " + Quote(fifo.string()) + out,
       fifo.string() + ": cannot read scene: not a regular file"},
      {"run " + Quote(sparse.string()) + out,
       sparse.string() + ": cannot read scene: it has 2147483648 bytes or more, over the limit of "
                         "1073741824 (kMaxInputFileBytes)"},
      {"merge " + Quote((dir / "shard").string()) + out,
       "results.csv: cannot read results: not a regular file"},
      {"map " + Quote(map) + out, "/dev/zero: cannot read image: not a regular file"},
      {"run " + Quote(WriteShortScene(dir, "human: {model: keys, keys_file: /dev/zero}\n")) + out,
       "/dev/zero: cannot read key file: not a regular file"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const Output o =
        evacsim::testing::RunCommand("timeout 20 " + Quote(EVACSIM_BINARY) + " " + args);
    ExpectOneLineError(o);
    EXPECT_EQ(o.exit_code, 1);
    EXPECT_THAT(o.err, HasSubstr(message));
    EXPECT_FALSE(fs::exists(dir / "o"));
  }
}

TEST(Cli, HandoffRunsWithoutAGuideAndHasNoAttentionRate) {
  const TempDir dir;
  const fs::path out = dir / "o";
  const Output o =
      Evacsim("run scenes/open_area.yaml --method hand-off --out " + Quote(out.string()));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(summary.at("method"), "hand-off");
  EXPECT_EQ(summary.at("reached"), true);
  EXPECT_TRUE(summary.at("attention_rate").is_null());
  EXPECT_EQ(summary.at("solves"), 0);
  // 29 m of path at 1 m/s with noise: about half a minute.
  EXPECT_GT(summary.at("tmt_s").get<double>(), 20.0);
  EXPECT_LT(summary.at("tmt_s").get<double>(), 60.0);
}

// ffprobe's count of the video frames of `file`, or -1.
int VideoFrames(const fs::path& file) {
  const Output o = RunCommand(
      "ffprobe -v error -count_frames -select_streams v:0 "
      "-show_entries stream=nb_read_frames,codec_name -of csv=p=0 " +
      Quote(file.string()));
  if (o.exit_code != 0) return -1;
  EXPECT_THAT(o.out, HasSubstr("h264"));
  const size_t comma = o.out.find(',');
  return comma == std::string::npos ? -1 : std::stoi(o.out.substr(comma + 1));
}

TEST(Cli, VideoHasOneFrameAStep) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  const fs::path out = dir / "o";
  const fs::path video = dir / "videos" / "run.mp4";  // its folder is made
  const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote(out.string()) + " --video " +
                           Quote(video.string()) + " --video-size 320");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  EXPECT_EQ(VideoFrames(video), summary.at("steps").get<int>());
  // No temporary is left beside it.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(video.parent_path())) {
    names.push_back(e.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"run.mp4"});
}

TEST(Cli, VideoThatCannotBeWrittenFailsAndLeavesNothing) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  const fs::path out = dir / "o";
  // A folder where the file should be: refused before the run.
  fs::create_directories(dir / "v" / "run.mp4");
  const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote(out.string()) + " --video " +
                           Quote((dir / "v" / "run.mp4").string()));
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr("run.mp4: is a folder"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const Output bad = Evacsim("run " + Quote(scene) + " --video-speed 0 --out " +
                             Quote(out.string()) + " --video " + Quote((dir / "x.mp4").string()));
  ExpectOneLineError(bad);
  EXPECT_THAT(bad.err, HasSubstr("video speed"));
  // Without OpenCV's FFmpeg backend (disabled here as a build without it
  // would lack it) the run fails at the video, after the progress line, and
  // writes none of its files.
  const Output no_ffmpeg = RunCommand("OPENCV_VIDEOIO_PRIORITY_FFMPEG=0 " + Quote(EVACSIM_BINARY) +
                                      " run " + Quote(scene) + " --out " + Quote(out.string()) +
                                      " --video " + Quote((dir / "y.mp4").string()));
  EXPECT_NE(no_ffmpeg.exit_code, 0);
  const std::vector<std::string> lines = Lines(no_ffmpeg.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_THAT(lines.back(), StartsWith("evacsim: "));
  EXPECT_THAT(lines.back(), HasSubstr("y.mp4: cannot write H.264 MP4 video"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"o", "short.yaml", "v"}));
}

TEST(Cli, BenchTrialsPrintsItsThroughputAsJson) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  const Output o =
      Evacsim("bench trials " + Quote(scene) + " --starts 1 --jobs 2 --min-distance 2");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::vector<std::string> lines = Lines(o.out);
  ASSERT_FALSE(lines.empty());
  const nlohmann::json j = nlohmann::json::parse(lines.back());
  EXPECT_EQ(j.at("trials"), 3);  // one start, three methods
  EXPECT_EQ(j.at("jobs"), 2);
  EXPECT_GT(j.at("wall_s").get<double>(), 0.0);
  EXPECT_NEAR(j.at("trials_per_minute").get<double>(), 60.0 * 3 / j.at("wall_s").get<double>(),
              1e-9);
  EXPECT_NEAR(j.at("full_sweep_min").get<double>(), 360.0 / j.at("trials_per_minute").get<double>(),
              1e-9);
}

TEST(Cli, BenchTrialsTakesTheSolver) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  const auto bench = [&](const std::string& solver) {
    const Output o = Evacsim("bench trials " + Quote(scene) +
                             " --starts 1 --jobs 1 --min-distance 2 --solver " + solver);
    EXPECT_EQ(o.exit_code, 0) << o.err;
    const std::vector<std::string> lines = Lines(o.out);
    return lines.empty() ? nlohmann::json() : nlohmann::json::parse(lines.back(), nullptr, false);
  };
  const nlohmann::json structured = bench("structured");
  EXPECT_EQ(structured.value("solver", ""), "structured");
  EXPECT_EQ(structured.value("trials", 0), 3);
  EXPECT_TRUE(structured.contains("solver_fallbacks")) << structured;
  // Ipopt alone has no solver to fall back on.
  const nlohmann::json ipopt = bench("ipopt");
  EXPECT_EQ(ipopt.value("solver", ""), "ipopt");
  EXPECT_EQ(ipopt.value("solver_fallbacks", -1), 0);
}

// The bench's JSON figures of one backend.
void ExpectSolverFigures(const nlohmann::json& f, int solves) {
  for (const char* key : {"median_ms", "p95_ms", "p99_ms", "max_ms", "mean_iterations"}) {
    ASSERT_TRUE(f.contains(key)) << key;
  }
  // Solves take time and iterations, and the percentiles are in order.
  EXPECT_GT(f.at("median_ms").get<double>(), 0.0);
  EXPECT_GT(f.at("mean_iterations").get<double>(), 0.0);
  EXPECT_LE(f.at("median_ms").get<double>(), f.at("p95_ms").get<double>());
  EXPECT_LE(f.at("p95_ms").get<double>(), f.at("p99_ms").get<double>());
  EXPECT_LE(f.at("p99_ms").get<double>(), f.at("max_ms").get<double>());
  int counted = 0;
  for (const auto& [status, n] : f.at("statuses").items()) counted += n.get<int>();
  EXPECT_EQ(counted, solves);
  const int usable = f.at("statuses").value("success", 0) + f.at("statuses").value("acceptable", 0);
  EXPECT_EQ(f.at("failures").get<int>(), solves - usable);
}

TEST(Cli, BenchMpcRunsTheChosenSolver) {
  const Output o = Evacsim("bench mpc --solver structured --no-cold");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(Lines(o.out).back());
  EXPECT_EQ(j.at("bench"), "mpc");
  EXPECT_EQ(j.at("solver"), "structured");
  EXPECT_EQ(j.at("reached"), true);
  const int solves = j.at("solves").get<int>();
  EXPECT_GT(solves, 500);
  ExpectSolverFigures(j, solves);
  EXPECT_FALSE(j.contains("speedup"));  // no --compare
  EXPECT_THAT(o.err, HasSubstr("solver structured"));
}

TEST(Cli, BenchMpcCompareReplaysTheLoopWithBothSolvers) {
  const Output o = Evacsim("bench mpc --compare");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::vector<std::string> lines = Lines(o.out);
  ASSERT_EQ(lines.size(), 1u) << o.out;  // the JSON object alone
  const nlohmann::json j = nlohmann::json::parse(lines.back());
  EXPECT_EQ(j.at("solver"), "structured");  // the closed loop's
  const int solves = j.at("solves").get<int>();
  EXPECT_GT(solves, 500);
  ExpectSolverFigures(j.at("structured"), solves);
  ExpectSolverFigures(j.at("ipopt"), solves);
  EXPECT_NEAR(j.at("speedup").get<double>(),
              j.at("ipopt").at("median_ms").get<double>() /
                  j.at("structured").at("median_ms").get<double>(),
              1e-9);
  const int compared = j.at("compared").get<int>();
  EXPECT_GT(compared, 0);
  EXPECT_LE(compared, solves);
  // A disagreement is a solve beyond 1e-3 in the first control or 1e-4 in
  // the cost: the largest differences say whether there is one.
  const int disagreements = j.at("disagreements").get<int>();
  EXPECT_LE(disagreements, compared);
  EXPECT_EQ(disagreements > 0, j.at("max_control_diff").get<double>() > 1e-3 ||
                                   j.at("max_objective_rel_diff").get<double>() > 1e-4)
      << j.dump();
  // The existing figures are all still there.
  for (const char* key : {"seed", "median_ms", "p99_ms", "failures", "fallbacks", "cold_retries",
                          "ellipse_switches", "reached", "cold_median_ms", "cold_failures"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(Cli, SceneWithAnUnknownKeyFailsAndWritesNothing) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir, "human: {speeed: 2}\n");
  const fs::path out = dir / "o";
  const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote(out.string()));
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr(scene + ":5: unknown key 'speeed' in 'human'"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(o.out.empty()) << o.out;
}

TEST(Cli, MissingSceneFailsNamingIt) {
  const TempDir dir;
  const std::string scene = (dir / "nowhere.yaml").string();
  const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote((dir / "o").string()));
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr(scene + ": cannot read scene: No such file"));
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(Cli, UnwritableOutputFolderFailsBeforeTheRun) {
  const TempDir dir;
  const std::string scene = WriteShortScene(dir);
  std::ofstream(dir / "somefile") << "x";
  const std::string out = (dir / "somefile/out").string();
  const Output o = Evacsim("run " + Quote(scene) + " --out " + Quote(out));
  ExpectOneLineError(o);
  EXPECT_THAT(o.err, HasSubstr("'" + out + "'"));
  EXPECT_TRUE(o.out.empty()) << o.out;  // no run, no summary
}

}  // namespace
