// The UAV detector: on synthetic images of known pixels, and on a generated
// test set of first-person views of the campus with the truth from the poses
// (engine/perception/detection_test_set.h).
#include "engine/perception/uav_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "engine/perception/detection_score.h"
#include "engine/perception/detection_test_set.h"
#include "tests/figures.h"

namespace evacsim::engine {
namespace {

using testing::RecordFigure;

constexpr double kDeg = M_PI / 180.0;

cv::Mat Grey(const ImageCamera& camera) {
  return cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(120, 128, 136));
}

TEST(UavDetector, FindsNothingInABlankImage) {
  const ImageCamera camera;
  EXPECT_FALSE(UavDetector().Detect(Grey(camera), camera).seen);
}

// An orange body with a cyan rotor either side at a known pixel: the
// bearing and elevation are the pinhole camera's angles of the body's centre.
TEST(UavDetector, AMarkerAtAKnownPixelGivesThePinholeBearing) {
  const ImageCamera camera;
  cv::Mat image = Grey(camera);
  const cv::Rect body(60, 40, 10, 6);          // centre (65, 43)
  image(body).setTo(cv::Scalar(0, 100, 255));  // BGR orange
  image(cv::Rect(48, 38, 8, 2)).setTo(cv::Scalar(255, 220, 0));
  image(cv::Rect(74, 38, 8, 2)).setTo(cv::Scalar(255, 220, 0));
  const UavDetection d = UavDetector().Detect(image, camera);
  ASSERT_TRUE(d.seen);
  const double f = 160.0 / std::tan(35.0 * kDeg);
  EXPECT_NEAR(d.bearing_rad, std::atan((160.0 - 65.0) / f), 1e-9);
  EXPECT_NEAR(d.elevation_rad, std::atan((120.0 - 43.0) / f), 1e-9);
  EXPECT_EQ(d.size_px, 34.0);  // rotor rim to rotor rim
  EXPECT_NEAR(d.range_m, f * 1.15 * 0.5 / 34.0, 1e-9);
}

TEST(UavDetector, ShadedMarkerColoursAreFoundAndTheCampusBrownIsNot) {
  const ImageCamera camera;
  for (double shade : {0.45, 0.7, 1.0}) {
    cv::Mat image = Grey(camera);
    image(cv::Rect(200, 100, 3, 2)).setTo(cv::Scalar(0, 100 * shade, 255 * shade));
    EXPECT_TRUE(UavDetector().Detect(image, camera).seen) << shade;
    image(cv::Rect(200, 100, 3, 2)).setTo(cv::Scalar(60 * shade, 105 * shade, 150 * shade));
    EXPECT_FALSE(UavDetector().Detect(image, camera).seen) << shade;  // the desks' wood
  }
}

TEST(UavDetector, RefusesAnImageOfAnotherSizeOrKindAndBadParameters) {
  const ImageCamera camera;
  const UavDetector detector;
  EXPECT_THROW(detector.Detect(cv::Mat(240, 321, CV_8UC3, cv::Scalar::all(0)), camera),
               std::invalid_argument);
  EXPECT_THROW(detector.Detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar::all(0)), camera),
               std::invalid_argument);
  UavDetectorParams p;
  p.min_pixels = 0;
  EXPECT_THROW(UavDetector{p}, std::invalid_argument);
  p = {};
  p.body_m = 0.0;
  EXPECT_THROW(UavDetector{p}, std::invalid_argument);
}

// The generated test set: the campus at its three messiness levels, the
// person's 320 x 240 view at 70 degrees, 240 cases (about 20 s, so one test
// checks all the figures).
TEST(RenderDetector, OnGeneratedCampusViewsFindsTheUavWhereItShowsAndNothingElse) {
  DetectionTestSet set(std::string(EVACSIM_SOURCE_DIR) + "/scenes/campus.yaml", 7);
  DetectionScorer scorer;
  const UavDetector detector;
  for (const DetectionCase& c : set.Draw(240, 7)) scorer.Add(detector, set.camera(), set.Render(c));

  // The set has far, partly hidden and hidden cases, in every world.
  int far = 0, partial_edges = 0, hidden = 0, worlds[3] = {0, 0, 0};
  for (const CaseScore& s : scorer.cases()) {
    const bool unoccluded = scorer.Unoccluded(s);
    far += unoccluded && s.truth.box.width < 12.0 ? 1 : 0;
    partial_edges += scorer.Partial(s) && s.c.kind == DetectionCaseKind::kEdge ? 1 : 0;
    hidden += s.truth.visible_fraction == 0.0 ? 1 : 0;
    worlds[s.c.world] += unoccluded ? 1 : 0;
    // The truth agrees with itself: the centre's bearing lies in the box.
    const double x =
        0.5 * set.camera().width - set.camera().FocalPx() * std::tan(s.truth.bearing_rad);
    EXPECT_GE(x, s.truth.box.x);
    EXPECT_LE(x, s.truth.box.br().x);
    // Every unoccluded UAV from 8 px across within 2 degrees.
    if (unoccluded && s.with_uav.seen) {
      EXPECT_LE(s.bearing_err_rad, 2.0 * kDeg) << "range " << s.truth.range_m;
    }
  }
  RecordFigure("far_unoccluded", far);
  RecordFigure("partial_edges", partial_edges);
  RecordFigure("hidden", hidden);
  EXPECT_GE(far, 8);
  EXPECT_GE(partial_edges, 15);
  EXPECT_GE(hidden, 20);
  for (int w : worlds) EXPECT_GE(w, 30);

  const DetectionTotals t = scorer.Totals();
  RecordFigure("unoccluded", t.unoccluded);
  RecordFigure("recall_unoccluded", t.recall_unoccluded);
  RecordFigure("bearing_err_deg_max", t.bearing_err_deg_max);
  RecordFigure("partial", t.partial);
  RecordFigure("recall_partial", t.recall_partial);
  RecordFigure("negatives", t.negatives);
  ASSERT_GE(t.unoccluded, 100);
  EXPECT_GE(t.recall_unoccluded, 0.99);
  // Half hidden or more behind a door frame or a wall's end.
  ASSERT_GE(t.partial, 20);
  EXPECT_GE(t.recall_partial, 0.95);  // measured 1.0 on 2000 cases
  // Nothing in the views without the UAV, nor where it is wholly hidden.
  EXPECT_GT(t.negatives, 240);
  EXPECT_EQ(t.false_detections, 0);
  EXPECT_EQ(t.precision, 1.0);
}

}  // namespace
}  // namespace evacsim::engine
