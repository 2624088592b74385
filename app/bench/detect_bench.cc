// evacsim bench detect: the UAV detector on a seeded test set of first-person
// views of the campus (engine/perception/detection_test_set.h): recall,
// precision, bearing and range error, and its time per image.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "app/bench/bench.h"
#include "app/seed_option.h"
#include "engine/perception/detection_score.h"
#include "engine/perception/detection_test_set.h"

namespace evacsim::app {
namespace {

struct DetectBenchOptions {
  std::string scene = "scenes/campus.yaml";
  int cases = 2000;
  std::uint64_t seed = 1;
  std::string misses;  // a folder for the images the detector got wrong
};

// The images of a case the detector got wrong, named by case and kind.
void WriteMiss(const std::string& folder, int k, const engine::DetectionSample& s) {
  const std::string stem = folder + "/case" + std::to_string(k) + "_" + ToString(s.c.kind);
  cv::imwrite(stem + "_with.png", s.with_uav);
  cv::imwrite(stem + "_without.png", s.without_uav);
}

void PrintTable(const engine::DetectionTotals& t) {
  std::printf("%-34s %8s %8s %8s\n", "images", "count", "found", "rate");
  std::printf("%-34s %8d %8d %8.4f\n", "unoccluded, >= 8 px", t.unoccluded, t.unoccluded_found,
              t.recall_unoccluded);
  std::printf("%-34s %8d %8d %8.4f\n", "partly hidden (>= 50% seen), >= 8 px", t.partial,
              t.partial_found, t.recall_partial);
  std::printf("%-34s %8d %8d %8.4f\n", "unoccluded, under 8 px", t.small, t.small_found,
              t.recall_small);
  std::printf("%-34s %8d %8d\n", "no UAV visible (false detections)", t.negatives,
              t.false_detections);
  std::printf(
      "precision %.4f; bearing error median %.3f, p95 %.3f, max %.3f deg "
      "(partly hidden: max %.3f); range error median %.1f %%; %.3f ms an image\n",
      t.precision, t.bearing_err_deg_median, t.bearing_err_deg_p95, t.bearing_err_deg_max,
      t.bearing_err_deg_max_partial, 100 * t.range_err_rel_median, t.detect_ms_median);
}

void RunDetectBench(const DetectBenchOptions& o) {
  std::fprintf(stderr, "bench detect: scene %s, %d cases, seed %llu\n", o.scene.c_str(), o.cases,
               static_cast<unsigned long long>(o.seed));
  engine::DetectionTestSet set(o.scene, o.seed);
  const engine::UavDetector detector;
  engine::DetectionScorer scorer;
  const std::vector<engine::DetectionCase> cases = set.Draw(o.cases, o.seed);
  if (!o.misses.empty()) std::filesystem::create_directories(o.misses);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const engine::DetectionSample sample = set.Render(cases[k]);
    scorer.Add(detector, set.camera(), sample);
    const engine::CaseScore& s = scorer.cases().back();
    const bool wanted = scorer.Unoccluded(s) || scorer.Partial(s);
    if (!o.misses.empty() && ((wanted && !s.correct) || s.without_uav.seen)) {
      WriteMiss(o.misses, int(k), sample);
    }
  }
  const engine::DetectionTotals t = scorer.Totals();
  PrintTable(t);
  const nlohmann::ordered_json out = {
      {"bench", "detect"},
      {"scene", o.scene},
      {"seed", o.seed},
      {"cases", t.cases},
      {"precision", t.precision},
      {"recall_unoccluded", t.recall_unoccluded},
      {"recall_partial", t.recall_partial},
      {"recall_small", t.recall_small},
      {"unoccluded", t.unoccluded},
      {"partial", t.partial},
      {"false_detections", t.false_detections},
      {"negatives", t.negatives},
      {"bearing_err_deg_median", t.bearing_err_deg_median},
      {"bearing_err_deg_p95", t.bearing_err_deg_p95},
      {"bearing_err_deg_max", t.bearing_err_deg_max},
      {"range_err_rel_median", t.range_err_rel_median},
      {"detect_ms_median", t.detect_ms_median},
      {"detect_ms_p95", t.detect_ms_p95},
  };
  std::cout << out.dump() << std::endl;
}

}  // namespace

void AddDetectBench(CLI::App* bench) {
  static DetectBenchOptions o;
  CLI::App* detect = bench->add_subcommand(
      "detect", "The UAV detector on rendered first-person views of known geometry");
  detect->add_option("--scene", o.scene, "Scene with a mesh world")->capture_default_str();
  detect->add_option("--cases", o.cases, "Cases (each a view with and without the UAV)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  AddSeedOption(detect, &o.seed, "Seed of the furniture and the cases")->capture_default_str();
  detect->add_option("--misses", o.misses,
                     "Folder for the images of the cases the detector got wrong");
  detect->callback([] { RunDetectBench(o); });
}

}  // namespace evacsim::app
