#include "engine/world/furniture_placement.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace evacsim::engine {
namespace {

struct PieceKind {
  const char* name;
  Eigen::Vector3d size;  // x, y, z in metres
};

// Office furniture of ordinary sizes.
const PieceKind kKinds[] = {
    {"table", {1.6, 0.8, 0.75}}, {"chair", {0.5, 0.5, 0.9}}, {"shelf", {1.2, 0.4, 1.9}},
    {"plant", {0.5, 0.5, 1.4}},  {"box", {0.6, 0.6, 0.6}},
};

constexpr double kKeepClearM = 1.5;
constexpr int kAttemptsPerPiece = 60;

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The footprint's corners and a sampling of its inside, in the plane.
std::vector<Eigen::Vector2d> FootprintSamples(const FurnitureBox& box, double step) {
  const Eigen::Rotation2Dd turn(box.yaw);
  const Eigen::Vector2d half = box.half_extents.head<2>();
  const int nx = std::max(1, static_cast<int>(std::ceil(2 * half.x() / step)));
  const int ny = std::max(1, static_cast<int>(std::ceil(2 * half.y() / step)));
  std::vector<Eigen::Vector2d> samples;
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const Eigen::Vector2d local(-half.x() + 2 * half.x() * i / nx,
                                  -half.y() + 2 * half.y() * j / ny);
      samples.push_back(box.center.head<2>() + turn * local);
    }
  }
  return samples;
}

class Placer {
 public:
  Placer(const FurnitureLayout& layout, const guidance::OccupancyGrid& bare,
         const std::function<double(const Eigen::Vector2d&)>& floor_z, std::uint64_t seed)
      : layout_(layout), bare_(bare), floor_z_(floor_z), rng_(seed ^ 0x6675726e6974757eull) {}

  void PlaceMedium() {
    if (layout_.zones.empty()) return;
    std::vector<double> areas;
    for (const auto& z : layout_.zones) areas.push_back(z.volume());
    std::discrete_distribution<int> zone(areas.begin(), areas.end());
    std::uniform_int_distribution<int> kind(0, std::size(kKinds) - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int piece = 0; piece < layout_.count; ++piece) {
      for (int attempt = 0; attempt < kAttemptsPerPiece; ++attempt) {
        const Eigen::AlignedBox2d& z = layout_.zones[zone(rng_)];
        const Eigen::Vector2d at =
            z.min() + Eigen::Vector2d(unit(rng_), unit(rng_)).cwiseProduct(z.sizes());
        const FurnitureBox box = Piece(kKinds[kind(rng_)], at, unit(rng_) * M_PI);
        if (Fits(box)) {
          pieces_.push_back(box);
          break;
        }
      }
    }
  }

  // Shelves side by side across the block, wall to wall.
  void Close(const Eigen::AlignedBox2d& block) {
    const Eigen::Vector2d size = block.sizes();
    const bool along_x = size.x() >= size.y();
    const double length = along_x ? size.x() : size.y();
    const int n = std::max(1, static_cast<int>(std::ceil(length / 1.2)));
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d lo = block.min(), hi = block.max();
      (along_x ? lo.x() : lo.y()) = (along_x ? block.min().x() : block.min().y()) + length * i / n;
      (along_x ? hi.x() : hi.y()) =
          (along_x ? block.min().x() : block.min().y()) + length * (i + 1) / n;
      FurnitureBox box;
      const Eigen::Vector2d c = 0.5 * (lo + hi);
      box.half_extents << 0.5 * (hi - lo), 0.95;
      box.center << c, floor_z_(c) + box.half_extents.z();
      pieces_.push_back(box);
    }
  }

  std::mt19937_64& rng() { return rng_; }
  std::vector<FurnitureBox> Take() { return std::move(pieces_); }

 private:
  FurnitureBox Piece(const PieceKind& kind, const Eigen::Vector2d& at, double yaw) const {
    FurnitureBox box;
    box.half_extents = 0.5 * kind.size;
    box.center << at, floor_z_(at) + box.half_extents.z();
    box.yaw = yaw;
    return box;
  }

  // On free floor, off the pathways' clear bands and the starts and exit,
  // and apart from the pieces already placed.
  bool Fits(const FurnitureBox& box) const {
    for (const Eigen::Vector2d& p : FootprintSamples(box, 0.5 * bare_.resolution)) {
      if (!bare_.FreeAt(p)) return false;
      for (const auto& line : layout_.pathways) {
        for (std::size_t i = 1; i < line.size(); ++i) {
          if (SegmentDistance(p, line[i - 1], line[i]) < 0.5 * layout_.clear_width_m) return false;
        }
      }
      for (const Eigen::Vector2d& q : layout_.keep_clear) {
        if ((p - q).norm() < kKeepClearM) return false;
      }
    }
    const double reach = box.half_extents.head<2>().norm();
    for (const FurnitureBox& other : pieces_) {
      if ((other.center - box.center).head<2>().norm() <
          reach + other.half_extents.head<2>().norm()) {
        return false;
      }
    }
    return true;
  }

  const FurnitureLayout& layout_;
  const guidance::OccupancyGrid& bare_;
  const std::function<double(const Eigen::Vector2d&)>& floor_z_;
  std::mt19937_64 rng_;
  std::vector<FurnitureBox> pieces_;
};

}  // namespace

const char* ToString(Messiness level) {
  switch (level) {
    case Messiness::kZero: return "zero";
    case Messiness::kMedium: return "medium";
    case Messiness::kHigh: return "high";
  }
  return "?";
}

bool ParseMessiness(const std::string& text, Messiness* level) {
  for (Messiness m : {Messiness::kZero, Messiness::kMedium, Messiness::kHigh}) {
    if (text == ToString(m)) {
      *level = m;
      return true;
    }
  }
  return false;
}

std::vector<FurnitureBox> PlaceFurniture(
    const FurnitureLayout& layout, Messiness level, std::uint64_t seed,
    const guidance::OccupancyGrid& bare,
    const std::function<double(const Eigen::Vector2d&)>& floor_z,
    std::vector<int>* blocked_pathways) {
  if (blocked_pathways) blocked_pathways->clear();
  if (level == Messiness::kZero) return {};
  Placer placer(layout, bare, floor_z, seed);
  placer.PlaceMedium();
  if (level == Messiness::kHigh) {
    if (layout.blocks.size() < 2) {
      throw std::invalid_argument("high messiness needs at least two furniture blocks");
    }
    std::vector<int> order(layout.blocks.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), placer.rng());
    order.resize(2);
    std::sort(order.begin(), order.end());
    for (int b : order) placer.Close(layout.blocks[b]);
    if (blocked_pathways) *blocked_pathways = order;
  }
  return placer.Take();
}

}  // namespace evacsim::engine
