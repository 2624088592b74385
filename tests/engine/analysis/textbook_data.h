// Textbook data sets with published ANOVA and Tukey results, shared by the
// statistics tests, and the message of an expected std::invalid_argument.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace evacsim::engine::test_data {

// Montgomery, "Design and Analysis of Experiments" (8th ed.), Example 3.1: etch
// rate (angstrom/min) of a plasma etcher at RF power 160, 180, 200 and 220 W,
// 5 runs each.
inline const std::vector<std::vector<double>> kPlasmaEtching = {{575, 542, 530, 539, 570},
                                                                {565, 593, 590, 579, 610},
                                                                {600, 651, 610, 637, 629},
                                                                {725, 700, 715, 685, 710}};

// Kutner et al., "Applied Linear Statistical Models" (5th ed.), Table 16.1: the
// Kenton Food Company's cases sold for four package designs (one store of design
// 3 dropped out, so the groups are of 5, 5, 4 and 5; MSE = 10.55 on 15 df).
inline const std::vector<std::vector<double>> kKentonFood = {
    {11, 17, 16, 14, 15}, {12, 10, 15, 19, 11}, {23, 20, 18, 17}, {27, 33, 22, 26, 28}};

// The message of the std::invalid_argument that `f` throws ("" if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace evacsim::engine::test_data
