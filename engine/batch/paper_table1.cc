#include "engine/batch/paper_table1.h"

#include <filesystem>

namespace evacsim::engine {

namespace {

const PaperTable1Row kRows[] = {
    {"simple", GuidanceMethod::kHandoff, kPaperNone, kPaperNone, 204.6, 203.7},
    {"simple", GuidanceMethod::kNoContext, 86.7, 90.3, 181.5, 123.5},
    {"simple", GuidanceMethod::kContext, 87.4, 90.3, 140.4, 116.3},
    {"maze", GuidanceMethod::kHandoff, kPaperNone, kPaperNone, 195.3, 194.7},
    {"maze", GuidanceMethod::kNoContext, 88.1, 87.6, 209.3, 128.5},
    {"maze", GuidanceMethod::kContext, 87.3, 92.5, 189.3, 120.6},
    {"forest", GuidanceMethod::kHandoff, kPaperNone, kPaperNone, 274.3, 273.6},
    {"forest", GuidanceMethod::kNoContext, 84.5, 88.6, 570.6, 479.6},
    {"forest", GuidanceMethod::kContext, 87.9, 91.1, 542.2, 518.0},
};

}  // namespace

const PaperTable1Row* PaperTable1(const std::string& scene, GuidanceMethod method) {
  const std::string stem = std::filesystem::path(scene).stem().string();
  for (const PaperTable1Row& p : kRows) {
    if (stem == p.scene && method == p.method) return &p;
  }
  return nullptr;
}

}  // namespace evacsim::engine
