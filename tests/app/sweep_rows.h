// The rows of a sweep's results.csv (evacsim trials and merge) as the CLI
// tests compare them: every field but the measured solve times.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/app/run_evacsim.h"

namespace evacsim::testing {

// The fields of a CSV line (empty ones kept).
inline std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> f(1);
  for (char c : line) {
    if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

// results.csv without the two measured solve-time columns, which are wall
// clock and differ between runs.
inline std::string WithoutTiming(const std::string& csv) {
  const std::vector<std::string> lines = Lines(csv);
  if (lines.empty()) return "";
  const std::vector<std::string> header = Fields(lines[0]);
  std::string out;
  for (const std::string& line : lines) {
    const std::vector<std::string> f = Fields(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    for (size_t i = 0; i < f.size() && i < header.size(); ++i) {
      if (header[i] == "mpc_median_ms" || header[i] == "mpc_p95_ms") continue;
      out += (i == 0 ? "" : ",") + f[i];
    }
    out += "\n";
  }
  return out;
}

// The trial numbers of a results.csv.
inline std::vector<int> TrialNumbers(const std::string& csv) {
  std::vector<int> trials;
  const std::vector<std::string> lines = Lines(csv);
  for (size_t i = 1; i < lines.size(); ++i) trials.push_back(std::stoi(Fields(lines[i])[0]));
  return trials;
}

}  // namespace evacsim::testing
