// A box plot per group as a PNG, as in the paper's Fig. 9: the box spans the
// quartiles with the median across it, whiskers reach the farthest values
// within 1.5 interquartile ranges, and values beyond are drawn as points.
#pragma once

#include <string>
#include <vector>

namespace evacsim::engine {

// The PNG file (EncodePng), for the caller to write. `values` has one sample
// per name; throws std::invalid_argument on sizes that differ or an empty
// sample.
std::string BoxPlotPng(const std::string& title, const std::string& unit,
                       const std::vector<std::string>& names,
                       const std::vector<std::vector<double>>& values);

}  // namespace evacsim::engine
