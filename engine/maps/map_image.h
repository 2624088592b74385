// The image of a map_server map: a grey PGM or PNG. Its header is read here
// first, so that an oversized image is refused before any pixel is
// allocated, and OpenCV decodes the pixels.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace evacsim::engine {

// Grey values as the file holds them: a pixel's shade is value / maxval.
struct MapImage {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> values;  // row-major from the top row
};

// The largest image read, in pixels and on a side.
inline constexpr std::uint64_t kMaxMapImagePixels = std::uint64_t{1} << 30;
inline constexpr std::uint64_t kMaxMapImageSide = std::uint64_t{1} << 20;

// Reads `path`: a PGM, binary (P5, 8-bit, or 16-bit big-endian when maxval >
// 255) or ASCII (P2), with '#' comments in the header, or a grey PNG (colour
// type 0, any bit depth; a PNG's maxval is 255, or 65535 at 16 bits).
// OpenCV reads an ASCII value above maxval as maxval. Throws MapError
// (map_server.h) "PATH: problem" for a file that cannot be read, an unknown
// format, a bad header, an image larger than the limits above, a truncated
// binary raster, a binary value above maxval and pixels OpenCV cannot decode.
MapImage ReadMapImage(const std::filesystem::path& path);

}  // namespace evacsim::engine
