// Data made outside the project (../shared/data beside the clone, see its
// README). A user's clone has none: tests that need it are labelled
// shared_data and skip with the reason; CI has it, so they run there.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace evacsim::testing {

// The path of `relative` (e.g. "maps/depot.yaml") under ../shared/data.
inline std::filesystem::path SharedData(const std::string& relative) {
  return std::filesystem::path(EVACSIM_SHARED_DIR) / "data" / relative;
}

inline bool HasSharedData(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

}  // namespace evacsim::testing

// Skips the current test, naming the missing file, when it is absent. Use it
// first in the test body (or in SetUp / SetUpTestSuite).
#define EVACSIM_REQUIRE_SHARED_DATA(path)                                              \
  do {                                                                                 \
    if (!::evacsim::testing::HasSharedData(path)) {                                    \
      GTEST_SKIP() << "needs " << (path).string() << " (../shared/data), absent here"; \
    }                                                                                  \
  } while (0)
