#include "engine/pictures/png_writer.h"

#include <zlib.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/common/atomic_file.h"

namespace evacsim::engine {

namespace {

void AppendBigEndian32(std::string* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<char>((v >> shift) & 0xFF));
}

// Length, type, data, and the CRC-32 of type and data.
void AppendChunk(std::string* out, std::string_view type, std::string_view data) {
  AppendBigEndian32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out->size();
  out->append(type);
  out->append(data);
  uLong crc = crc32(0L, Z_NULL, 0);
  // crc32 takes a uInt length; chunks are at most 1 MiB.
  crc = crc32(crc, reinterpret_cast<const Bytef*>(out->data() + start),
              static_cast<uInt>(out->size() - start));
  AppendBigEndian32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::string EncodePng(const Raster& image) {
  const int w = image.width();
  const int h = image.height();
  const std::size_t row_bytes = std::size_t(w) * 3;

  // Each row: filter type 0 (none), then the RGB bytes.
  std::string raw;
  raw.reserve((row_bytes + 1) * h);
  const char* pixels = reinterpret_cast<const char*>(image.pixels().data());
  for (int y = 0; y < h; ++y) {
    raw.push_back('\0');
    raw.append(pixels + y * row_bytes, row_bytes);
  }

  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(compressed_size, '\0');
  const int status =
      compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 6);
  if (status != Z_OK) {
    throw std::runtime_error("PNG encoding failed: zlib error " + std::to_string(status));
  }
  compressed.resize(compressed_size);

  std::string ihdr;
  AppendBigEndian32(&ihdr, static_cast<std::uint32_t>(w));
  AppendBigEndian32(&ihdr, static_cast<std::uint32_t>(h));
  ihdr.push_back(8);  // bit depth
  ihdr.push_back(2);  // colour type: RGB
  ihdr.push_back(0);  // compression: deflate
  ihdr.push_back(0);  // filter method 0
  ihdr.push_back(0);  // no interlace

  std::string png("\x89PNG\r\n\x1a\n", 8);
  AppendChunk(&png, "IHDR", ihdr);
  // IDAT chunks of at most 1 MiB: a decoder joins them, and a chunk's length
  // stays far below PNG's 2^31 - 1 limit for any raster.
  constexpr std::size_t kIdatBytes = std::size_t(1) << 20;
  const std::string_view stream(compressed);
  for (std::size_t at = 0; at < stream.size(); at += kIdatBytes) {
    AppendChunk(&png, "IDAT", stream.substr(at, kIdatBytes));
  }
  AppendChunk(&png, "IEND", "");
  return png;
}

void WritePng(const std::filesystem::path& path, const Raster& image) {
  std::string png;
  try {
    png = EncodePng(image);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write '" + path.string() + "': " + e.what());
  }
  WriteFileAtomically(path, png);
}

}  // namespace evacsim::engine
