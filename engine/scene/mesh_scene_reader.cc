#include "engine/scene/mesh_scene_reader.h"

#include <string>

#include "engine/common/printable.h"

namespace evacsim::engine {
namespace {

Eigen::AlignedBox2d ReadBox(const YamlReader& r, const Field& f, const std::string& name) {
  if (!f.node.IsSequence() || f.node.size() != 2) {
    r.Fail(f.line,
           "'" + name + "' must be [[x0, y0], [x1, y1]] (got " + YamlReader::Got(f.node) + ")");
  }
  const Eigen::Vector2d a = r.Vector(YamlReader::Element(f, 0), name + "[0]", 2, "[x0, y0]");
  const Eigen::Vector2d b = r.Vector(YamlReader::Element(f, 1), name + "[1]", 2, "[x1, y1]");
  if (!(a.array() < b.array()).all()) {
    r.Fail(f.line, "'" + name + "' must have x0 < x1 and y0 < y1");
  }
  return Eigen::AlignedBox2d(a, b);
}

// A non-empty list, each element read by `read`.
template <typename T, typename Read>
std::vector<T> ReadList(const YamlReader& r, const Field& f, const std::string& name,
                        const char* form, Read read) {
  if (!f.node.IsSequence() || f.node.size() == 0) {
    r.Fail(f.line, "'" + name + "' must be a non-empty list of " + form);
  }
  std::vector<T> out;
  for (std::size_t i = 0; i < f.node.size(); ++i) {
    out.push_back(read(YamlReader::Element(f, i), name + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

void ReadSceneMesh(const YamlReader& r, const Field& mesh, SceneMesh* out) {
  r.CheckMap(mesh, "world.mesh",
             {"file", "up", "units_to_meters", "cell", "height_band", "bounds", "missing_floor"});
  const Field file = r.Required(mesh, "file", "world.mesh");
  out->file = r.String(file, "world.mesh.file");
  if (out->file.empty()) r.Fail(file.line, "'world.mesh.file' must be the path of a mesh file");
  out->line = file.line;
  if (const Field f = YamlReader::Get(mesh, "up")) {
    Axis axis;
    const std::string text = r.String(f, "world.mesh.up");
    if (!ParseAxis(text, &axis)) {
      r.Fail(f.line, "'world.mesh.up' must be x, y or z (got '" + Printable(text) + "')");
    }
    out->up = axis;
  }
  if (const Field f = YamlReader::Get(mesh, "units_to_meters")) {
    out->units_to_meters = r.Number(f, "world.mesh.units_to_meters", "in (0, 1000]",
                                    [](double v) { return v > 0.0 && v <= 1000.0; });
  }
  if (const Field f = YamlReader::Get(mesh, "cell")) {
    out->cell_m = r.Number(f, "world.mesh.cell", "in [0.01, 1]",
                           [](double v) { return v >= 0.01 && v <= 1.0; });
  }
  if (const Field f = YamlReader::Get(mesh, "height_band")) {
    const Eigen::VectorXd band = r.Vector(f, "world.mesh.height_band", 2, "[low, high]");
    if (!(band[0] >= 0.0 && band[0] < band[1] && band[1] <= 20.0)) {
      r.Fail(f.line, "'world.mesh.height_band' must be [low, high] with 0 <= low < high <= 20 m");
    }
    out->band_low_m = band[0];
    out->band_high_m = band[1];
  }
  if (const Field f = YamlReader::Get(mesh, "bounds")) {
    out->bounds = ReadBox(r, f, "world.mesh.bounds");
  }
  if (const Field f = YamlReader::Get(mesh, "missing_floor")) {
    const std::string text = r.String(f, "world.mesh.missing_floor");
    if (text == "auto")
      out->missing_floor = MissingFloor::kAuto;
    else if (text == "unknown")
      out->missing_floor = MissingFloor::kUnknown;
    else if (text == "free")
      out->missing_floor = MissingFloor::kFree;
    else
      r.Fail(f.line, "'world.mesh.missing_floor' must be auto, unknown or free (got '" +
                         text.substr(0, 20) + "')");
  }
}

void ReadFurnitureLayout(const YamlReader& r, const Field& furniture, FurnitureLayout* out) {
  r.CheckMap(furniture, "world.furniture", {"count", "zones", "pathways", "clear_width", "blocks"});
  const auto box = [&](const Field& f, const std::string& name) { return ReadBox(r, f, name); };
  out->count =
      r.Integer(r.Required(furniture, "count", "world.furniture"), "world.furniture.count");
  if (out->count < 0 || out->count > 10000) {
    r.Fail(YamlReader::Get(furniture, "count").line,
           "'world.furniture.count' must be in [0, 10000]");
  }
  out->zones = ReadList<Eigen::AlignedBox2d>(r, r.Required(furniture, "zones", "world.furniture"),
                                             "world.furniture.zones", "[[x0, y0], [x1, y1]]", box);
  const auto polyline = [&](const Field& f, const std::string& name) {
    return ReadList<Eigen::Vector2d>(r, f, name, "[x, y]",
                                     [&](const Field& p, const std::string& n) {
                                       return Eigen::Vector2d(r.Vector(p, n, 2, "[x, y]"));
                                     });
  };
  if (const Field f = YamlReader::Get(furniture, "pathways")) {
    out->pathways = ReadList<std::vector<Eigen::Vector2d>>(r, f, "world.furniture.pathways",
                                                           "polylines [[x, y], ...]", polyline);
  }
  if (const Field f = YamlReader::Get(furniture, "clear_width")) {
    out->clear_width_m = r.Number(f, "world.furniture.clear_width", "in [0, 20]",
                                  [](double v) { return v >= 0.0 && v <= 20.0; });
  }
  if (const Field f = YamlReader::Get(furniture, "blocks")) {
    out->blocks =
        ReadList<Eigen::AlignedBox2d>(r, f, "world.furniture.blocks", "[[x0, y0], [x1, y1]]", box);
  }
}

}  // namespace evacsim::engine
