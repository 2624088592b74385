// PNG output for Raster: 8-bit RGB, no interlace, written with zlib.
#pragma once

#include <filesystem>
#include <string>

#include "engine/pictures/raster.h"

namespace evacsim::engine {

// The PNG file's bytes: the signature, IHDR (8-bit RGB, no interlace), the
// zlib-compressed rows (each with filter type 0) in IDAT chunks of at most
// 1 MiB, and IEND, every chunk with its CRC-32. Throws std::runtime_error if zlib fails.
std::string EncodePng(const Raster& image);

// Writes EncodePng(image) to `path` with WriteFileAtomically: the file is
// complete or absent. Throws std::runtime_error with a one-line message naming
// the path on failure.
void WritePng(const std::filesystem::path& path, const Raster& image);

}  // namespace evacsim::engine
