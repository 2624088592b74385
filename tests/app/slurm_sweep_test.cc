// Tests of the Slurm batch scripts (app/slurm): their one-line errors, and a
// sweep submitted with submit.sh to a real single-node Slurm that the test
// starts and stops (tests/app/slurm_cluster.h), whose merged rows are a
// single run's, and one whose failed shards cancel the merge. Label `slurm`
// (suites named Slurm*); the cluster tests skip, saying why, where Slurm is
// not installed or the test is not root.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/app/run_evacsim.h"
#include "tests/app/slurm_cluster.h"
#include "tests/app/sweep_rows.h"
#include "tests/temp_dir.h"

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
using evacsim::testing::SlurmCluster;
using evacsim::testing::TempDir;
using evacsim::testing::TrialNumbers;
using evacsim::testing::WithoutTiming;

// Exits 2 with one line on stderr starting with `start`, and writes nothing.
void ExpectOneLineError(const Output& o, const std::string& start, const fs::path& out) {
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_EQ(Lines(o.err).size(), 1u) << o.err;
  EXPECT_THAT(o.err, StartsWith(start));
  EXPECT_EQ(o.out, "");
  EXPECT_FALSE(fs::exists(out)) << out;
}

// Without Slurm: each script's bad command lines. The array task's
// variables are unset or set on the command line, whatever the caller's.
TEST(SlurmScripts, FailInOneLineOnBadArguments) {
  const TempDir dir;
  const fs::path out = dir / "out";
  const std::string o = Quote(out);
  const std::string bin = "EVACSIM=" + Quote(fs::path(EVACSIM_BINARY)) + " ";
  const std::string no_array = "env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT ";

  ExpectOneLineError(RunCommand(bin + "app/slurm/submit.sh"), "submit.sh: usage: ", out);
  ExpectOneLineError(RunCommand(bin + "app/slurm/submit.sh " + o), "submit.sh: usage: ", out);
  ExpectOneLineError(RunCommand(bin + "app/slurm/submit.sh " + o + " -- --starts 2"),
                     "submit.sh: no scene given", out);
  ExpectOneLineError(RunCommand(bin + "app/slurm/submit.sh " + o + " scenes/absent.yaml"),
                     "submit.sh: no scene file scenes/absent.yaml", out);
  ExpectOneLineError(
      RunCommand(bin + "app/slurm/submit.sh --shards 0 " + o + " scenes/simple.yaml"),
      "submit.sh: --shards must be a positive integer (got '0')", out);
  ExpectOneLineError(
      RunCommand(bin + "app/slurm/submit.sh --cpus-per-task x " + o + " scenes/simple.yaml"),
      "submit.sh: --cpus-per-task must be a positive integer (got 'x')", out);
  ExpectOneLineError(RunCommand(bin + "app/slurm/submit.sh --nodes 2 " + o + " scenes/simple.yaml"),
                     "submit.sh: unknown option --nodes", out);
  ExpectOneLineError(
      RunCommand("EVACSIM=/nonexistent/evacsim app/slurm/submit.sh " + o + " scenes/simple.yaml"),
      "submit.sh: no evacsim binary at /nonexistent/evacsim (build it, or set EVACSIM)", out);

  ExpectOneLineError(
      RunCommand(no_array + bin + "app/slurm/sweep.sbatch " + o + " scenes/simple.yaml"),
      "sweep.sbatch: not a job array task", out);
  const std::string task = "SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_ID=";
  ExpectOneLineError(
      RunCommand(task + "3 " + bin + "app/slurm/sweep.sbatch " + o + " scenes/simple.yaml"),
      "sweep.sbatch: task 3 of an array of 3: the task ids must be 0..2 (--array=0-2)", out);
  ExpectOneLineError(RunCommand(task + "0 " + bin + "app/slurm/sweep.sbatch " + o),
                     "sweep.sbatch: usage: ", out);
  ExpectOneLineError(
      RunCommand(task + "0 " + bin + "app/slurm/sweep.sbatch " + o + " -- --starts 2"),
      "sweep.sbatch: no scene given", out);
  ExpectOneLineError(RunCommand(task + "0 EVACSIM=/nonexistent/evacsim app/slurm/sweep.sbatch " +
                                o + " scenes/simple.yaml"),
                     "sweep.sbatch: no evacsim binary at /nonexistent/evacsim", out);

  ExpectOneLineError(RunCommand(bin + "app/slurm/merge.sbatch"), "merge.sbatch: usage: ", out);
  ExpectOneLineError(RunCommand(bin + "app/slurm/merge.sbatch " + o + " 0"),
                     "merge.sbatch: the shard count must be a positive integer (got '0')", out);
}

class SlurmSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why_not = SlurmCluster::WhyNot();
    if (!why_not.empty()) GTEST_SKIP() << why_not;
    const std::string error = cluster_.Start();
    ASSERT_EQ(error, "") << error;
  }
  void TearDown() override { cluster_.Stop(); }

  // The state of job `id` (COMPLETED, FAILED, ...), once it has ended or
  // `seconds` have passed.
  std::string WaitForJob(const std::string& id, double seconds) {
    const std::set<std::string> active = {"PENDING",   "RUNNING",  "CONFIGURING", "COMPLETING",
                                          "SUSPENDED", "REQUEUED", "RESIZING"};
    std::string state;
    SlurmCluster::WaitFor(
        [&] {
          const Output o = RunCommand("timeout 10 scontrol show job -o " + id);
          std::smatch m;
          state = std::regex_search(o.out, m, std::regex("JobState=([A-Z_]+)")) ? m[1].str() : "";
          return o.exit_code == 0 && !state.empty() && active.count(state) == 0;
        },
        seconds);
    return state;
  }

  // The jobs' logs under OUT/logs, for a failure message.
  static std::string JobLogs(const fs::path& out) {
    std::string text;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(out / "logs", ec)) {
      text += "\n--- " + entry.path().filename().string() + "\n" +
              SlurmCluster::Tail(ReadText(entry.path()), 3000);
    }
    return text;
  }

  SlurmCluster cluster_;
};

// Three shards of four trials (two, one and one), the merge after them, and
// the same sweep in one run alongside.
TEST_F(SlurmSweep, TheJobArrayAndItsMergeGiveTheSingleRunsRows) {
  const fs::path out = cluster_.dir() / "sweep", single = cluster_.dir() / "single";
  const std::string sweep = "scenes/simple.yaml";
  const std::string options = "--methods context,no-context --starts 2";
  const Output submit = RunCommand("EVACSIM=" + Quote(fs::path(EVACSIM_BINARY)) +
                                   " timeout 60 app/slurm/submit.sh --shards 3 " + Quote(out) +
                                   " " + sweep + " -- " + options);
  ASSERT_EQ(submit.exit_code, 0) << submit.err << cluster_.Logs();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submit.out, m, std::regex("sweep job array ([0-9]+): 3 shards")))
      << submit.out;
  const std::string array = m[1];
  ASSERT_TRUE(std::regex_search(submit.out, m, std::regex("\nmerge job ([0-9]+): after the array")))
      << submit.out;
  const std::string merge = m[1];

  const Output one =
      Evacsim("trials " + sweep + " " + options + " --jobs 1 --out " + Quote(single));
  ASSERT_EQ(one.exit_code, 0) << one.err;

  const std::string state = WaitForJob(merge, 300);
  ASSERT_EQ(state, "COMPLETED") << "merge job " << merge << JobLogs(out) << cluster_.Logs();
  for (int task = 0; task < 3; ++task) {
    const std::string log =
        ReadText(out / "logs" / ("sweep-" + array + "_" + std::to_string(task) + ".out"));
    EXPECT_THAT(log, HasSubstr("shard " + std::to_string(task) + "/3")) << log;
  }
  EXPECT_THAT(ReadText(out / "logs" / ("merge-" + merge + ".out")),
              HasSubstr("merged 4 trials from 3 folders into " + out.string()));

  // Each task ran its shard: trial t in shard t mod 3.
  EXPECT_EQ(TrialNumbers(ReadText(out / "shard0" / "results.csv")), (std::vector<int>{0, 3}));
  EXPECT_EQ(TrialNumbers(ReadText(out / "shard1" / "results.csv")), (std::vector<int>{1}));
  EXPECT_EQ(TrialNumbers(ReadText(out / "shard2" / "results.csv")), (std::vector<int>{2}));

  // Merged, they are the single run but for the measured solve times.
  const std::string csv = ReadText(out / "results.csv");
  EXPECT_EQ(Lines(csv).size(), 5u) << csv;
  EXPECT_EQ(WithoutTiming(csv), WithoutTiming(ReadText(single / "results.csv")));
  EXPECT_EQ(ReadText(out / "summary.json"), ReadText(single / "summary.json"));
  EXPECT_EQ(ReadText(out / "table.md"), ReadText(single / "table.md"));
  EXPECT_THAT(ReadText(out / "table.md"), HasSubstr("| simple | no-context | 2 | 2/2 |"));
}

// A shard that fails (here every one: an unknown method) cancels the merge
// job rather than leaving it pending for good, and nothing is merged.
TEST_F(SlurmSweep, AFailedShardCancelsTheMerge) {
  const fs::path out = cluster_.dir() / "sweep";
  const Output submit = RunCommand("EVACSIM=" + Quote(fs::path(EVACSIM_BINARY)) +
                                   " timeout 60 app/slurm/submit.sh --shards 2 " + Quote(out) +
                                   " scenes/simple.yaml -- --methods bogus --starts 1");
  ASSERT_EQ(submit.exit_code, 0) << submit.err << cluster_.Logs();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submit.out, m, std::regex("sweep job array ([0-9]+):")))
      << submit.out;
  const std::string array = m[1];
  ASSERT_TRUE(std::regex_search(submit.out, m, std::regex("\nmerge job ([0-9]+):"))) << submit.out;
  const std::string merge = m[1];

  EXPECT_EQ(WaitForJob(merge, 300), "CANCELLED") << JobLogs(out) << cluster_.Logs();
  EXPECT_THAT(ReadText(out / "logs" / ("sweep-" + array + "_0.out")),
              HasSubstr("--methods: unknown method 'bogus'"));
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  EXPECT_FALSE(fs::exists(out / "logs" / ("merge-" + merge + ".out")));
}

}  // namespace
