#include "engine/perception/detection_test_set.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/render/offscreen_context.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/uav_model.h"
#include "engine/render/view_cameras.h"
#include "engine/scene/scene.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr Messiness kLevels[] = {Messiness::kZero, Messiness::kMedium, Messiness::kHigh};

// Uniform draws from the raw generator (no std distributions: the same
// numbers on every standard library).
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) { return lo + (hi - lo) * double(rng_() >> 11) * 0x1p-53; }

 private:
  std::mt19937_64 rng_;
};

Eigen::Vector2d Heading(double yaw) {
  return {std::cos(yaw), std::sin(yaw)};
}

int DifferentPixels(const cv::Mat& a, const cv::Mat& b) {
  int n = 0;
  for (int y = 0; y < a.rows; ++y) {
    const cv::Vec3b* pa = a.ptr<cv::Vec3b>(y);
    const cv::Vec3b* pb = b.ptr<cv::Vec3b>(y);
    for (int x = 0; x < a.cols; ++x) n += pa[x] != pb[x] ? 1 : 0;
  }
  return n;
}

}  // namespace

const char* ToString(DetectionCaseKind kind) {
  return kind == DetectionCaseKind::kOpen ? "open" : "edge";
}

struct DetectionTestSet::Impl {
  std::vector<WorldModel> worlds;  // in kLevels' order
  RenderSettings settings;
  OffscreenContext context;  // made before the renderers and freed after them
  std::vector<std::unique_ptr<SceneRenderer>> renderers;
  std::unique_ptr<SceneRenderer> alone;  // no building: the UAV's own pixels
  cv::Mat sky;                           // what `alone` draws with no UAV
  std::vector<Eigen::Vector3f> uav_vertices;

  // The model's vertices where the actors put the UAV, projected; false if
  // any falls behind the camera.
  bool Box(const Camera& camera, const Actors& a, const ImageCamera& image, cv::Rect2d* box) const {
    const Eigen::Isometry3d pose =
        Eigen::Translation3d(a.uav) * Eigen::AngleAxisd(a.uav_yaw, Eigen::Vector3d::UnitZ());
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (const Eigen::Vector3f& v : uav_vertices) {
      const auto p = camera.Project(pose * v.cast<double>(), image.width, image.height);
      if (!p || p->z() < camera.near_m) return false;
      x0 = std::min(x0, p->x()), x1 = std::max(x1, p->x());
      y0 = std::min(y0, p->y()), y1 = std::max(y1, p->y());
    }
    *box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
    return true;
  }
};

DetectionTestSet::DetectionTestSet(const std::filesystem::path& scene, std::uint64_t seed,
                                   const DetectionTestSetParams& params)
    : impl_(std::make_unique<Impl>()), params_(params) {
  Impl& m = *impl_;
  for (Messiness level : kLevels) {
    SceneOptions options;
    options.messiness = level;
    options.seed = seed;
    options.world_only = true;
    m.worlds.emplace_back();
    m.settings = LoadScene(scene, &m.worlds.back(), options).render;
    if (!m.worlds.back().mesh) throw RenderError(scene.string() + ": not a mesh world");
    m.renderers.push_back(
        std::make_unique<SceneRenderer>(*m.worlds.back().mesh, m.worlds.back().furniture));
  }
  m.settings.fpv.fov_deg = params.camera.fov_x_deg;
  m.alone = std::make_unique<SceneRenderer>(TriangleMesh{}, std::vector<FurnitureBox>{});
  Actors nothing;
  nothing.draw_uav = nothing.draw_human = false;
  m.sky = m.alone->Render(Camera{}, nothing, params.camera.width, params.camera.height);
  m.uav_vertices = UavModel().vertices;
}

// The renderers go before the context they were made in (Impl's order).
DetectionTestSet::~DetectionTestSet() = default;

Camera DetectionTestSet::CameraOf(const DetectionCase& c) const {
  return ViewCameraFor(View::kFpv, impl_->settings, c.actors);
}

namespace {

// A person on free floor somewhere in the world, facing anywhere.
Actors Somewhere(const WorldModel& w, Draws* draws) {
  const guidance::OccupancyGrid& grid = *w.grid;
  const Eigen::Vector2d size = grid.resolution * Eigen::Vector2d(grid.width, grid.height);
  Actors a;
  a.draw_human = false;
  for (;;) {
    const Eigen::Vector2d p =
        grid.origin + Eigen::Vector2d(draws->Uniform(0, size.x()), draws->Uniform(0, size.y()));
    if (!w.world->IsFree(p)) continue;
    a.human_feet << p, w.world->FloorHeight(p);
    a.human_yaw = draws->Uniform(-M_PI, M_PI);
    a.uav_yaw = draws->Uniform(-M_PI, M_PI);
    return a;
  }
}

void PlaceUav(const WorldModel& w, double bearing, double range, Actors* a) {
  a->uav << a->human_feet.head<2>() + range * Heading(a->human_yaw + bearing), w.world->UavHeight();
}

// The UAV at a random bearing and range; four in five in the eye's line of
// sight (most of the rest are hidden: negatives of another kind).
bool DrawOpen(const WorldModel& w, Draws* draws, Actors* a) {
  *a = Somewhere(w, draws);
  PlaceUav(w, draws->Uniform(-33, 33) * kDeg, draws->Uniform(0.8, 20.0), a);
  const Eigen::Vector2d feet = a->human_feet.head<2>(), uav = a->uav.head<2>();
  if (w.world->UavCollides(uav)) return false;
  return draws->Uniform(0, 1) < 0.2 || w.world->LineOfSight(feet, uav);
}

// The UAV just past an edge that hides part of it: rays swept across the
// view at the UAV's range find where sight starts (a door's jamb, a wall's
// end, a shelf), and the UAV's centre goes up to half its span past it.
bool DrawEdge(const WorldModel& w, Draws* draws, Actors* a) {
  *a = Somewhere(w, draws);
  const double range = draws->Uniform(1.5, 12.0);
  const auto clear = [&](double bearing) {
    PlaceUav(w, bearing, range, a);
    return w.world->LineOfSight(a->human_feet.head<2>(), a->uav.head<2>());
  };
  std::vector<int> edges;  // j: sight changes between sweep angles j and j + 1
  bool last = clear(-30 * kDeg);
  for (int j = 0; j < 120; ++j) {
    const bool next = clear((-30 + 0.5 * (j + 1)) * kDeg);
    if (next != last) edges.push_back(j);
    last = next;
  }
  if (edges.empty()) return false;
  const auto pick = static_cast<std::size_t>(draws->Uniform(0, double(edges.size())));
  const int j = edges[std::min(edges.size() - 1, pick)];
  double blocked = (-30 + 0.5 * j) * kDeg, seen = blocked + 0.5 * kDeg;
  if (clear(blocked)) std::swap(blocked, seen);
  for (int k = 0; k < 10; ++k) {
    const double mid = 0.5 * (blocked + seen);
    (clear(mid) ? seen : blocked) = mid;
  }
  const double half_span = std::atan(0.5 * UavModelParams{}.span_m / range);
  const double side = seen > blocked ? 1.0 : -1.0;
  if (!clear(seen + side * draws->Uniform(0.0, 1.0) * half_span)) return false;
  return !w.world->UavCollides(a->uav.head<2>());
}

}  // namespace

std::vector<DetectionCase> DetectionTestSet::Draw(int count, std::uint64_t seed) const {
  Draws draws(seed);
  std::vector<DetectionCase> cases;
  while (int(cases.size()) < count) {
    DetectionCase c;
    c.world = int(cases.size() % impl_->worlds.size());
    c.kind = draws.Uniform(0, 1) < params_.edge_share ? DetectionCaseKind::kEdge
                                                      : DetectionCaseKind::kOpen;
    const WorldModel& w = impl_->worlds[c.world];
    const bool placed = c.kind == DetectionCaseKind::kEdge ? DrawEdge(w, &draws, &c.actors)
                                                           : DrawOpen(w, &draws, &c.actors);
    cv::Rect2d box;
    const ImageCamera& image = params_.camera;
    if (!placed || !impl_->Box(CameraOf(c), c.actors, image, &box)) continue;
    // Wholly in the image: the detector is not asked about a UAV cut by the frame.
    if (box.x < 1 || box.y < 1 || box.br().x > image.width - 1 || box.br().y > image.height - 1) {
      continue;
    }
    cases.push_back(c);
  }
  return cases;
}

DetectionSample DetectionTestSet::Render(const DetectionCase& c) {
  Impl& m = *impl_;
  const ImageCamera& image = params_.camera;
  const Camera camera = CameraOf(c);
  DetectionSample s;
  s.c = c;
  Actors a = c.actors;
  a.draw_human = false;
  a.draw_uav = true;
  s.with_uav = m.renderers[c.world]->Render(camera, a, image.width, image.height);
  const cv::Mat alone = m.alone->Render(camera, a, image.width, image.height);
  a.draw_uav = false;
  s.without_uav = m.renderers[c.world]->Render(camera, a, image.width, image.height);

  DetectionTruth& t = s.truth;
  const Eigen::Vector3d centre = *camera.Project(c.actors.uav, image.width, image.height);
  const double f = image.FocalPx();
  t.bearing_rad = std::atan((0.5 * image.width - centre.x()) / f);
  t.elevation_rad = std::atan((0.5 * image.height - centre.y()) / f);
  t.range_m = (c.actors.uav - camera.eye).norm();
  m.Box(camera, c.actors, image, &t.box);
  t.full_pixels = DifferentPixels(alone, m.sky);
  const int shown = DifferentPixels(s.with_uav, s.without_uav);
  t.visible_fraction = t.full_pixels > 0 ? std::min(1.0, double(shown) / t.full_pixels) : 0.0;
  return s;
}

}  // namespace evacsim::engine
