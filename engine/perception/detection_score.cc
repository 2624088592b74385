#include "engine/perception/detection_score.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/common/statistics.h"

namespace evacsim::engine {
namespace {

using Clock = std::chrono::steady_clock;

UavDetection TimedDetect(const UavDetector& detector, const cv::Mat& image,
                         const ImageCamera& camera, double* ms) {
  const auto t0 = Clock::now();
  const UavDetection d = detector.Detect(image, camera);
  *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return d;
}

double Ratio(int n, int of) {
  return of > 0 ? double(n) / of : 0.0;
}

}  // namespace

void DetectionScorer::Add(const UavDetector& detector, const ImageCamera& camera,
                          const DetectionSample& sample) {
  CaseScore s;
  s.c = sample.c;
  s.truth = sample.truth;
  double negative_ms = 0.0;
  s.with_uav = TimedDetect(detector, sample.with_uav, camera, &s.detect_ms);
  s.without_uav = TimedDetect(detector, sample.without_uav, camera, &negative_ms);
  detect_ms_.push_back(s.detect_ms);
  detect_ms_.push_back(negative_ms);
  if (s.with_uav.seen) {
    s.bearing_err_rad = std::abs(s.with_uav.bearing_rad - s.truth.bearing_rad);
    const double m = params_.box_margin_px;
    const cv::Rect2d grown(s.truth.box.x - m, s.truth.box.y - m, s.truth.box.width + 2 * m,
                           s.truth.box.height + 2 * m);
    s.correct = s.truth.visible_fraction > 0.0 && grown.contains(s.with_uav.center_px);
  }
  cases_.push_back(s);
}

bool DetectionScorer::Unoccluded(const CaseScore& s) const {
  return s.truth.visible_fraction >= params_.unoccluded &&
         s.truth.box.width >= params_.min_width_px;
}

bool DetectionScorer::Partial(const CaseScore& s) const {
  return s.truth.visible_fraction >= params_.partial &&
         s.truth.visible_fraction < params_.unoccluded && s.truth.box.width >= params_.min_width_px;
}

DetectionTotals DetectionScorer::Totals() const {
  DetectionTotals t;
  std::vector<double> bearing_deg, range_rel;
  for (const CaseScore& s : cases_) {
    ++t.cases;
    ++t.negatives;  // the view without the UAV
    t.false_detections += s.without_uav.seen ? 1 : 0;
    t.detections += (s.without_uav.seen ? 1 : 0) + (s.with_uav.seen ? 1 : 0);
    t.correct += s.correct ? 1 : 0;
    if (s.truth.visible_fraction == 0.0) {
      ++t.negatives;
      t.false_detections += s.with_uav.seen ? 1 : 0;
    }
    const double deg = s.bearing_err_rad * 180.0 / M_PI;
    if (Unoccluded(s)) {
      ++t.unoccluded;
      t.unoccluded_found += s.correct ? 1 : 0;
      if (s.with_uav.seen) bearing_deg.push_back(deg);
      if (s.correct) {
        range_rel.push_back(std::abs(s.with_uav.range_m - s.truth.range_m) / s.truth.range_m);
      }
    } else if (Partial(s)) {
      ++t.partial;
      t.partial_found += s.correct ? 1 : 0;
      if (s.with_uav.seen)
        t.bearing_err_deg_max_partial = std::max(t.bearing_err_deg_max_partial, deg);
    } else if (s.truth.visible_fraction >= params_.unoccluded) {
      ++t.small;
      t.small_found += s.correct ? 1 : 0;
    }
  }
  t.precision = Ratio(t.correct, t.detections);
  t.recall_unoccluded = Ratio(t.unoccluded_found, t.unoccluded);
  t.recall_partial = Ratio(t.partial_found, t.partial);
  t.recall_small = Ratio(t.small_found, t.small);
  t.bearing_err_deg_median = Median(bearing_deg);
  t.bearing_err_deg_p95 = Percentile(bearing_deg, 0.95);
  t.bearing_err_deg_max =
      bearing_deg.empty() ? 0.0 : *std::max_element(bearing_deg.begin(), bearing_deg.end());
  t.range_err_rel_median = Median(range_rel);
  t.detect_ms_median = Median(detect_ms_);
  t.detect_ms_p95 = Percentile(detect_ms_, 0.95);
  return t;
}

}  // namespace evacsim::engine
