// Figures a test measures (counts, distances, errors, times), for the XML
// report (ctest --output-junit, or --gtest_output=xml) rather than stdout.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <type_traits>

namespace evacsim::testing {

// ::testing::Test::RecordProperty for any number: it takes an int or a
// string, so a double would be cut to an int. Doubles are written with six
// significant digits, integers in full. Call it while a test runs.
template <typename T>
void RecordFigure(const std::string& key, T value) {
  static_assert(std::is_arithmetic_v<T>, "a figure is a number");
  if constexpr (std::is_integral_v<T>) {
    ::testing::Test::RecordProperty(key, std::to_string(value));
  } else {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", static_cast<double>(value));
    ::testing::Test::RecordProperty(key, text);
  }
}

}  // namespace evacsim::testing
