// results.partial.csv: rows appended as trials finish and read back, a line
// torn by a kill left out.
#include "engine/batch/row_journal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/batch/results_csv.h"
#include "tests/engine/batch/sweep_rows.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using ::testing::HasSubstr;
using testing::ReadText;
using testing::TempDir;

std::vector<TrialRow> Rows() {
  std::vector<TrialRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].trial = 10 + i;
    rows[i].scene = "scenes/campus.yaml";
    rows[i].messiness = Messiness::kMedium;
    rows[i].start = i;
    rows[i].seed = 1000 + i;
    rows[i].summary.tmt_s = 100.5 + i;
    rows[i].summary.attention_rate = 0.25 * i;
  }
  return rows;
}

TEST(RowJournal, RowsAppendedReadBackAsWritten) {
  TempDir dir;
  const std::vector<TrialRow> rows = Rows();
  {
    RowJournal journal(dir / "j.csv", /*keep=*/false);
    journal.Append(rows[0]);
    journal.Append(rows[1]);
    // Each row is on disk as soon as it is appended.
    ExpectSameRows(ReadRowJournal(dir / "j.csv"), {rows[0], rows[1]}, true);
  }
  {
    RowJournal journal(dir / "j.csv", /*keep=*/true);  // resumed: appended after them
    journal.Append(rows[2]);
  }
  ExpectSameRows(ReadRowJournal(dir / "j.csv"), rows, true);
  EXPECT_EQ(ReadText(dir / "j.csv"), ResultsCsv(rows));  // one header
  {
    RowJournal fresh(dir / "j.csv", /*keep=*/false);  // a new sweep starts it anew
    fresh.Append(rows[1]);
  }
  ExpectSameRows(ReadRowJournal(dir / "j.csv"), {rows[1]}, true);
  {
    RowJournal unused(dir / "k.csv", /*keep=*/false);  // no row, no file
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "k.csv"));
}

TEST(RowJournal, ALineTornByAKillIsLeftOutAndABadLineNamesTheFile) {
  TempDir dir;
  const std::string csv = ResultsCsv(Rows());
  testing::WriteText(dir / "j.csv", csv.substr(0, csv.size() - 7));  // the last row cut
  ExpectSameRows(ReadRowJournal(dir / "j.csv"), {Rows()[0], Rows()[1]}, true);
  testing::WriteText(dir / "j.csv", csv.substr(0, 20));  // even the header cut
  EXPECT_TRUE(ReadRowJournal(dir / "j.csv").empty());
  std::string bad = csv;
  bad.replace(bad.find("medium"), 6, "messy!");
  testing::WriteText(dir / "j.csv", bad);
  try {
    ReadRowJournal(dir / "j.csv");
    FAIL() << "read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("j.csv:2: unknown messiness 'messy!'"));
  }
  RowJournal nowhere(dir / "no" / "such" / "j.csv", false);
  EXPECT_THROW(nowhere.Append(Rows()[0]), std::runtime_error);
}

TEST(RowJournal, ResumedAfterATornLineItAppendsAfterTheLastWholeOne) {
  TempDir dir;
  const std::vector<TrialRow> rows = Rows();
  const std::string two = ResultsCsv({rows[0], rows[1]});
  testing::WriteText(dir / "j.csv", two + "12,scenes/cam");  // killed writing the third
  {
    RowJournal journal(dir / "j.csv", /*keep=*/true);
    journal.Append(rows[2]);
  }
  EXPECT_EQ(ReadText(dir / "j.csv"), ResultsCsv(rows));
  // A torn header, or an empty file: started anew.
  for (const std::string torn : {std::string(), two.substr(0, 9)}) {
    testing::WriteText(dir / "j.csv", torn);
    {
      RowJournal journal(dir / "j.csv", /*keep=*/true);
      journal.Append(rows[1]);
    }
    EXPECT_EQ(ReadText(dir / "j.csv"), ResultsCsv({rows[1]}));
  }
}

}  // namespace
}  // namespace evacsim::engine
