#include "engine/common/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ListDir;
using testing::ReadText;
using testing::TempDir;

// The message of the std::runtime_error that `f` throws ("" if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(WriteFileAtomically, WritesAndReplacesWithoutLeavingTemporaries) {
  TempDir dir;
  const auto path = dir / "summary.json";
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(ReadText(path), "first\n");
  WriteFileAtomically(path, std::string(100000, 'x'));
  EXPECT_EQ(ReadText(path), std::string(100000, 'x'));
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("summary.json"));
}

TEST(WriteFileAtomically, UnwritableFolderThrowsNamingThePathAndLeavesNothing) {
  TempDir dir;
  dir.Write("somefile", "a regular file, not a folder");
  const auto path = dir / "somefile/out/trajectory.csv";
  const std::string error = ErrorOf([&] { WriteFileAtomically(path, "t,x\n0,1\n"); });
  EXPECT_THAT(error, HasSubstr("'" + path.string() + "'"));
  EXPECT_THAT(error, HasSubstr("Not a directory"));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("somefile"));
  EXPECT_EQ(ReadText(dir / "somefile"), "a regular file, not a folder");
}

TEST(WriteFileAtomically, FailedRenameRemovesTheTemporaryFile) {
  TempDir dir;
  // The target is a non-empty folder: the temporary file is written, but it
  // cannot be renamed over the folder.
  std::filesystem::create_directories(dir / "target/inside");
  const std::string error = ErrorOf([&] { WriteFileAtomically(dir / "target", "data"); });
  EXPECT_THAT(error, HasSubstr((dir / "target").string()));
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("target"));
  EXPECT_THAT(ListDir(dir / "target"), ElementsAre("inside"));
}

TEST(WriteFileAtomically, ProcIsNotWritableEvenForRoot) {
  const std::string error =
      ErrorOf([] { WriteFileAtomically("/proc/evacsim_no_such_dir/x.csv", "data"); });
  EXPECT_THAT(error, HasSubstr("/proc/evacsim_no_such_dir/x.csv"));
}

TEST(EnsureWritableDirectory, CreatesNestedFoldersAndLeavesThemEmpty) {
  TempDir dir;
  const auto out = dir / "runs/a/b";
  EnsureWritableDirectory(out);
  EXPECT_TRUE(std::filesystem::is_directory(out));
  EXPECT_TRUE(ListDir(out).empty());
  EnsureWritableDirectory(out);  // an existing folder is fine
}

TEST(EnsureWritableDirectory, FolderUnderARegularFileIsAnErrorNamingIt) {
  TempDir dir;
  dir.Write("somefile", "x");
  const auto out = dir / "somefile/out";
  const std::string error = ErrorOf([&] { EnsureWritableDirectory(out); });
  EXPECT_THAT(error, HasSubstr("'" + out.string() + "'"));
  EXPECT_THAT(error, HasSubstr("cannot create output folder"));
}

TEST(EnsureWritableDirectory, ExistingFolderThatRefusesFilesIsAnError) {
  // /proc exists, but no one can create a file in it.
  const std::string error = ErrorOf([] { EnsureWritableDirectory("/proc"); });
  EXPECT_THAT(error, HasSubstr("output folder is not writable '/proc'"));
}

}  // namespace
}  // namespace evacsim::engine
