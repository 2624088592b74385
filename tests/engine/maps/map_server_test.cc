#include "engine/maps/map_server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/shared_data.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;
using guidance::OccupancyGrid;
using ::testing::HasSubstr;
using testing::ReadText;
using testing::SharedData;
using ::testing::StartsWith;
using testing::TempDir;

const fs::path kDepotYaml = SharedData("maps/depot.yaml");
const fs::path kDepotPgm = SharedData("maps/depot.pgm");

// depot.pgm read here without the loader: an 8-bit P5 without comments.
struct RawPgm {
  int width = 0, height = 0, maxval = 0;
  std::vector<std::uint8_t> pixels;  // row 0 is the image's top row
  std::uint8_t at(int row, int column) const { return pixels[std::size_t(row) * width + column]; }
};

RawPgm ReadDepotPgm() {
  const std::string data = ReadText(kDepotPgm);
  std::istringstream in(data);
  std::string magic;
  RawPgm pgm;
  in >> magic >> pgm.width >> pgm.height >> pgm.maxval;
  EXPECT_EQ(magic, "P5") << "cannot read " << kDepotPgm;
  if (!in || magic != "P5") return RawPgm{};
  const std::size_t start = static_cast<std::size_t>(in.tellg()) + 1;
  const std::string raster = data.substr(start);
  pgm.pixels.assign(raster.begin(), raster.end());
  EXPECT_EQ(pgm.pixels.size(), std::size_t(pgm.width) * pgm.height);
  return pgm;
}

const char kThresholds[] = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";

// A map YAML naming `image`, with the given extra lines.
std::string MapYaml(const std::string& image, const std::string& rest = "") {
  return "image: " + image + "\nresolution: 0.05\norigin: [0.0, 0.0, 0]\n" + kThresholds + rest;
}

// The MapError message LoadMapServerMap gives, or a failure.
std::string LoadError(const fs::path& yaml) {
  try {
    LoadMapServerMap(yaml);
  } catch (const MapError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a MapError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for " << yaml;
  return "";
}

int Count(const OccupancyGrid& grid, std::uint8_t value) {
  int count = 0;
  for (const std::uint8_t cell : grid.cells) count += cell == value;
  return count;
}

// The cells of a `width`-wide grid from the image's rows, top row first.
std::vector<std::uint8_t> CellsFromTop(const std::vector<std::vector<std::uint8_t>>& rows) {
  std::vector<std::uint8_t> cells;
  for (auto row = rows.rbegin(); row != rows.rend(); ++row) {
    cells.insert(cells.end(), row->begin(), row->end());
  }
  return cells;
}

constexpr std::uint8_t F = OccupancyGrid::kFree;
constexpr std::uint8_t O = OccupancyGrid::kOccupied;
constexpr std::uint8_t U = OccupancyGrid::kUnknown;

TEST(MapServerSharedData, LoadsDepotWithItsSizeOriginAndOrientation) {
  EVACSIM_REQUIRE_SHARED_DATA(kDepotYaml);
  const OccupancyGrid grid = LoadMapServerMap(kDepotYaml);
  EXPECT_EQ(grid.width, 604);
  EXPECT_EQ(grid.height, 307);
  EXPECT_EQ(grid.resolution, 0.05);
  EXPECT_EQ(grid.origin, Eigen::Vector2d(0.0, 0.0));
  ASSERT_EQ(grid.cells.size(), 604u * 307u);
  EXPECT_TRUE(grid.CellCenter(0, 0).isApprox(Eigen::Vector2d(0.025, 0.025)));

  // Every cell against the raw bytes: image (row r, column c) is grid
  // (c, height-1-r). With depot's thresholds (0.65, 0.25) a pixel is occupied
  // when (255 - v) / 255 > 0.65 and free when < 0.25, so 0 is occupied and
  // both 254 and 205 (occ 0.196) are free, as map_server reads them.
  const RawPgm pgm = ReadDepotPgm();
  ASSERT_EQ(pgm.width, grid.width);
  ASSERT_EQ(pgm.height, grid.height);
  int mismatches = 0, mirrored_mismatches = 0;
  for (int r = 0; r < pgm.height; ++r) {
    for (int c = 0; c < pgm.width; ++c) {
      const double occ = (255.0 - pgm.at(r, c)) / 255.0;
      const std::uint8_t expected = occ > 0.65 ? O : occ < 0.25 ? F : U;
      mismatches += grid.at(c, grid.height - 1 - r) != expected;
      mirrored_mismatches += grid.at(c, r) != expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(mirrored_mismatches, 1000) << "the flip test is vacuous";

  // A few cells by hand. Image row 0 is the top: grid y = 306.
  EXPECT_EQ(pgm.at(0, 0), 205);
  EXPECT_EQ(grid.at(0, 306), F);
  for (int r = 0; r < pgm.height; ++r) {
    for (int c = 0; c < pgm.width; c += 37) {
      const std::uint8_t v = pgm.at(r, c);
      ASSERT_EQ(grid.at(c, pgm.height - 1 - r), v == 0 ? O : F) << "row " << r << " column " << c;
    }
  }

  // depot's pixels are 0, 205 and 254 only, so no cell is unknown.
  EXPECT_EQ(Count(grid, O), 5947);
  EXPECT_EQ(Count(grid, F), 170587 + 8894);
  EXPECT_EQ(Count(grid, U), 0);
}

// With ROS 1 map_saver's free_thresh (0.196) depot's grey pixels (205) are
// unknown: the same image through an absolute image path.
TEST(MapServerSharedData, DepotGreyIsUnknownWithRos1Thresholds) {
  EVACSIM_REQUIRE_SHARED_DATA(kDepotPgm);
  const TempDir dir;
  const fs::path yaml = dir.Write(
      "depot.yaml", "image: " + kDepotPgm.string() +
                        "\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
                        "0.65\nfree_thresh: 0.196\nmode: trinary\n");
  const OccupancyGrid grid = LoadMapServerMap(yaml);
  EXPECT_EQ(Count(grid, O), 5947);
  EXPECT_EQ(Count(grid, F), 170587);
  EXPECT_EQ(Count(grid, U), 8894);
  const RawPgm pgm = ReadDepotPgm();
  for (int r = 0; r < pgm.height; r += 3) {
    for (int c = 0; c < pgm.width; c += 3) {
      const std::uint8_t v = pgm.at(r, c);
      ASSERT_EQ(grid.at(c, pgm.height - 1 - r), v == 0 ? O : v == 205 ? U : F);
    }
  }
}

TEST(MapServerSharedData, AsciiSixteenBitAndPngDepotLoadTheSame) {
  EVACSIM_REQUIRE_SHARED_DATA(kDepotYaml);
  const OccupancyGrid expected = LoadMapServerMap(kDepotYaml);
  const RawPgm pgm = ReadDepotPgm();
  const TempDir dir;

  // P2 with comments in the header and short lines.
  std::string p2 = "P2\n# CREATOR: map_server test\n" + std::to_string(pgm.width) + " # width\n" +
                   std::to_string(pgm.height) + "\n#maxval next\n255\n";
  for (std::size_t i = 0; i < pgm.pixels.size(); ++i) {
    p2 += std::to_string(pgm.pixels[i]) + ((i + 1) % 17 == 0 ? "\n" : " ");
  }
  dir.Write("ascii.pgm", p2);
  dir.Write("ascii.yaml", MapYaml("ascii.pgm"));

  // 16-bit big-endian P5, v * 257 (the same shade), with a comment.
  std::string p5 = "P5 # sixteen bits\n" + std::to_string(pgm.width) + " " +
                   std::to_string(pgm.height) + "\n65535\n";
  for (const std::uint8_t v : pgm.pixels) p5 += {static_cast<char>(v), static_cast<char>(v)};
  dir.Write("wide.pgm", p5);
  dir.Write("wide.yaml", MapYaml("wide.pgm"));

  // The same pixels as an 8-bit grey PNG.
  const cv::Mat png(pgm.height, pgm.width, CV_8UC1, const_cast<std::uint8_t*>(pgm.pixels.data()));
  ASSERT_TRUE(cv::imwrite((dir / "depot.png").string(), png));
  dir.Write("png.yaml", MapYaml("depot.png"));

  for (const char* name : {"ascii.yaml", "wide.yaml", "png.yaml"}) {
    SCOPED_TRACE(name);
    const OccupancyGrid grid = LoadMapServerMap(dir / name);
    EXPECT_EQ(grid.width, expected.width);
    EXPECT_EQ(grid.height, expected.height);
    EXPECT_EQ(grid.resolution, expected.resolution);
    EXPECT_EQ(grid.origin, expected.origin);
    EXPECT_TRUE(grid.cells == expected.cells);
  }
}

TEST(MapServer, ImagePathIsRelativeToTheYamlFolderAndOriginIsKept) {
  const TempDir dir;
  fs::create_directories(dir / "maps/images");
  dir.Write("maps/images/m.pgm", "P2 3 1 255 0 254 205");
  dir.Write("maps/m.yaml",
            "image: images/m.pgm\nresolution: 0.25\norigin: [-12.5, 3.75, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nsomething_else: ignored\n");
  const OccupancyGrid grid = LoadMapServerMap(dir / "maps/m.yaml");
  EXPECT_EQ(grid.width, 3);
  EXPECT_EQ(grid.height, 1);
  EXPECT_EQ(grid.resolution, 0.25);
  EXPECT_EQ(grid.origin, Eigen::Vector2d(-12.5, 3.75));
  EXPECT_EQ(grid.cells, (std::vector<std::uint8_t>{O, F, U}));
}

// A 6 x 2 P2 image: the top row is the grid's y = 1.
const char kSmallImage[] =
    "P2\n6 2\n255\n"
    "0 254 205 128 89 90\n"
    "191 192 255 64 166 165\n";

OccupancyGrid LoadSmall(const std::string& options) {
  const TempDir dir;
  dir.Write("small.pgm", kSmallImage);
  dir.Write("small.yaml",
            "image: small.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.25\n" +
                options);
  return LoadMapServerMap(dir / "small.yaml");
}

TEST(MapServer, TrinaryThresholdsAreStrict) {
  // occ = (255 - v) / 255: 0 -> 1, 254 -> .004, 205 -> .196, 128 -> .498,
  // 89 -> .651, 90 -> .647; 191 -> .251, 192 -> .247, 255 -> 0, 64 -> .749,
  // 166 -> .349, 165 -> .353.
  const OccupancyGrid grid = LoadSmall("negate: 0\nmode: trinary\n");
  EXPECT_EQ(grid.cells, CellsFromTop({{O, F, F, U, O, U}, {U, F, F, O, U, U}}));
  // No mode means trinary.
  EXPECT_EQ(LoadSmall("negate: 0\n").cells, grid.cells);
  // negate may be a YAML boolean.
  EXPECT_EQ(LoadSmall("negate: false\n").cells, grid.cells);
}

TEST(MapServer, NegateMakesDarkFree) {
  // occ = v / 255: 0 -> 0, 254 -> .996, 205 -> .804, 128 -> .502, 89 -> .349,
  // 90 -> .353; 191 -> .749, 192 -> .753, 255 -> 1, 64 -> .251, 166 -> .651,
  // 165 -> .647.
  const OccupancyGrid grid = LoadSmall("negate: 1\n");
  EXPECT_EQ(grid.cells, CellsFromTop({{F, O, O, U, U, U}, {O, O, O, U, O, U}}));
  EXPECT_EQ(LoadSmall("negate: true\nmode: trinary\n").cells, grid.cells);
}

TEST(MapServer, ScaleAgreesWithTrinaryAndLeavesInBetweenUnknown) {
  EXPECT_EQ(LoadSmall("negate: 0\nmode: scale\n").cells,
            CellsFromTop({{O, F, F, U, O, U}, {U, F, F, O, U, U}}));
  EXPECT_EQ(LoadSmall("negate: 1\nmode: scale\n").cells,
            CellsFromTop({{F, O, O, U, U, U}, {O, O, O, U, O, U}}));
}

TEST(MapServer, RawReadsOccupancyPercentages) {
  const TempDir dir;
  // Percentages; > 100 is unknown. free_thresh 0.25 -> <= 25 free,
  // occupied_thresh 0.65 -> >= 65 occupied, in between unknown.
  dir.Write("raw.pgm", "P2\n5 2\n255\n0 25 26 64 65\n100 101 255 205 254\n");
  for (const char* negate : {"0", "1"}) {  // raw ignores negate, as nav2 does
    SCOPED_TRACE(negate);
    dir.Write("raw.yaml", std::string("image: raw.pgm\nmode: raw\nresolution: 0.1\n"
                                      "origin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                      "free_thresh: 0.25\nnegate: ") +
                              negate + "\n");
    const OccupancyGrid grid = LoadMapServerMap(dir / "raw.yaml");
    EXPECT_EQ(grid.cells, CellsFromTop({{F, F, U, U, O}, {O, U, U, U, U}}));
  }
  // A 16-bit raw image is scaled to 0..255 first: round(255 v / 65535).
  std::string wide = "P5\n3 1\n65535\n";
  for (const int v : {0, 100 * 257, 101 * 257}) {
    wide += {static_cast<char>(v >> 8), static_cast<char>(v & 0xff)};
  }
  dir.Write("wide.pgm", wide);
  dir.Write("wide.yaml",
            "image: wide.pgm\nmode: raw\nresolution: 0.1\norigin: [0, 0, 0]\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.25\nnegate: 0\n");
  EXPECT_EQ(LoadMapServerMap(dir / "wide.yaml").cells, (std::vector<std::uint8_t>{F, O, U}));
}

TEST(MapServer, ShadeIsRelativeToMaxval) {
  const TempDir dir;
  // maxval 15: occ = (15 - v) / 15: 15 -> 0, 0 -> 1, 8 -> .467, 12 -> .2.
  dir.Write("m.pgm", "P2\n4 1\n15\n15 0 8 12\n");
  dir.Write("m.yaml", MapYaml("m.pgm"));
  EXPECT_EQ(LoadMapServerMap(dir / "m.yaml").cells, (std::vector<std::uint8_t>{F, O, U, F}));
  dir.Write("m.pgm", std::string("P5\n4 1\n15\n\x0f\x00\x08\x0c", 14));
  EXPECT_EQ(LoadMapServerMap(dir / "m.yaml").cells, (std::vector<std::uint8_t>{F, O, U, F}));

  // Exactly v / maxval, in both formats (OpenCV scales ASCII values to
  // 0..255 when maxval < 255): with maxval 7, v = 1 has occ 6 / 7 = .857143,
  // below occupied_thresh .858, where 36 / 255 (OpenCV's 1 * 255 / 7) would
  // be .858824, above it.
  const std::string yaml =
      "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.858\nfree_thresh: 0.25\n";
  dir.Write("m.yaml", yaml);
  dir.Write("m.pgm", "P2\n3 1\n7\n7 0 1\n");
  EXPECT_EQ(LoadMapServerMap(dir / "m.yaml").cells, (std::vector<std::uint8_t>{F, O, U}));
  dir.Write("m.pgm", std::string("P5\n3 1\n7\n\x07\x00\x01", 12));
  EXPECT_EQ(LoadMapServerMap(dir / "m.yaml").cells, (std::vector<std::uint8_t>{F, O, U}));
}

// Every grey value, as a binary PGM and as 8- and 16-bit grey PNGs (written
// by OpenCV), read through each mode: the same grids.
TEST(MapServer, PngMapsLoadTheSameGridsAsPgm) {
  const TempDir dir;
  cv::Mat grey(8, 32, CV_8UC1);
  for (int v = 0; v < 256; ++v) grey.at<std::uint8_t>(v / 32, v % 32) = std::uint8_t(v);
  dir.Write("m.pgm", "P5\n32 8\n255\n" + std::string(grey.ptr<char>(0), 256));
  ASSERT_TRUE(cv::imwrite((dir / "m8.png").string(), grey));
  cv::Mat wide;
  grey.convertTo(wide, CV_16U, 257.0);  // the same shades
  ASSERT_TRUE(cv::imwrite((dir / "m16.png").string(), wide));
  ASSERT_EQ(ReadText(dir / "m16.png").substr(24, 2), std::string("\x10\x00", 2));  // 16-bit grey

  for (const char* options : {"negate: 0\nmode: trinary\n", "negate: 1\nmode: trinary\n",
                              "negate: 0\nmode: scale\n", "negate: 0\nmode: raw\n"}) {
    SCOPED_TRACE(options);
    const auto load = [&](const std::string& image) {
      dir.Write("m.yaml", "image: " + image +
                              "\nresolution: 0.1\norigin: [1, 2, 0]\noccupied_thresh: 0.65\n"
                              "free_thresh: 0.25\n" +
                              options);
      return LoadMapServerMap(dir / "m.yaml");
    };
    const OccupancyGrid expected = load("m.pgm");
    EXPECT_GT(Count(expected, F), 0);
    EXPECT_GT(Count(expected, O), 0);
    EXPECT_GT(Count(expected, U), 0);
    for (const char* png : {"m8.png", "m16.png"}) {
      const OccupancyGrid grid = load(png);
      EXPECT_EQ(grid.width, 32) << png;
      EXPECT_EQ(grid.height, 8) << png;
      EXPECT_EQ(grid.origin, Eigen::Vector2d(1.0, 2.0)) << png;
      EXPECT_TRUE(grid.cells == expected.cells) << png;
    }
  }
}

// A 1-bit grey PNG: OpenCV widens it to 0 and 255, black and white.
TEST(MapServer, OneBitPngReadsAsBlackAndWhite) {
  const TempDir dir;
  cv::Mat bits(1, 3, CV_8UC1);
  bits.at<std::uint8_t>(0, 0) = 255;
  bits.at<std::uint8_t>(0, 1) = 0;
  bits.at<std::uint8_t>(0, 2) = 255;
  ASSERT_TRUE(cv::imwrite((dir / "m.png").string(), bits, {cv::IMWRITE_PNG_BILEVEL, 1}));
  ASSERT_EQ(ReadText(dir / "m.png")[24], 1);  // bit depth
  dir.Write("m.yaml", MapYaml("m.png"));
  EXPECT_EQ(LoadMapServerMap(dir / "m.yaml").cells, (std::vector<std::uint8_t>{F, O, F}));
}

// ------------------------------------------------------------ bad input

// A small valid map in `dir`, m.yaml + m.pgm, with YAML `yaml`.
fs::path WriteMap(const TempDir& dir, const std::string& yaml,
                  const std::string& pgm = "P2 2 1 255 254 0") {
  dir.Write("m.pgm", pgm);
  return dir.Write("m.yaml", yaml);
}

TEST(MapServerErrors, MissingYaml) {
  const TempDir dir;
  const fs::path yaml = dir / "absent.yaml";
  EXPECT_EQ(LoadError(yaml), yaml.string() + ": cannot read map file: No such file or directory");
}

TEST(MapServerErrors, UnreadableYaml) {
  const TempDir dir;  // tests run as root, so a folder stands in for a file we cannot read
  fs::create_directory(dir / "folder.yaml");
  EXPECT_EQ(LoadError(dir / "folder.yaml"),
            (dir / "folder.yaml").string() + ": cannot read map file: Is a directory");
  // A dangling symbolic link.
  fs::create_symlink(dir / "nowhere.yaml", dir / "link.yaml");
  EXPECT_EQ(LoadError(dir / "link.yaml"),
            (dir / "link.yaml").string() + ": cannot read map file: No such file or directory");
}

TEST(MapServerErrors, MalformedYaml) {
  const TempDir dir;
  const fs::path yaml = WriteMap(dir, "image: [m.pgm\nresolution: 0.05\n");
  const std::string message = LoadError(yaml);
  EXPECT_THAT(message, StartsWith(yaml.string() + ":2: "));  // the parser's line
  EXPECT_THAT(message, HasSubstr("sequence"));
  for (const char* text : {"", "just text\n", "- image\n- m.pgm\n"}) {
    WriteMap(dir, text);
    EXPECT_THAT(LoadError(yaml), StartsWith(yaml.string() + ": not a map_server map"));
  }
}

TEST(MapServerErrors, MissingKeys) {
  const TempDir dir;
  const std::vector<std::string> lines = {"image: m.pgm",          "resolution: 0.05",
                                          "origin: [0, 0, 0]",     "negate: 0",
                                          "occupied_thresh: 0.65", "free_thresh: 0.25"};
  for (std::size_t skip = 0; skip < lines.size(); ++skip) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i != skip) text += lines[i] + "\n";
    }
    const fs::path yaml = WriteMap(dir, text);
    const std::string key = lines[skip].substr(0, lines[skip].find(':'));
    EXPECT_EQ(LoadError(yaml), yaml.string() + ": missing key '" + key + "'");
  }
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm").replace(0, 12, "image:"));
  EXPECT_EQ(LoadError(yaml), yaml.string() + ":1: 'image' has no value");
  WriteMap(dir, MapYaml("\"\""));
  EXPECT_EQ(LoadError(yaml), yaml.string() + ":1: 'image' is empty");
}

TEST(MapServerErrors, UnknownMode) {
  const TempDir dir;
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm", "mode: fancy\n"));
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":7: unknown mode 'fancy' (expected trinary, scale or raw)");
  WriteMap(dir, MapYaml("m.pgm", "mode: Trinary\n"));  // map_server is case-sensitive
  EXPECT_THAT(LoadError(yaml), HasSubstr("unknown mode 'Trinary'"));
}

TEST(MapServerErrors, BadResolution) {
  const TempDir dir;
  const std::pair<const char*, const char*> cases[] = {{"0", "must be > 0"},
                                                       {"-0.05", "must be > 0"},
                                                       {".nan", "must be a finite number"},
                                                       {".inf", "must be a finite number"},
                                                       {"-.inf", "must be a finite number"},
                                                       {"fine", "must be a number"}};
  for (const auto& [value, problem] : cases) {
    SCOPED_TRACE(value);
    const fs::path yaml = WriteMap(dir, "image: m.pgm\nresolution: " + std::string(value) +
                                            "\norigin: [0, 0, 0]\n" + kThresholds);
    EXPECT_EQ(LoadError(yaml),
              yaml.string() + ":2: 'resolution' " + problem + " (got '" + value + "')");
  }
}

TEST(MapServerErrors, BadOrigin) {
  const TempDir dir;
  const std::string head = "image: m.pgm\nresolution: 0.05\n";
  fs::path yaml = WriteMap(dir, head + "origin: [0, 0]\n" + kThresholds);
  EXPECT_EQ(
      LoadError(yaml),
      yaml.string() + ":3: 'origin' must be [x, y, yaw], a list of 3 numbers (got a list of 2)");
  WriteMap(dir, head + "origin: 0\n" + kThresholds);
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":3: 'origin' must be [x, y, yaw], a list of 3 numbers (got '0')");
  WriteMap(dir, head + "origin: [0, .nan, 0]\n" + kThresholds);
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":3: 'origin[1]' must be a finite number (got '.nan')");
  WriteMap(dir, head + "origin: [0, 0, 0.5]\n" + kThresholds);
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":3: rotated maps are not supported (origin yaw 0.5, expected 0)");
  WriteMap(dir, head + "origin: [1.5, -2, -0.0]\n" + kThresholds);
  EXPECT_EQ(LoadMapServerMap(yaml).origin, Eigen::Vector2d(1.5, -2.0));
}

TEST(MapServerErrors, BadThresholdsAndNegate) {
  const TempDir dir;
  const std::string head = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  const auto thresholds = [&](const std::string& occupied, const std::string& free) {
    return WriteMap(
        dir, head + "negate: 0\noccupied_thresh: " + occupied + "\nfree_thresh: " + free + "\n");
  };
  const fs::path yaml = thresholds("1.5", "0.25");
  EXPECT_EQ(LoadError(yaml), yaml.string() + ":5: 'occupied_thresh' must be in [0, 1] (got '1.5')");
  thresholds("0.65", "-0.1");
  EXPECT_EQ(LoadError(yaml), yaml.string() + ":6: 'free_thresh' must be in [0, 1] (got '-0.1')");
  thresholds(".nan", "0.25");
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":5: 'occupied_thresh' must be a finite number (got '.nan')");
  thresholds("0.5", "0.7");
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":6: free_thresh (0.7) must be less than occupied_thresh (0.5)");
  thresholds("0.5", "0.5");
  EXPECT_THAT(LoadError(yaml), HasSubstr("must be less than occupied_thresh"));
  thresholds("1", "0.5");  // the extremes are allowed
  EXPECT_EQ(LoadMapServerMap(yaml).width, 2);
  thresholds("1", "0");  // allowed too, but then nothing is free (occ < 0)
  EXPECT_THAT(LoadError(yaml), StartsWith(yaml.string() + ": map has no free cell"));

  WriteMap(dir, head + "negate: maybe\noccupied_thresh: 0.65\nfree_thresh: 0.25\n");
  EXPECT_EQ(LoadError(yaml),
            yaml.string() + ":4: 'negate' must be 0, 1, true or false (got 'maybe')");
}

TEST(MapServerErrors, MissingImage) {
  const TempDir dir;
  const fs::path yaml = dir.Write("m.yaml", MapYaml("absent.pgm"));
  EXPECT_EQ(LoadError(yaml),
            (dir / "absent.pgm").string() + ": cannot read image: No such file or directory");
  fs::create_directory(dir / "folder.pgm");
  dir.Write("m.yaml", MapYaml("folder.pgm"));
  EXPECT_EQ(LoadError(yaml), (dir / "folder.pgm").string() + ": cannot read image: Is a directory");
}

TEST(MapServerErrors, BadMagicNumber) {
  const TempDir dir;
  const fs::path pgm = dir / "m.pgm";
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm"), "P6\n1 1\n255\n\x01\x02\x03");
  EXPECT_EQ(LoadError(yaml),
            pgm.string() + ": bad magic number 'P6' (expected P5 or P2, a grey PGM, or a PNG)");
  WriteMap(dir, MapYaml("m.pgm"), "GIF89a");
  EXPECT_EQ(LoadError(yaml),
            pgm.string() + ": bad magic number 'GI' (expected P5 or P2, a grey PGM, or a PNG)");
  WriteMap(dir, MapYaml("m.pgm"), std::string("\x89PNX", 5));
  EXPECT_THAT(LoadError(yaml), HasSubstr(": bad magic number '\\x89P'"));
  WriteMap(dir, MapYaml("m.pgm"), "P55 1 1 255 0");
  EXPECT_THAT(LoadError(yaml), HasSubstr(": bad magic number 'P55'"));
  WriteMap(dir, MapYaml("m.pgm"), "");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated header (0 bytes)");
}

// A 604 x 307 binary PGM header and `pixels` bytes of raster.
std::string TruncatedP5(std::size_t pixels) {
  return "P5\n604 307\n255\n" + std::string(pixels, '\xfe');
}

TEST(MapServerErrors, TruncatedImage) {
  const TempDir dir;
  const fs::path pgm = dir / "x.pgm";
  dir.Write("x.pgm", TruncatedP5(1200));
  const fs::path yaml = dir.Write("x.yaml", MapYaml("x.pgm"));
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated image: 1200 of 185428 pixels");

  dir.Write("x.pgm", "P5\n3 1\n65535\n\x01\x02\x03\x04\x05");  // 2.5 16-bit pixels
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated image: 2 of 3 pixels");
  dir.Write("x.pgm", "P5\n604 307\n255");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated image: 0 of 185428 pixels");
  // An ASCII raster is OpenCV's to count.
  dir.Write("x.pgm", "P2\n3 2\n255\n0 1 2\n3 4\n");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": cannot decode the pixels (truncated or malformed)");
}

TEST(MapServerErrors, TruncatedOrMalformedHeader) {
  const TempDir dir;
  const fs::path pgm = dir / "m.pgm";
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm"), "P5\n604");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated header: no height");
  WriteMap(dir, MapYaml("m.pgm"), "P5\n604 307 # no maxval\n");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": truncated header: no maxval");
  WriteMap(dir, MapYaml("m.pgm"), "P2\n60x4 307\n255\n");
  EXPECT_EQ(LoadError(yaml),
            pgm.string() + ": malformed width '60x4' (expected a non-negative integer)");
  WriteMap(dir, MapYaml("m.pgm"), "P2\n0 3\n255\n");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": width must be at least 1");
  WriteMap(dir, MapYaml("m.pgm"), "P2\n1 1\n70000\n0\n");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": maxval is too large (at most 65535)");
  WriteMap(dir, MapYaml("m.pgm"), "P2\n3 1\n255\n0 -1 2\n");
  EXPECT_EQ(LoadError(yaml), pgm.string() + ": cannot decode the pixels (truncated or malformed)");
}

TEST(MapServerErrors, ValueAboveMaxval) {
  const TempDir dir;
  const fs::path pgm = dir / "m.pgm";
  const fs::path yaml =
      WriteMap(dir, MapYaml("m.pgm"), std::string("P5\n3 1\n15\n\x00\xc8\x0f", 13));
  EXPECT_EQ(LoadError(yaml),
            pgm.string() + ": pixel value 200 at row 0, column 1 exceeds maxval 15");
  WriteMap(dir, MapYaml("m.pgm"), std::string("P5\n2 1\n1000\n\x03\xe8\x03\xe9", 16));
  EXPECT_EQ(LoadError(yaml),
            pgm.string() + ": pixel value 1001 at row 0, column 1 exceeds maxval 1000");
  // OpenCV reads an ASCII value above maxval as maxval: 300 is white here.
  WriteMap(dir, MapYaml("m.pgm"), "P2\n3 1\n255\n0 300 2\n");
  EXPECT_EQ(LoadMapServerMap(yaml).cells, (std::vector<std::uint8_t>{O, F, O}));
}

// The size comes from the header: a huge image is refused before its pixels
// are read or allocated (these files have none).
TEST(MapServerErrors, ImageTooLarge) {
  const TempDir dir;
  const fs::path image = dir / "m.pgm";
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm"), "P5\n40000 40000\n255\n");
  EXPECT_THAT(LoadError(yaml),
              StartsWith(image.string() + ": image too large: 40000 x 40000 pixels"));
  WriteMap(dir, MapYaml("m.pgm"), "P2\n40000 40000\n255\n");
  EXPECT_THAT(LoadError(yaml),
              StartsWith(image.string() + ": image too large: 40000 x 40000 pixels"));
  WriteMap(dir, MapYaml("m.pgm"), "P5\n2000000 1\n255\n");  // too wide for OpenCV
  EXPECT_THAT(LoadError(yaml),
              StartsWith(image.string() + ": image too large: 2000000 x 1 pixels"));

  // A PNG's signature and IHDR: 40000 x 40000, 8-bit grey.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x9c\x40\0\0\x9c\x40\x08\0\0\0\0", 29);
  png += std::string(4, '\0');  // a CRC, never checked this far
  WriteMap(dir, MapYaml("m.pgm"), png);
  EXPECT_THAT(LoadError(yaml),
              StartsWith(image.string() + ": image too large: 40000 x 40000 pixels"));
}

TEST(MapServerErrors, BadPng) {
  const TempDir dir;
  const fs::path image = dir / "m.png";
  const fs::path yaml = dir.Write("m.yaml", MapYaml("m.png"));
  // Colour: map_saver writes grey images, and so must the user.
  ASSERT_TRUE(cv::imwrite(image.string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(254, 254, 254))));
  EXPECT_EQ(LoadError(yaml),
            image.string() +
                ": PNG colour type 2 is not supported (expected a grey image, colour type 0)");

  ASSERT_TRUE(cv::imwrite(image.string(), cv::Mat(40, 40, CV_8UC1, cv::Scalar(254))));
  const std::string whole = ReadText(image);
  dir.Write("m.png", whole.substr(0, whole.size() / 2));
  EXPECT_EQ(LoadError(yaml),
            image.string() + ": cannot decode the pixels (truncated or malformed)");
  dir.Write("m.png", whole.substr(0, 20));
  EXPECT_EQ(LoadError(yaml), image.string() + ": truncated PNG header (20 bytes)");
  dir.Write("m.png", whole.substr(0, 8) + std::string("\0\0\0\x0dIHDX", 8) + whole.substr(16));
  EXPECT_EQ(LoadError(yaml),
            image.string() + ": malformed PNG header: it does not start with IHDR");
}

TEST(MapServerErrors, NoFreeCell) {
  const TempDir dir;
  const fs::path yaml = WriteMap(dir, MapYaml("m.pgm"), "P2 3 2 255 0 0 0 128 128 0");
  EXPECT_THAT(LoadError(yaml), StartsWith(yaml.string() + ": map has no free cell"));
  // With free_thresh 0.25, 205 is free: the same image is a map.
  WriteMap(dir, MapYaml("m.pgm"), "P2 3 2 255 0 0 0 205 0 0");
  EXPECT_EQ(Count(LoadMapServerMap(yaml), F), 1);
}

}  // namespace
}  // namespace evacsim::engine
