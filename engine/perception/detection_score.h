// The UAV detector scored on a detection test set: per case whether it found
// the UAV and how far off its bearing was, and the totals the README reports.
#pragma once

#include <vector>

#include "engine/perception/detection_test_set.h"
#include "engine/perception/uav_detector.h"

namespace evacsim::engine {

struct DetectionScoreParams {
  double min_width_px = 8.0;  // the UAV must be found from this apparent width up
  double unoccluded = 0.98;   // visible fraction from which a case counts as unoccluded
  double partial = 0.5;       // ... and from which as partially occluded
  double box_margin_px =
      2.0;  // a detection is right when its centre is in the true box grown by this
};

struct CaseScore {
  DetectionCase c;
  DetectionTruth truth;
  UavDetection with_uav, without_uav;
  bool correct = false;          // with_uav seen, centred on the visible UAV
  double bearing_err_rad = 0.0;  // |seen - true| when with_uav was seen
  double detect_ms = 0.0;        // of the image with the UAV
};

struct DetectionTotals {
  int cases = 0;
  int negatives = 0;  // images with none of the UAV visible (every case's view without it, too)
  int false_detections = 0;  // on those
  int detections = 0, correct = 0;
  int unoccluded = 0, unoccluded_found = 0;  // at least min_width_px across
  int partial = 0, partial_found = 0;
  int small = 0, small_found = 0;  // unoccluded but under min_width_px
  double precision = 0.0;          // correct / detections
  double recall_unoccluded = 0.0, recall_partial = 0.0, recall_small = 0.0;
  // Over the detections of the unoccluded cases at least min_width_px across.
  double bearing_err_deg_median = 0.0, bearing_err_deg_p95 = 0.0, bearing_err_deg_max = 0.0;
  double bearing_err_deg_max_partial = 0.0;
  double range_err_rel_median = 0.0;
  double detect_ms_median = 0.0, detect_ms_p95 = 0.0;  // over every image
};

class DetectionScorer {
 public:
  explicit DetectionScorer(const DetectionScoreParams& params = {}) : params_(params) {}
  // Runs the detector on both images of the sample and keeps the result.
  void Add(const UavDetector& detector, const ImageCamera& camera, const DetectionSample& sample);
  const std::vector<CaseScore>& cases() const { return cases_; }
  bool Unoccluded(const CaseScore& s) const;  // and at least min_width_px across
  bool Partial(const CaseScore& s) const;     // and at least min_width_px across
  DetectionTotals Totals() const;

 private:
  DetectionScoreParams params_;
  std::vector<CaseScore> cases_;
  std::vector<double> detect_ms_;
};

}  // namespace evacsim::engine
