// The top-down picture of a map: `evacsim map` writes it as map.png (the grid,
// ellipses, route graph and turning points), and `evacsim run` reuses it for
// trajectory.png (adding the human and UAV paths and the exit).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/pictures/canvas.h"
#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

// What to draw over the grid, as plain data in the map frame (metres). Every
// part is optional: an empty vector or an empty optional draws nothing.
struct MapPictureContent {
  struct Turn {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    std::string type;  // "quarter", "T", "cross" or "other"
  };

  std::vector<guidance::Ellipse> ellipses;  // thin outlines, colours cycling
  std::vector<Eigen::Vector2d> nodes;       // route-graph nodes: small blue dots
  std::vector<std::pair<int, int>> edges;   // indices into nodes: thin light blue
  std::vector<Turn> turns;                  // filled circles coloured by type
  std::vector<Eigen::Vector2d> route;       // a polyline: thick green
  std::vector<Eigen::Vector2d> human_path;  // a polyline: black
  std::vector<Eigen::Vector2d> uav_path;    // a polyline: red
  std::optional<Eigen::Vector2d> start;     // a green dot
  std::optional<Eigen::Vector2d> goal;      // a red dot with a flag (the exit)
  // The grid with obstacles inflated by the UAV radius, if given: the cells it
  // adds are drawn light grey. Not owned; it must have the grid's size.
  const guidance::OccupancyGrid* inflated = nullptr;
  // A box listing the turn types (and the paths and markers drawn) with their
  // colours, in the corner where it hides the least.
  bool legend = true;
};

// The colours of the picture.
namespace map_colors {
inline constexpr Rgb kFree{255, 255, 255};
inline constexpr Rgb kOccupied{64, 64, 64};
inline constexpr Rgb kUnknown{128, 128, 128};
inline constexpr Rgb kInflated{200, 200, 200};
inline constexpr Rgb kEdge{140, 180, 230};
inline constexpr Rgb kNode{20, 60, 200};
inline constexpr Rgb kRoute{0, 170, 0};
inline constexpr Rgb kHumanPath{0, 0, 0};
inline constexpr Rgb kUavPath{220, 0, 0};
inline constexpr Rgb kStart{0, 200, 0};
inline constexpr Rgb kGoal{230, 0, 0};
inline constexpr Rgb kQuarter{255, 140, 0};  // orange
inline constexpr Rgb kT{255, 0, 255};        // magenta
inline constexpr Rgb kCross{0, 200, 220};    // cyan
inline constexpr Rgb kOther{130, 0, 170};    // purple
inline constexpr Rgb kOutline{30, 30, 30};   // rings around markers, legend frame and text
}  // namespace map_colors

// The colour of a turn type; throws std::invalid_argument for a type other
// than "quarter", "T", "cross" or "other".
Rgb TurnColor(std::string_view type);
// The outline colour of ellipse number `index` (a palette of 8, cycling).
Rgb EllipseColor(std::size_t index);

// The map frame to pixel transform of the picture. Pixels per cell: the
// largest integer (at least 1) that keeps the grid's longer side within
// max_pixels, or, for a grid longer than max_pixels cells, the fraction that
// makes it exactly max_pixels. Depot (604 x 307 cells) gets 2 at the default.
// Throws std::invalid_argument for an empty or inconsistent grid or
// max_pixels < 1.
PixelFrame MapPictureFrame(const guidance::OccupancyGrid& grid, int max_pixels = 1600);

// The picture (a canvas, see canvas.h), with MapPictureFrame's size and
// transform: the top row is the largest y. Free cells white, occupied dark grey, unknown mid grey
// (when downscaling, a pixel shows the darkest cell it covers, so thin walls stay); then the graph
// edges, ellipses, nodes, route, paths, turning points, start, goal and legend, in that order.
// Throws std::invalid_argument on bad input: see MapPictureFrame, and an edge index out of range,
// an unknown turn type, a malformed ellipse, or an inflated grid of another size.
cv::Mat DrawMapPicture(const guidance::OccupancyGrid& grid, const MapPictureContent& content,
                       int max_pixels = 1600);

}  // namespace evacsim::engine
