#include "engine/pictures/png_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/pictures/raster.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ListDir;
using testing::ReadText;
using testing::TempDir;

// A minimal PNG reader, independent of the writer: checks the signature and
// every chunk's CRC, reads IHDR, joins the IDATs, inflates them and undoes
// filter type 0 (the only one the writer uses; any other fails the test).
struct DecodedPng {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bit_depth = 0;
  int color_type = 0;
  int compression = 0;
  int filter = 0;
  int interlace = 0;
  std::vector<std::string> chunk_types;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
};

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

::testing::AssertionResult Decode(const std::string& png, DecodedPng* out) {
  const std::string signature("\x89PNG\r\n\x1a\n", 8);
  if (png.compare(0, 8, signature) != 0) return ::testing::AssertionFailure() << "bad signature";
  std::string idat;
  std::size_t at = 8;
  while (at < png.size()) {
    if (at + 12 > png.size()) return ::testing::AssertionFailure() << "truncated chunk at " << at;
    const std::uint32_t length = BigEndian32(png, at);
    if (at + 12 + length > png.size()) return ::testing::AssertionFailure() << "chunk overruns";
    const std::string type = png.substr(at + 4, 4);
    const std::string data = png.substr(at + 8, length);
    const std::uint32_t stored_crc = BigEndian32(png, at + 8 + length);
    const uLong crc = crc32(crc32(0L, Z_NULL, 0),
                            reinterpret_cast<const Bytef*>(png.data() + at + 4), length + 4);
    if (crc != stored_crc) return ::testing::AssertionFailure() << "bad CRC in " << type;
    out->chunk_types.push_back(type);
    if (type == "IHDR") {
      if (length != 13) return ::testing::AssertionFailure() << "IHDR length " << length;
      out->width = BigEndian32(data, 0);
      out->height = BigEndian32(data, 4);
      out->bit_depth = std::uint8_t(data[8]);
      out->color_type = std::uint8_t(data[9]);
      out->compression = std::uint8_t(data[10]);
      out->filter = std::uint8_t(data[11]);
      out->interlace = std::uint8_t(data[12]);
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + length;
  }
  const std::size_t stride = std::size_t(out->width) * 3;
  std::vector<std::uint8_t> raw((stride + 1) * out->height + 1);  // one spare byte: no overrun
  uLongf raw_size = raw.size();
  const int status =
      uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()), idat.size());
  if (status != Z_OK) return ::testing::AssertionFailure() << "inflate failed: " << status;
  if (raw_size != (stride + 1) * out->height) {
    return ::testing::AssertionFailure() << "inflated " << raw_size << " bytes";
  }
  out->rgb.clear();
  for (std::uint32_t y = 0; y < out->height; ++y) {
    const std::uint8_t* row = &raw[y * (stride + 1)];
    if (row[0] != 0)
      return ::testing::AssertionFailure() << "row " << y << " filter " << int(row[0]);
    out->rgb.insert(out->rgb.end(), row + 1, row + 1 + stride);
  }
  return ::testing::AssertionSuccess();
}

// A deterministic pattern that compresses badly (so big images need several
// IDAT chunks) and distinguishes x, y and channel.
Raster Pattern(int w, int h) {
  Raster image(w, h);
  std::uint32_t state = 12345;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      image.Set(x, y, {std::uint8_t(x * 7 + y), std::uint8_t(state >> 24), std::uint8_t(y * 3)});
    }
  }
  return image;
}

TEST(EncodePng, SignatureHeaderAndChunkOrder) {
  DecodedPng png;
  ASSERT_TRUE(Decode(EncodePng(Raster(7, 5, {1, 2, 3})), &png));
  EXPECT_EQ(png.width, 7u);
  EXPECT_EQ(png.height, 5u);
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, 2);  // RGB
  EXPECT_EQ(png.compression, 0);
  EXPECT_EQ(png.filter, 0);
  EXPECT_EQ(png.interlace, 0);
  EXPECT_THAT(png.chunk_types, ElementsAre("IHDR", "IDAT", "IEND"));
}

TEST(EncodePng, DecodesBackToTheExactPixels) {
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{7, 5}, std::pair{3, 40}, std::pair{64, 1}}) {
    const Raster image = Pattern(w, h);
    DecodedPng png;
    ASSERT_TRUE(Decode(EncodePng(image), &png)) << w << "x" << h;
    EXPECT_EQ(png.rgb, image.pixels()) << w << "x" << h;
  }
}

TEST(EncodePng, LargeImagesSpanSeveralIdatChunks) {
  const Raster image = Pattern(800, 600);  // ~1.4 MB of nearly incompressible bytes
  DecodedPng png;
  ASSERT_TRUE(Decode(EncodePng(image), &png));
  EXPECT_GT(std::count(png.chunk_types.begin(), png.chunk_types.end(), "IDAT"), 1);
  EXPECT_EQ(png.chunk_types.front(), "IHDR");
  EXPECT_EQ(png.chunk_types.back(), "IEND");
  EXPECT_EQ(png.rgb, image.pixels());
}

TEST(WritePng, WritesTheEncodedBytes) {
  TempDir dir;
  const Raster image = Pattern(9, 4);
  WritePng(dir / "map.png", image);
  EXPECT_EQ(ReadText(dir / "map.png"), EncodePng(image));
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("map.png"));
}

TEST(WritePng, UnwritablePathThrowsNamingItAndLeavesNoFile) {
  TempDir dir;
  const auto blocker = dir.Write("not_a_dir", "x");
  const auto path = blocker / "x.png";
  try {
    WritePng(path, Raster(2, 2));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  std::error_code ec;
  EXPECT_FALSE(std::filesystem::exists(path, ec));
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("not_a_dir"));
  EXPECT_EQ(ReadText(blocker), "x");
}

}  // namespace
}  // namespace evacsim::engine
