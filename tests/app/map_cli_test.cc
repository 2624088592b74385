// Tests of `evacsim map`: the real binary on the real depot map and on small
// hand-made map_server maps, for the output files and for every bad input of
// issue 3 (one-line error naming the file and the problem, non-zero exit, no
// partial output). Depot is in ../shared/data: its tests are the *SharedData
// suites, skipped where it is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/app/run_evacsim.h"
#include "tests/shared_data.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using evacsim::testing::Evacsim;
using evacsim::testing::Lines;
using evacsim::testing::ListDir;
using evacsim::testing::Output;
using evacsim::testing::Quote;
using evacsim::testing::ReadText;
using evacsim::testing::TempDir;

using evacsim::testing::WriteText;

// A coordinate as a command-line word that reads back as the same double.
std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const fs::path& DepotYaml() {
  static const fs::path path = evacsim::testing::SharedData("maps/depot.yaml");
  return path;
}

// The runs on depot skip, naming the file, without ../shared.
class MapCliSharedData : public ::testing::Test {
 protected:
  void SetUp() override { EVACSIM_REQUIRE_SHARED_DATA(DepotYaml()); }
};

// ---------------------------------------------------------------- depot pixels

// An 8-bit P5 image, row 0 at the top.
struct Pgm {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t at(int col, int row) const { return pixels[size_t(row) * width + col]; }
};

Pgm ReadP5(const fs::path& path) {
  const std::string data = ReadText(path);
  std::istringstream in(data);
  std::string magic;
  int maxval = 0;
  Pgm pgm;
  in >> magic >> pgm.width >> pgm.height >> maxval;
  in.get();  // the one whitespace after maxval
  const size_t offset = static_cast<size_t>(in.tellg());
  EXPECT_EQ(magic, "P5") << path;
  EXPECT_EQ(maxval, 255) << path;
  const size_t count = size_t(pgm.width) * size_t(pgm.height);
  EXPECT_EQ(data.size(), offset + count) << path;
  if (data.size() >= offset + count) {
    pgm.pixels.assign(data.begin() + static_cast<std::ptrdiff_t>(offset),
                      data.begin() + static_cast<std::ptrdiff_t>(offset + count));
  }
  return pgm;
}

// depot.yaml: resolution 0.05, origin [0, 0, 0], trinary, thresholds 0.65 /
// 0.25, so 254 is free, 0 occupied and 205 unknown.
constexpr double kDepotResolution = 0.05;

struct Point {
  double x = 0.0, y = 0.0;
};

Point DepotPoint(const Pgm& pgm, int col, int row) {
  return {(col + 0.5) * kDepotResolution, (pgm.height - 1 - row + 0.5) * kDepotResolution};
}

const Pgm& Depot() {
  static const Pgm pgm = [] {
    const std::string yaml = ReadText(DepotYaml());
    EXPECT_THAT(yaml, HasSubstr("resolution: 0.05"));
    EXPECT_THAT(yaml, HasSubstr("origin: [0.0, 0.0, 0]"));
    EXPECT_THAT(yaml, HasSubstr("negate: 0"));
    return ReadP5(DepotYaml().parent_path() / "depot.pgm");
  }();
  return pgm;
}

// Two free depot points far apart and connected through free space with a
// wide margin (every pixel within 0.4 m free, 4-connected), so they are
// connected in the UAV-radius (0.25 m) inflated free space too.
std::pair<Point, Point> FarApartFreeDepotPoints() {
  const Pgm& pgm = Depot();
  const int w = pgm.width, h = pgm.height;
  constexpr int kMargin = 8;  // pixels: 0.4 m
  std::vector<char> wide(size_t(w) * h, 0);
  for (int r = kMargin; r < h - kMargin; ++r) {
    for (int c = kMargin; c < w - kMargin; ++c) {
      bool ok = true;
      for (int dr = -kMargin; ok && dr <= kMargin; ++dr) {
        for (int dc = -kMargin; ok && dc <= kMargin; ++dc) {
          if (dr * dr + dc * dc <= kMargin * kMargin && pgm.at(c + dc, r + dr) != 254) ok = false;
        }
      }
      wide[size_t(r) * w + c] = ok;
    }
  }
  // The largest 4-connected component of wide pixels.
  std::vector<int> label(size_t(w) * h, -1);
  std::vector<std::vector<int>> components;
  for (int start = 0; start < w * h; ++start) {
    if (!wide[start] || label[start] >= 0) continue;
    components.emplace_back();
    std::vector<int> stack = {start};
    label[start] = int(components.size()) - 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      components.back().push_back(i);
      const int r = i / w, c = i % w;
      const int next[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
      for (const auto& n : next) {
        if (n[0] < 0 || n[0] >= h || n[1] < 0 || n[1] >= w) continue;
        const int j = n[0] * w + n[1];
        if (wide[j] && label[j] < 0) {
          label[j] = label[start];
          stack.push_back(j);
        }
      }
    }
  }
  EXPECT_FALSE(components.empty());
  if (components.empty()) return {};
  const auto& biggest = *std::max_element(
      components.begin(), components.end(),
      [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() < b.size(); });
  // Its lower-left-most and upper-right-most pixels (in map x + y).
  const auto sum = [&](int i) { return (i % w) + (h - 1 - i / w); };
  const auto [lo, hi] = std::minmax_element(biggest.begin(), biggest.end(),
                                            [&](int a, int b) { return sum(a) < sum(b); });
  return {DepotPoint(pgm, *lo % w, *lo / w), DepotPoint(pgm, *hi % w, *hi / w)};
}

// The centre of a depot pixel inside a wall: it and its 8 neighbours are black.
Point OccupiedDepotPoint() {
  const Pgm& pgm = Depot();
  for (int r = 1; r + 1 < pgm.height; ++r) {
    for (int c = 1; c + 1 < pgm.width; ++c) {
      bool black = true;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) black = black && pgm.at(c + dc, r + dr) == 0;
      }
      if (black) return DepotPoint(pgm, c, r);
    }
  }
  ADD_FAILURE() << "depot has no 3x3 black block";
  return {};
}

// ---------------------------------------------------------------- JSON checks

bool IsPoint(const nlohmann::json& p) {
  return p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number() &&
         std::isfinite(p[0].get<double>()) && std::isfinite(p[1].get<double>());
}

// (p - center)^T shape (p - center) of an ellipses.json entry.
double Level(const nlohmann::json& ellipse, const nlohmann::json& p) {
  const double dx = p[0].get<double>() - ellipse["center"][0].get<double>();
  const double dy = p[1].get<double>() - ellipse["center"][1].get<double>();
  const auto& s = ellipse["shape"];
  return s[0][0].get<double>() * dx * dx + 2.0 * s[0][1].get<double>() * dx * dy +
         s[1][1].get<double>() * dy * dy;
}

void ExpectValidEllipse(const nlohmann::json& e, const std::string& where) {
  ASSERT_TRUE(e.is_object()) << where;
  ASSERT_TRUE(IsPoint(e.value("center", nlohmann::json()))) << where << ": " << e.dump();
  const nlohmann::json& s = e.value("shape", nlohmann::json());
  ASSERT_TRUE(s.is_array() && s.size() == 2 && IsPoint(s[0]) && IsPoint(s[1]))
      << where << ": " << e.dump();
  const double a = s[0][0], b = s[0][1], b2 = s[1][0], c = s[1][1];
  EXPECT_EQ(b, b2) << where << ": shape not symmetric";
  EXPECT_GT(a, 0.0) << where << ": shape not positive definite";
  EXPECT_GT(a * c - b * b, 0.0) << where << ": shape not positive definite";
}

// The last line of stdout, which must be one JSON object.
nlohmann::json Summary(const Output& o) {
  const std::vector<std::string> lines = Lines(o.out);
  EXPECT_FALSE(lines.empty()) << "no stdout";
  if (lines.empty()) return nlohmann::json();
  const nlohmann::json summary = nlohmann::json::parse(lines.back(), nullptr, false);
  EXPECT_TRUE(summary.is_object()) << lines.back();
  return summary;
}

std::uint32_t BigEndian32(const std::string& data, size_t at) {
  std::uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + i]);
  return v;
}

// ---------------------------------------------------------------- depot runs

TEST_F(MapCliSharedData, DepotWritesTheFourFilesInTheIssueFormats) {
  const TempDir tmp;
  const fs::path dir = tmp / "depot";
  const Output o = Evacsim("map " + Quote(DepotYaml()) + " --out " + Quote(dir));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  // The four files and nothing else: no temporaries, no write probe.
  EXPECT_EQ(ListDir(dir),
            (std::vector<std::string>{"ellipses.json", "graph.json", "map.png", "turns.json"}));

  // ellipses.json
  const nlohmann::json ellipses = nlohmann::json::parse(ReadText(dir / "ellipses.json"));
  EXPECT_EQ(ellipses.value("frame", ""), "map");
  ASSERT_TRUE(ellipses.contains("ellipses") && ellipses["ellipses"].is_array());
  const nlohmann::json& list = ellipses["ellipses"];
  ASSERT_FALSE(list.empty());
  for (size_t i = 0; i < list.size(); ++i) {
    ExpectValidEllipse(list[i], "ellipse " + std::to_string(i));
    // Inside the map (30.2 x 15.35 m).
    const double x = list[i]["center"][0], y = list[i]["center"][1];
    EXPECT_TRUE(x > 0.0 && x < 30.2 && y > 0.0 && y < 15.35) << "ellipse " << i;
  }
  const int n_ellipses = int(list.size());

  // graph.json: nodes with their ellipse pair (a point inside both), edges
  // between nodes that share an ellipse.
  const nlohmann::json graph = nlohmann::json::parse(ReadText(dir / "graph.json"));
  ASSERT_TRUE(graph.contains("nodes") && graph["nodes"].is_array());
  ASSERT_TRUE(graph.contains("edges") && graph["edges"].is_array());
  const nlohmann::json& nodes = graph["nodes"];
  const nlohmann::json& edges = graph["edges"];
  ASSERT_FALSE(nodes.empty());
  ASSERT_FALSE(edges.empty());
  EXPECT_FALSE(graph.contains("route")) << "no route was asked for";
  int node_failures = 0;
  for (size_t k = 0; k < nodes.size() && node_failures < 5; ++k) {
    const nlohmann::json& n = nodes[k];
    const bool ok = n.is_object() && IsPoint(n.value("position", nlohmann::json())) &&
                    n.contains("ellipses") && n["ellipses"].is_array() &&
                    n["ellipses"].size() == 2 && n["ellipses"][0].is_number_integer() &&
                    n["ellipses"][1].is_number_integer();
    if (!ok) {
      ADD_FAILURE() << "node " << k << ": " << n.dump();
      ++node_failures;
      continue;
    }
    const int a = n["ellipses"][0], b = n["ellipses"][1];
    if (a < 0 || a >= n_ellipses || b < 0 || b >= n_ellipses || a == b) {
      ADD_FAILURE() << "node " << k << " has ellipse pair " << a << ", " << b;
      ++node_failures;
      continue;
    }
    if (Level(list[a], n["position"]) > 1.0 + 1e-9 || Level(list[b], n["position"]) > 1.0 + 1e-9) {
      ADD_FAILURE() << "node " << k << " is not inside both of its ellipses " << a << ", " << b;
      ++node_failures;
    }
  }
  int edge_failures = 0;
  for (size_t k = 0; k < edges.size() && edge_failures < 5; ++k) {
    const nlohmann::json& e = edges[k];
    const bool ok = e.is_object() && e.contains("from") && e["from"].is_number_integer() &&
                    e.contains("to") && e["to"].is_number_integer();
    if (!ok) {
      ADD_FAILURE() << "edge " << k << ": " << e.dump();
      ++edge_failures;
      continue;
    }
    const int from = e["from"], to = e["to"];
    if (from < 0 || from >= int(nodes.size()) || to < 0 || to >= int(nodes.size()) || from == to) {
      ADD_FAILURE() << "edge " << k << " joins " << from << " and " << to;
      ++edge_failures;
      continue;
    }
    if (e.contains("ellipse")) {
      const int ell = e["ellipse"];
      const bool inside = ell >= 0 && ell < n_ellipses &&
                          Level(list[ell], nodes[from]["position"]) <= 1.0 + 1e-9 &&
                          Level(list[ell], nodes[to]["position"]) <= 1.0 + 1e-9;
      if (!inside) {
        ADD_FAILURE() << "edge " << k << ": its ellipse " << ell << " does not hold both ends";
        ++edge_failures;
      }
    }
  }

  // turns.json
  const nlohmann::json turns = nlohmann::json::parse(ReadText(dir / "turns.json"));
  ASSERT_TRUE(turns.contains("turns") && turns["turns"].is_array());
  std::map<std::string, int> per_type;
  const std::set<std::string> types = {"quarter", "T", "cross", "other"};
  for (const nlohmann::json& t : turns["turns"]) {
    ASSERT_TRUE(t.is_object()) << t.dump();
    EXPECT_TRUE(IsPoint(t.value("position", nlohmann::json()))) << t.dump();
    ASSERT_TRUE(t.contains("type") && t["type"].is_string()) << t.dump();
    const std::string type = t["type"];
    EXPECT_EQ(types.count(type), 1u) << type;
    ++per_type[type];
  }
  EXPECT_FALSE(turns["turns"].empty()) << "depot has corridor corners and junctions";

  // map.png: the PNG signature, then IHDR with the size.
  const std::string png = ReadText(dir / "map.png");
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(BigEndian32(png, 8), 13u);
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const std::uint32_t width = BigEndian32(png, 16), height = BigEndian32(png, 20);
  EXPECT_GE(width, 100u);
  EXPECT_LE(width, 8192u);
  EXPECT_GE(height, 50u);
  EXPECT_LE(height, 8192u);
  EXPECT_GT(width, height) << "depot is wider than tall";

  // The last stdout line.
  const nlohmann::json summary = Summary(o);
  ASSERT_TRUE(summary.is_object());
  for (const char* key : {"ellipses", "coverage", "components", "turns", "seconds"}) {
    EXPECT_TRUE(summary.contains(key)) << key << " missing from " << summary.dump();
  }
  EXPECT_EQ(summary.value("ellipses", -1), n_ellipses);
  EXPECT_GE(summary.value("coverage", -1.0), 0.9);
  EXPECT_LE(summary.value("coverage", 2.0), 1.0);
  EXPECT_GE(summary.value("components", 0), 1);
  EXPECT_GT(summary.value("seconds", 0.0), 0.0);  // the build takes time
  ASSERT_TRUE(summary.contains("turns") && summary["turns"].is_object()) << summary.dump();
  int total = 0;
  for (const auto& [type, count] : summary["turns"].items()) {
    EXPECT_EQ(types.count(type), 1u) << "unknown turn type " << type;
    EXPECT_EQ(count.get<int>(), per_type[type]) << type;
    total += count.get<int>();
  }
  EXPECT_EQ(total, int(turns["turns"].size()));
}

TEST_F(MapCliSharedData, DepotRouteEndsAtTheGoal) {
  const auto [start, goal] = FarApartFreeDepotPoints();
  ASSERT_GT(std::hypot(goal.x - start.x, goal.y - start.y), 10.0);
  const TempDir tmp;
  const fs::path dir = tmp / "route";
  const Output o =
      Evacsim("map " + Quote(DepotYaml()) + " --out " + Quote(dir) + " --start " + Number(start.x) +
              " " + Number(start.y) + " --goal " + Number(goal.x) + " " + Number(goal.y));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(ListDir(dir),
            (std::vector<std::string>{"ellipses.json", "graph.json", "map.png", "turns.json"}));
  const nlohmann::json graph = nlohmann::json::parse(ReadText(dir / "graph.json"));
  ASSERT_TRUE(graph.contains("route")) << "graph.json has no route";
  const nlohmann::json& route = graph["route"];
  ASSERT_TRUE(route.contains("legs") && route["legs"].is_array()) << route.dump();
  const nlohmann::json& legs = route["legs"];
  ASSERT_FALSE(legs.empty());
  // Each leg ends at its waypoint, inside the leg's ellipse, and starts inside
  // it too (at the previous waypoint).
  for (size_t i = 0; i < legs.size(); ++i) {
    ASSERT_TRUE(IsPoint(legs[i].value("waypoint", nlohmann::json()))) << legs[i].dump();
    ExpectValidEllipse(legs[i].value("ellipse", nlohmann::json()), "leg " + std::to_string(i));
    EXPECT_LE(Level(legs[i]["ellipse"], legs[i]["waypoint"]), 1.0 + 1e-6) << "leg " << i;
    if (i > 0) {
      EXPECT_LE(Level(legs[i]["ellipse"], legs[i - 1]["waypoint"]), 1.0 + 1e-6) << "leg " << i;
    }
  }
  const nlohmann::json& last = legs.back()["waypoint"];
  EXPECT_DOUBLE_EQ(last[0].get<double>(), goal.x);
  EXPECT_DOUBLE_EQ(last[1].get<double>(), goal.y);

  const nlohmann::json summary = Summary(o);
  ASSERT_TRUE(summary.is_object());
  EXPECT_GE(summary.value("route_length_m", 0.0), std::hypot(goal.x - start.x, goal.y - start.y));
  if (route.contains("length")) {
    EXPECT_DOUBLE_EQ(route["length"].get<double>(), summary.value("route_length_m", 0.0));
  }
}

TEST(MapCli, HelpShowsTheDefaults) {
  const Output o = Evacsim("map --help");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("Usage:"));
  EXPECT_THAT(o.out, HasSubstr("--radius FLOAT=0.25"));
  EXPECT_THAT(o.out, HasSubstr("--out TEXT=out/map"));
  EXPECT_THAT(o.out, HasSubstr("--start"));
  EXPECT_THAT(o.out, HasSubstr("--goal"));
}

// ---------------------------------------------------------------- bad input

// A failure: non-zero exit, one line on stderr starting "evacsim: " with each
// of `needles`, nothing on stdout, and nothing written: `dir` is not created,
// or stays empty when it already existed.
void ExpectFailsCleanly(const std::string& args, const fs::path& dir,
                        const std::vector<std::string>& needles, bool dir_exists = false) {
  if (dir_exists) fs::create_directories(dir);
  const Output o = Evacsim("map " + args + " --out " + Quote(dir));
  EXPECT_NE(o.exit_code, 0) << args;
  const std::vector<std::string> lines = Lines(o.err);
  ASSERT_EQ(lines.size(), 1u) << args << "\n" << o.err;
  EXPECT_THAT(lines[0], StartsWith("evacsim: ")) << args;
  for (const std::string& needle : needles) EXPECT_THAT(lines[0], HasSubstr(needle)) << args;
  EXPECT_TRUE(o.out.empty()) << args << "\n" << o.out;
  if (dir_exists) {
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    EXPECT_TRUE(ListDir(dir).empty()) << args;
  } else {
    EXPECT_FALSE(fs::exists(dir)) << args << ": " << dir << " was created";
  }
}

// A map_server YAML next to its image.
std::string MapYaml(const std::string& image, const std::string& resolution = "0.05",
                    const std::string& mode = "trinary") {
  return "image: " + image + "\nmode: " + mode + "\nresolution: " + resolution +
         "\norigin: [0.0, 0.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";
}

// An 8-bit P5 image: `rows` from the top, '#' a wall (0), '.' free (254).
std::string P5(const std::vector<std::string>& rows) {
  std::string data =
      "P5\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
  for (const std::string& row : rows) {
    for (char ch : row) data += static_cast<char>(ch == '#' ? 0 : 254);
  }
  return data;
}

// A closed room of w x h pixels (walls included), all free inside.
std::vector<std::string> Room(int w, int h) {
  std::vector<std::string> rows(size_t(h), "#" + std::string(size_t(w) - 2, '.') + "#");
  rows.front() = rows.back() = std::string(size_t(w), '#');
  return rows;
}

// Two rooms, 60 x 30 pixels (3 x 1.5 m), split by a wall at column 30 with no
// door: left room x in (0.05, 1.5), right room x in (1.55, 2.95).
std::vector<std::string> TwoRooms() {
  std::vector<std::string> rows = Room(60, 30);
  for (std::string& row : rows) row[30] = '#';
  return rows;
}

class MapCliBadInput : public ::testing::Test {
 protected:
  // Writes name.yaml (and name.pgm when pgm is given); returns the YAML path.
  std::string Write(const std::string& name, const std::string& yaml, const std::string& pgm) {
    if (!pgm.empty()) WriteText(tmp_ / (name + ".pgm"), pgm);
    WriteText(tmp_ / (name + ".yaml"), yaml);
    return (tmp_ / (name + ".yaml")).string();
  }
  std::string Pgm(const std::string& name) const { return (tmp_ / (name + ".pgm")).string(); }
  fs::path Out() const { return tmp_ / "out"; }

  TempDir tmp_;
};

// The bad points on depot, whose walls the tests look for in its image.
class MapCliBadInputSharedData : public MapCliBadInput {
 protected:
  void SetUp() override { EVACSIM_REQUIRE_SHARED_DATA(DepotYaml()); }
};

TEST_F(MapCliBadInput, MissingYaml) {
  const std::string yaml = (tmp_ / "nowhere.yaml").string();
  ExpectFailsCleanly(Quote(yaml), Out(), {yaml + ": cannot read", "No such file"});
}

TEST_F(MapCliBadInput, UnreadableYaml) {
  // A directory where the YAML should be (root can read any file, so a
  // permission bit would not do).
  const fs::path yaml = tmp_ / "folder.yaml";
  fs::create_directory(yaml);
  ExpectFailsCleanly(Quote(yaml), Out(), {yaml.string() + ": cannot read", "directory"});
}

TEST_F(MapCliBadInput, UnknownMode) {
  const std::string yaml = Write("mode", MapYaml("mode.pgm", "0.05", "fancy"), P5(Room(20, 20)));
  ExpectFailsCleanly(Quote(yaml), Out(), {yaml + ":2: unknown mode 'fancy'"});
}

TEST_F(MapCliBadInput, MissingPgm) {
  const std::string yaml = Write("nopgm", MapYaml("nopgm.pgm"), "");
  ExpectFailsCleanly(Quote(yaml), Out(), {Pgm("nopgm") + ": cannot read image", "No such file"});
}

TEST_F(MapCliBadInput, BadMagicNumber) {
  std::string pgm = P5(Room(20, 20));
  pgm[1] = '6';  // P6: a colour image
  const std::string yaml = Write("magic", MapYaml("magic.pgm"), pgm);
  ExpectFailsCleanly(Quote(yaml), Out(), {Pgm("magic") + ": bad magic number 'P6'"});
}

TEST_F(MapCliBadInput, TruncatedImage) {
  std::string pgm = P5(Room(20, 20));
  pgm.resize(pgm.size() - 150);  // 250 of the 400 pixels
  const std::string yaml = Write("short", MapYaml("short.pgm"), pgm);
  ExpectFailsCleanly(Quote(yaml), Out(), {Pgm("short") + ": truncated image: 250 of 400 pixels"});
}

TEST_F(MapCliBadInput, ResolutionNotPositiveOrNan) {
  for (const std::string resolution : {"0", "-0.05", ".nan"}) {
    SCOPED_TRACE("resolution " + resolution);
    const std::string yaml = Write("res", MapYaml("res.pgm", resolution), P5(Room(20, 20)));
    ExpectFailsCleanly(Quote(yaml), Out(), {yaml + ":3: 'resolution' must be "});
  }
}

TEST_F(MapCliBadInput, NoFreeCell) {
  const std::vector<std::string> walls(20, std::string(20, '#'));
  const std::string yaml = Write("walls", MapYaml("walls.pgm"), P5(walls));
  ExpectFailsCleanly(Quote(yaml), Out(), {yaml + ": map has no free cell"});
}

TEST_F(MapCliBadInput, NoFreeCellAfterInflation) {
  // 4 x 4 free cells (0.2 m): nothing is left after inflating by 0.25 m.
  const std::string yaml = Write("tiny", MapYaml("tiny.pgm"), P5(Room(6, 6)));
  ExpectFailsCleanly(Quote(yaml), Out(), {yaml + ": ", "no free cell"});
}

TEST_F(MapCliBadInputSharedData, StartOutsideTheMap) {
  ExpectFailsCleanly(Quote(DepotYaml()) + " --start -1 2 --goal 5 5", Out(),
                     {DepotYaml().string() + ": ", "start (-1, 2) is outside the map"},
                     /*dir_exists=*/true);
}

TEST_F(MapCliBadInputSharedData, StartInsideAnObstacle) {
  const Point wall = OccupiedDepotPoint();
  const auto free_points = FarApartFreeDepotPoints();
  const Point goal = free_points.second;
  ExpectFailsCleanly(Quote(DepotYaml()) + " --start " + Number(wall.x) + " " + Number(wall.y) +
                         " --goal " + Number(goal.x) + " " + Number(goal.y),
                     Out(), {DepotYaml().string() + ": ", "start (", "is inside an obstacle"},
                     /*dir_exists=*/true);
}

TEST_F(MapCliBadInput, GoalOutsideOrInsideAnObstacle) {
  const std::string yaml = Write("room", MapYaml("room.pgm"), P5(Room(40, 30)));
  // The room is 2 x 1.5 m; its middle is (1, 0.75).
  ExpectFailsCleanly(Quote(yaml) + " --start 1 0.75 --goal 2.5 0.75", Out(),
                     {yaml + ": ", "goal (2.5, 0.75) is outside the map"});
  // The wall pixel at the top-right corner.
  ExpectFailsCleanly(Quote(yaml) + " --start 1 0.75 --goal 1.975 1.475", Out(),
                     {yaml + ": ", "goal (1.975, 1.475) is inside an obstacle"});
  // Free, but closer to the wall than the UAV radius.
  ExpectFailsCleanly(Quote(yaml) + " --start 1 0.75 --goal 1.875 0.75", Out(),
                     {yaml + ": ", "goal (1.875, 0.75) is within the UAV radius of an obstacle"});
}

TEST_F(MapCliBadInput, GoalThatCannotBeReached) {
  const std::string yaml = Write("rooms", MapYaml("rooms.pgm"), P5(TwoRooms()));
  ExpectFailsCleanly(Quote(yaml) + " --start 0.75 0.75 --goal 2.25 0.75", Out(),
                     {yaml + ": ", "goal (2.25, 0.75) cannot be reached from start (0.75, 0.75)"},
                     /*dir_exists=*/true);
}

TEST_F(MapCliBadInput, StartWithoutGoal) {
  const std::string yaml = Write("rooms", MapYaml("rooms.pgm"), P5(TwoRooms()));
  ExpectFailsCleanly(Quote(yaml) + " --start 0.75 0.75", Out(), {"--start", "--goal"});
}

TEST_F(MapCliBadInput, UnwritableOutputFolder) {
  const std::string yaml = Write("rooms", MapYaml("rooms.pgm"), P5(TwoRooms()));
  WriteText(tmp_ / "somefile", "x");
  const fs::path out = tmp_ / "somefile" / "out";
  ExpectFailsCleanly(Quote(yaml), out, {"'" + out.string() + "'", "Not a directory"});
  EXPECT_EQ(ReadText(tmp_ / "somefile"), "x");
}

}  // namespace
