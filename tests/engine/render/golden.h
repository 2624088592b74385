// Comparing a rendered image with its golden file in tests/golden/. Where
// they differ beyond the thresholds, the actual image and the difference go
// to the build folder's test-results/golden/, and the failure says where.
// EVACSIM_UPDATE_GOLDEN=1 writes the goldens instead (then look at them).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace evacsim::testing {

inline ::testing::AssertionResult MatchesGolden(const cv::Mat& actual, const std::string& name,
                                                double max_diff = 96.0, double mean_diff = 2.0) {
  namespace fs = std::filesystem;
  const fs::path golden = fs::path(EVACSIM_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
  if (const char* update = std::getenv("EVACSIM_UPDATE_GOLDEN"); update && *update == '1') {
    cv::imwrite(golden.string(), actual);
    return ::testing::AssertionSuccess() << "wrote " << golden;
  }
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_COLOR);
  if (expected.empty()) return ::testing::AssertionFailure() << "no golden image " << golden;
  if (expected.size() != actual.size()) {
    return ::testing::AssertionFailure()
           << golden << " is " << expected.size() << ", got " << actual.size();
  }
  cv::Mat diff;
  cv::absdiff(expected, actual, diff);
  double max = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max);
  const double mean = cv::mean(diff.reshape(1))[0];
  if (max <= max_diff && mean <= mean_diff) return ::testing::AssertionSuccess();
  const fs::path out = fs::path(EVACSIM_TEST_OUTPUT_DIR) / "golden";
  fs::create_directories(out);
  cv::imwrite((out / (name + ".actual.png")).string(), actual);
  cv::imwrite((out / (name + ".diff.png")).string(), diff * 4);
  return ::testing::AssertionFailure()
         << name << " differs from " << golden << ": max " << max << " (limit " << max_diff
         << "), mean " << mean << " (limit " << mean_diff << "); the actual image and the "
         << "difference (x4) are in " << out;
}

}  // namespace evacsim::testing
