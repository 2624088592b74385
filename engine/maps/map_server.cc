#include "engine/maps/map_server.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/common/atomic_file.h"
#include "engine/common/read_file.h"
#include "engine/common/yaml_reader.h"

namespace evacsim::engine {

namespace {

namespace fs = std::filesystem;
using guidance::OccupancyGrid;

// Larger images are refused before anything is allocated for them.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 30;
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

[[noreturn]] void Fail(const fs::path& file, const std::string& problem) {
  throw MapError(file.string() + ": " + problem);
}

// `text` with anything unprintable escaped, short enough for a message.
std::string Printable(const std::string& text, size_t max_chars = 40) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if (ch >= 0x20 && ch < 0x7f && ch != '\\') {
      out += static_cast<char>(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      out += buf;
    }
  }
  if (text.size() > max_chars) out += "...";
  return out;
}

// ---------------------------------------------------------------- PGM

struct Pgm {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> pixels;  // row-major from the top row
};

bool IsSpace(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' || ch == '\f';
}

class PgmParser {
 public:
  PgmParser(const fs::path& file, const std::string& data) : file_(file), data_(data) {}

  Pgm Parse() {
    if (data_.size() < 2)
      Fail(file_, "truncated header (" + std::to_string(data_.size()) + " bytes)");
    const std::string magic = data_.substr(0, 2);
    if (magic != "P5" && magic != "P2") {
      Fail(file_, "bad magic number '" + Printable(magic) + "' (expected P5 or P2, a grey PGM)");
    }
    const bool binary = magic == "P5";
    pos_ = 2;
    if (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#') {
      Fail(file_, "bad magic number '" + Printable(data_.substr(0, 3)) +
                      "' (expected P5 or P2, a grey PGM)");
    }
    Pgm pgm;
    pgm.width = HeaderNumber("width", 1, 1 << 30);
    pgm.height = HeaderNumber("height", 1, 1 << 30);
    pgm.maxval = HeaderNumber("maxval", 1, 65535);
    const std::uint64_t count = std::uint64_t(pgm.width) * std::uint64_t(pgm.height);
    if (binary) {
      // Exactly one whitespace character ends the header.
      if (pos_ >= data_.size())
        Fail(file_, "truncated image: 0 of " + std::to_string(count) + " pixels");
      if (!IsSpace(data_[pos_])) Fail(file_, "malformed header: no whitespace after maxval");
      ++pos_;
      const std::uint64_t bytes_per_pixel = pgm.maxval > 255 ? 2 : 1;
      const std::uint64_t available = (data_.size() - pos_) / bytes_per_pixel;
      if (available < count) {
        Fail(file_, "truncated image: " + std::to_string(available) + " of " +
                        std::to_string(count) + " pixels");
      }
      CheckSize(pgm, count);
      pgm.pixels.resize(count);
      const auto* bytes = reinterpret_cast<const unsigned char*>(data_.data()) + pos_;
      for (std::uint64_t i = 0; i < count; ++i) {
        pgm.pixels[i] = bytes_per_pixel == 2
                            ? static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1])
                            : bytes[i];
      }
    } else {
      CheckSize(pgm, count);
      pgm.pixels.reserve(std::min<std::uint64_t>(count, data_.size() / 2 + 1));
      for (std::uint64_t i = 0; i < count; ++i) {
        SkipSpaceAndComments();
        if (pos_ >= data_.size()) {
          Fail(file_, "truncated image: " + std::to_string(i) + " of " + std::to_string(count) +
                          " pixels");
        }
        const int value = Number("pixel " + std::to_string(i), 65535);
        pgm.pixels.push_back(static_cast<std::uint16_t>(value));
      }
    }
    for (std::uint64_t i = 0; i < count; ++i) {
      if (pgm.pixels[i] > pgm.maxval) {
        Fail(file_, "pixel value " + std::to_string(pgm.pixels[i]) + " at row " +
                        std::to_string(i / pgm.width) + ", column " +
                        std::to_string(i % pgm.width) + " exceeds maxval " +
                        std::to_string(pgm.maxval));
      }
    }
    return pgm;
  }

 private:
  void SkipSpaceAndComments() {
    while (pos_ < data_.size()) {
      if (IsSpace(data_[pos_])) {
        ++pos_;
      } else if (data_[pos_] == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  // A decimal number at pos_, at most `max`.
  int Number(const std::string& what, int max) {
    const size_t start = pos_;
    long long value = 0;
    while (pos_ < data_.size() && data_[pos_] >= '0' && data_[pos_] <= '9') {
      value = value * 10 + (data_[pos_] - '0');
      if (value > max) Fail(file_, what + " is too large (at most " + std::to_string(max) + ")");
      ++pos_;
    }
    if (pos_ == start || (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#')) {
      size_t end = pos_;
      while (end < data_.size() && !IsSpace(data_[end]) && end - start < 20) ++end;
      Fail(file_, "malformed " + what + " '" + Printable(data_.substr(start, end - start)) +
                      "' (expected a non-negative integer)");
    }
    return static_cast<int>(value);
  }

  int HeaderNumber(const char* what, int min, int max) {
    const bool spaced = pos_ < data_.size() && (IsSpace(data_[pos_]) || data_[pos_] == '#');
    SkipSpaceAndComments();
    if (pos_ >= data_.size()) Fail(file_, std::string("truncated header: no ") + what);
    if (!spaced) Fail(file_, std::string("malformed header: no whitespace before ") + what);
    const int value = Number(what, max);
    if (value < min) Fail(file_, std::string(what) + " must be at least " + std::to_string(min));
    return value;
  }

  void CheckSize(const Pgm& pgm, std::uint64_t count) const {
    if (count > kMaxPixels) {
      Fail(file_, "image too large: " + std::to_string(pgm.width) + " x " +
                      std::to_string(pgm.height) + " pixels");
    }
  }

  const fs::path& file_;
  const std::string& data_;
  size_t pos_ = 0;
};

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
  std::string data;
  try {
    data = ReadFile(map.image, "image");
  } catch (const FileError& e) {
    throw MapError(e.what());
  }
  const Pgm pgm = PgmParser(map.image, data).Parse();

  // The pixel -> cell lookup for every possible value.
  std::vector<std::uint8_t> table(std::size_t(pgm.maxval) + 1);
  for (int v = 0; v <= pgm.maxval; ++v) {
    table[v] = Classify(map, pgm.maxval, static_cast<std::uint16_t>(v));
  }

  OccupancyGrid grid(pgm.width, pgm.height, map.resolution, {map.origin_x, map.origin_y},
                     OccupancyGrid::kUnknown);
  bool any_free = false;
  for (int r = 0; r < pgm.height; ++r) {
    const std::uint16_t* row = pgm.pixels.data() + std::size_t(r) * pgm.width;
    const int y = pgm.height - 1 - r;
    for (int c = 0; c < pgm.width; ++c) {
      const std::uint8_t cell = table[row[c]];
      grid.at(c, y) = cell;
      any_free |= cell == OccupancyGrid::kFree;
    }
  }
  if (!any_free) Fail(yaml_path, "map has no free cell (image " + map.image.string() + ")");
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
