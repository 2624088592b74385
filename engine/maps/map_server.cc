#include "engine/maps/map_server.h"

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/common/atomic_file.h"
#include "engine/common/read_file.h"
#include "engine/common/yaml_reader.h"
#include "engine/maps/map_image.h"

namespace evacsim::engine {

namespace {

namespace fs = std::filesystem;
using guidance::OccupancyGrid;

// |yaw| up to this is taken as an unrotated map.
constexpr double kYawTolerance = 1e-9;

enum class Mode { kTrinary, kScale, kRaw };

struct MapYaml {
  fs::path image;
  double resolution = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  bool negate = false;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  Mode mode = Mode::kTrinary;
};

// The value of a key map_server requires, which must not be empty.
Field Value(const YamlReader& reader, const Field& root, const char* key) {
  const Field f = reader.Required(root, key, "");
  if (f.node.IsNull()) reader.Fail(f.line, "'" + std::string(key) + "' has no value");
  return f;
}

bool Flag(const YamlReader& reader, const Field& f, const std::string& key) {
  if (f.node.IsScalar()) {
    // As nav2: an integer (non-zero is true), else a YAML boolean.
    try {
      return f.node.as<long long>() != 0;
    } catch (const YAML::Exception&) {
    }
    try {
      return f.node.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  reader.Fail(f.line,
              "'" + key + "' must be 0, 1, true or false (got " + YamlReader::Got(f.node) + ")");
}

double Threshold(const YamlReader& reader, const Field& f, const char* key) {
  return reader.Number(f, key, "in [0, 1]", [](double v) { return v >= 0.0 && v <= 1.0; });
}

Mode ReadMode(const YamlReader& reader, const Field& root) {
  const Field f = YamlReader::Get(root, "mode");
  if (!f || f.node.IsNull()) return Mode::kTrinary;
  const std::string name = f.node.IsScalar() ? f.node.Scalar() : std::string();
  if (name == "trinary") return Mode::kTrinary;
  if (name == "scale") return Mode::kScale;
  if (name == "raw") return Mode::kRaw;
  reader.Fail(f.line,
              "unknown mode " + YamlReader::Got(f.node) + " (expected trinary, scale or raw)");
}

MapYaml ReadMapYaml(const fs::path& yaml_path) {
  std::string text;
  try {
    text = ReadFile(yaml_path, "map file");
  } catch (const FileError& e) {
    throw MapError(e.what());
  }
  const YamlReader reader(yaml_path.string(),
                          [](const std::string& message) { throw MapError(message); });
  const Field root = reader.Parse(text);
  if (!root.node.IsMap()) {
    reader.Fail(0,
                "not a map_server map: expected a mapping with image, resolution, origin, negate, "
                "occupied_thresh and free_thresh");
  }
  MapYaml map;

  const Field image = Value(reader, root, "image");
  const fs::path image_path(reader.String(image, "image"));
  if (image_path.empty()) reader.Fail(image.line, "'image' is empty");
  map.image = image_path.is_absolute() ? image_path : yaml_path.parent_path() / image_path;

  map.resolution = reader.Positive(Value(reader, root, "resolution"), "resolution");

  const Field origin = Value(reader, root, "origin");
  const Eigen::VectorXd pose = reader.Vector(origin, "origin", 3, "[x, y, yaw]");
  if (std::abs(pose[2]) > kYawTolerance) {
    reader.Fail(origin.line, "rotated maps are not supported (origin yaw " +
                                 origin.node[2].Scalar() + ", expected 0)");
  }
  map.origin_x = pose[0];
  map.origin_y = pose[1];

  map.negate = Flag(reader, Value(reader, root, "negate"), "negate");
  const Field occupied = Value(reader, root, "occupied_thresh");
  const Field free = Value(reader, root, "free_thresh");
  map.occupied_thresh = Threshold(reader, occupied, "occupied_thresh");
  map.free_thresh = Threshold(reader, free, "free_thresh");
  if (!(map.free_thresh < map.occupied_thresh)) {
    reader.Fail(free.line, "free_thresh (" + free.node.Scalar() +
                               ") must be less than occupied_thresh (" + occupied.node.Scalar() +
                               ")");
  }
  map.mode = ReadMode(reader, root);
  return map;
}

std::uint8_t Classify(const MapYaml& map, int maxval, std::uint16_t value) {
  const double shade = double(value) / double(maxval);
  if (map.mode == Mode::kRaw) {
    const double percent = std::round(shade * 255.0);
    if (percent > 100.0) return OccupancyGrid::kUnknown;
    if (percent / 100.0 >= map.occupied_thresh) return OccupancyGrid::kOccupied;
    if (percent / 100.0 <= map.free_thresh) return OccupancyGrid::kFree;
    return OccupancyGrid::kUnknown;
  }
  const double occ = map.negate ? shade : 1.0 - shade;
  if (map.occupied_thresh < occ) return OccupancyGrid::kOccupied;
  if (occ < map.free_thresh) return OccupancyGrid::kFree;
  return OccupancyGrid::kUnknown;
}

std::string Shortest(double value) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

}  // namespace

OccupancyGrid LoadMapServerMap(const fs::path& yaml_path) {
  const MapYaml map = ReadMapYaml(yaml_path);
  const MapImage image = ReadMapImage(map.image);

  // The pixel -> cell lookup for every possible value.
  std::vector<std::uint8_t> table(std::size_t(image.maxval) + 1);
  for (int v = 0; v <= image.maxval; ++v) {
    table[v] = Classify(map, image.maxval, static_cast<std::uint16_t>(v));
  }

  OccupancyGrid grid(image.width, image.height, map.resolution, {map.origin_x, map.origin_y},
                     OccupancyGrid::kUnknown);
  bool any_free = false;
  for (int r = 0; r < image.height; ++r) {
    const std::uint16_t* row = image.values.data() + std::size_t(r) * image.width;
    const int y = image.height - 1 - r;
    for (int c = 0; c < image.width; ++c) {
      const std::uint8_t cell = table[row[c]];
      grid.at(c, y) = cell;
      any_free |= cell == OccupancyGrid::kFree;
    }
  }
  if (!any_free) {
    throw MapError(yaml_path.string() + ": map has no free cell (image " + map.image.string() +
                   ")");
  }
  return grid;
}

void WritePgmMap(const OccupancyGrid& grid, const fs::path& yaml_path) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.cells.size() != std::size_t(grid.width) * std::size_t(grid.height)) {
    throw std::invalid_argument("WritePgmMap: the grid's cells do not match its size");
  }
  if (!std::isfinite(grid.resolution) || !(grid.resolution > 0.0) ||
      !std::isfinite(grid.origin.x()) || !std::isfinite(grid.origin.y())) {
    throw std::invalid_argument("WritePgmMap: the grid's resolution or origin is invalid");
  }
  if (yaml_path.filename().empty() || yaml_path.stem().empty()) {
    throw std::invalid_argument("WritePgmMap: '" + yaml_path.string() + "' names no file");
  }
  const std::string image_name = yaml_path.stem().string() + ".pgm";

  std::string pgm =
      "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.cells.size());
  for (int r = 0; r < grid.height; ++r) {
    const int y = grid.height - 1 - r;  // image row 0 is the top
    for (int x = 0; x < grid.width; ++x) {
      const std::uint8_t cell = grid.at(x, y);
      const unsigned char value = cell == OccupancyGrid::kFree       ? 254
                                  : cell == OccupancyGrid::kOccupied ? 0
                                                                     : 205;
      pgm[header + std::size_t(r) * grid.width + x] = static_cast<char>(value);
    }
  }

  std::string quoted = "\"";  // a double-quoted YAML string
  for (const char ch : image_name) {
    if (ch == '"' || ch == '\\') quoted += '\\';
    quoted += ch;
  }
  quoted += '"';
  const std::string yaml =
      "image: " + quoted + "\nmode: trinary\nresolution: " + Shortest(grid.resolution) +
      "\norigin: [" + Shortest(grid.origin.x()) + ", " + Shortest(grid.origin.y()) +
      ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  WriteFileAtomically(yaml_path.parent_path() / image_name, pgm);
  WriteFileAtomically(yaml_path, yaml);
}

}  // namespace evacsim::engine
