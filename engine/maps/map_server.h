// ROS map_server maps (a YAML file and its image): read into the planner's
// grid, with the semantics of nav2_map_server's map_io (which keeps those of
// ROS 1 map_server for grey images), and written from a grid.
//
// YAML keys, as map_server requires them:
//   image            the PGM or PNG, relative to the YAML's folder unless
//                    absolute
//   resolution       metres per cell, finite and > 0
//   origin           [x, y, yaw]: the map-frame pose of the lower-left pixel;
//                    yaw must be 0 (|yaw| <= 1e-9 rad), since OccupancyGrid
//                    cannot represent a rotated map
//   negate           0/1 or false/true
//   occupied_thresh  in [0, 1], greater than free_thresh
//   free_thresh      in [0, 1]
//   mode             optional: trinary (default), scale or raw
// Other keys are ignored, as map_server ignores them.
//
// Images: grey PGM and PNG, decoded by OpenCV (map_image.h has the formats).
// Image row 0 is the top of the map (the largest y): pixel (row r, column c)
// becomes grid cell (c, height-1-r).
//
// Cells, with shade = value / maxval (a PNG's maxval is 255, or 65535):
//   trinary, scale: occ = negate ? shade : 1 - shade; occ > occupied_thresh is
//     kOccupied, occ < free_thresh is kFree, anything else kUnknown. (map_server
//     scales the values in between to 1..99 in scale mode; the grid has no
//     such values, and for an image without alpha the two modes agree on
//     every free and occupied cell, so scale's in-between cells are kUnknown.)
//   raw: the pixel is an occupancy percentage, v = round(255 * shade), and
//     negate is ignored, as in nav2. v > 100 is kUnknown (map_server's -1);
//     otherwise v >= 100 * occupied_thresh is kOccupied,
//     v <= 100 * free_thresh is kFree, and the rest kUnknown. So 0 is always
//     free and 100 always occupied.
// Unknown cells stay kUnknown; the planner treats them as obstacles.
//
// Note the usual map_saver thresholds: an unknown pixel (205) has occ = 0.196,
// so with free_thresh 0.25 (nav2's map_saver default) map_server reads it as
// free, and with 0.196 (ROS 1's) as unknown.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

// A map that cannot be read. The message is one line, "FILE: problem" or
// "FILE:LINE: problem", where FILE is the YAML or the image path as given or
// resolved, e.g.
// "maps/depot.yaml:6: unknown mode 'fancy' (expected trinary, scale or raw)".
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws MapError for a missing or unreadable file, malformed YAML, a missing
// or invalid key, an unknown mode, a bad image (see ReadMapImage) and a map
// with no free cell.
guidance::OccupancyGrid LoadMapServerMap(const std::filesystem::path& yaml_path);

// Writes `grid` as a map_server map: the YAML at yaml_path and a binary PGM
// named after it (yaml stem + ".pgm") in the same folder, which the YAML names
// by that relative name. Trinary: occupied 0, free 254, unknown 205, with
// negate 0, occupied_thresh 0.65 and free_thresh 0.196 (ROS 1 map_saver's, so
// that 205 reads back as unknown), and origin [x, y, 0]. LoadMapServerMap
// reads back the same grid. Each file is written with WriteFileAtomically (the
// image first), so a failed write leaves no partial file. Throws
// std::invalid_argument for an inconsistent grid and std::runtime_error
// (from WriteFileAtomically) when a file cannot be written.
void WritePgmMap(const guidance::OccupancyGrid& grid, const std::filesystem::path& yaml_path);

}  // namespace evacsim::engine
