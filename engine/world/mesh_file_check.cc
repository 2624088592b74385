#include "engine/world/mesh_file_check.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "engine/world/mesh_error.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path, std::uintmax_t offset, std::size_t count) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowMeshError(path, "cannot open the mesh file");
  in.seekg(static_cast<std::streamoff>(offset));
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Vertices are limited to three per triangle.
void CheckCount(const fs::path& path, std::uint64_t count, const char* what,
                bool vertices = false) {
  const std::uint64_t limit = vertices ? 3 * kMaxMeshTriangles : kMaxMeshTriangles;
  if (count > limit) {
    ThrowMeshError(path, "declares " + std::to_string(count) + " " + what + ", over the limit of " +
                             std::to_string(limit) +
                             (vertices ? " (3 x kMaxMeshTriangles)" : " (kMaxMeshTriangles)"));
  }
}

// Bytes one PLY value of this type takes in a binary file (0: unknown type).
int PlyTypeSize(const std::string& type) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

// The fewest bytes any instance of each declared element can take, against
// what follows the header.
void CheckPly(const fs::path& path, std::uintmax_t size) {
  const std::string head = ReadBytes(path, 0, std::min<std::uintmax_t>(size, 1 << 16));
  const std::size_t end = head.find("end_header");
  if (head.rfind("ply", 0) != 0 || end == std::string::npos) {
    ThrowMeshError(path, "not a PLY file: no 'ply ... end_header' header in its first 64 KiB");
  }
  const std::size_t body = head.find('\n', end);
  const std::uintmax_t available = body == std::string::npos ? 0 : size - (body + 1);
  std::istringstream lines(head.substr(0, end));
  bool binary = false;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;
  };
  std::vector<Element> elements;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string format;
      words >> format;
      binary = format != "ascii";
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos ||
          count.size() > 19) {
        ThrowMeshError(
            path, "PLY element '" + e.name + "' has a bad count '" + count.substr(0, 20) + "'");
      }
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type, count_type;
      words >> type;
      if (type == "list") words >> count_type;
      const int bytes = binary ? PlyTypeSize(type == "list" ? count_type : type) : 2;
      elements.back().min_bytes += static_cast<std::uint64_t>(std::max(bytes, 1));
    }
  }
  long double needed = 0;
  for (const Element& e : elements) {
    needed += static_cast<long double>(e.count) * std::max<std::uint64_t>(e.min_bytes, 1);
    if (e.name == "face") CheckCount(path, e.count, "faces");
    if (e.name == "vertex") CheckCount(path, e.count, "vertices", true);
    if (needed > available) {
      ThrowMeshError(path, "PLY header declares " + std::to_string(e.count) + " " + e.name +
                               " elements, more than its " + std::to_string(available) +
                               " bytes of data can hold");
    }
  }
}

void CheckStl(const fs::path& path, std::uintmax_t size) {
  const std::string head = ReadBytes(path, 0, 84);
  const bool ascii =
      Lower(head.substr(0, 5)) == "solid" && head.find('\n') != std::string::npos && size != 84;
  if (ascii || head.size() < 84) return;  // ASCII STL declares no counts
  std::uint32_t count = 0;
  std::memcpy(&count, head.data() + 80, 4);
  CheckCount(path, count, "triangles");
  if (84 + 50ull * count > size) {
    ThrowMeshError(path, "binary STL declares " + std::to_string(count) +
                             " triangles, more than its " + std::to_string(size) + " bytes hold");
  }
}

void CheckOff(const fs::path& path, std::uintmax_t size) {
  std::istringstream words(ReadBytes(path, 0, 4096));
  std::string magic;
  long double vertices = 0, faces = 0;
  words >> magic >> vertices >> faces;
  if (!words) return;  // assimp reports the malformed header
  CheckCount(path, static_cast<std::uint64_t>(std::max<long double>(faces, 0)), "faces");
  if (vertices * 6 + faces * 4 > size) {
    ThrowMeshError(path, "OFF header declares more vertices and faces than its " +
                             std::to_string(size) + " bytes hold");
  }
}

// Every count="N" in the file (float_array, accessor, polylist, p...): each
// value takes at least one byte of text, so their sum is bounded by the size.
void CheckCollada(const fs::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  constexpr std::size_t kChunk = 1 << 20, kOverlap = 64;
  std::string window;
  long double total = 0;
  for (std::uintmax_t done = 0; done < size;) {
    std::string chunk(kChunk, '\0');
    in.read(chunk.data(), kChunk);
    chunk.resize(static_cast<std::size_t>(in.gcount()));
    if (chunk.empty()) break;
    done += chunk.size();
    window += chunk;
    // Matches that start in the overlap kept from the last chunk were counted there.
    for (std::size_t at = window.find("count=\""); at != std::string::npos;
         at = window.find("count=\"", at + 7)) {
      if (at + 7 + 24 > window.size() && done < size) break;  // read on, then count it
      const long double n = std::strtold(window.c_str() + at + 7, nullptr);
      if (n > size) {
        ThrowMeshError(path, "Collada declares count=\"" + window.substr(at + 7, 20).substr(0, 20) +
                                 "\", more values than its " + std::to_string(size) +
                                 " bytes hold");
      }
      total += n;
      window[at] = '_';  // counted
    }
    if (total > 4.0L * size) {
      ThrowMeshError(path, "Collada declares more values in its count= attributes than its " +
                               std::to_string(size) + " bytes hold");
    }
    if (window.size() > kOverlap) window.erase(0, window.size() - kOverlap);
  }
}

std::uintmax_t GltfBufferBytes(const fs::path& path, const nlohmann::json& buffer,
                               std::uintmax_t glb_bin) {
  if (!buffer.contains("uri")) return glb_bin;
  const std::string uri = buffer["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) return uri.size() * 3 / 4;
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path.parent_path() / uri, ec);
  return ec ? 0 : bytes;
}

// Buffers no longer than their data, views within buffers, accessors within views.
void CheckGltfJson(const fs::path& path, const nlohmann::json& doc, std::uintmax_t glb_bin) {
  std::vector<long double> buffers, views;
  for (const auto& b : doc.value("buffers", nlohmann::json::array())) {
    const long double declared = b.value("byteLength", 0.0L);
    if (declared > GltfBufferBytes(path, b, glb_bin)) {
      ThrowMeshError(path, "glTF buffer declares " + std::to_string(static_cast<double>(declared)) +
                               " bytes, more than its data holds");
    }
    buffers.push_back(declared);
  }
  for (const auto& v : doc.value("bufferViews", nlohmann::json::array())) {
    const std::size_t b = v.value("buffer", std::size_t{0});
    const long double end = v.value("byteOffset", 0.0L) + v.value("byteLength", 0.0L);
    if (b >= buffers.size() || end > buffers[b])
      ThrowMeshError(path, "glTF bufferView outside its buffer");
    views.push_back(v.value("byteLength", 0.0L));
  }
  static const std::map<std::string, int> components = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
  for (const auto& a : doc.value("accessors", nlohmann::json::array())) {
    const long double count = a.value("count", 0.0L);
    CheckCount(path, static_cast<std::uint64_t>(std::max<long double>(count, 0)),
               "accessor elements", true);
    const auto n = components.find(a.value("type", std::string("SCALAR")));
    const long double bytes = count * (n == components.end() ? 1 : n->second);
    const std::size_t view = a.value("bufferView", views.size());
    if (view < views.size() && bytes > views[view]) {
      ThrowMeshError(path, "glTF accessor declares " + std::to_string(static_cast<double>(count)) +
                               " elements, more than its bufferView holds");
    }
  }
}

void CheckGltf(const fs::path& path, std::uintmax_t size, bool binary) {
  try {
    if (!binary) {
      if (size > (64u << 20)) ThrowMeshError(path, "glTF JSON over 64 MiB; use binary glTF (.glb)");
      CheckGltfJson(path, nlohmann::json::parse(ReadBytes(path, 0, size)), 0);
      return;
    }
    const std::string head = ReadBytes(path, 0, 20);
    if (head.size() < 20 || head.compare(0, 4, "glTF") != 0)
      ThrowMeshError(path, "not a binary glTF file");
    std::uint32_t json_len = 0;
    std::memcpy(&json_len, head.data() + 12, 4);
    if (20ull + json_len > size)
      ThrowMeshError(path, "binary glTF's JSON chunk runs past the file's end");
    const std::uintmax_t bin = size - 20 - json_len;
    CheckGltfJson(path, nlohmann::json::parse(ReadBytes(path, 20, json_len)), bin);
  } catch (const nlohmann::json::exception& e) {
    ThrowMeshError(path, std::string("malformed glTF JSON: ") + e.what());
  }
}

}  // namespace

void CheckMeshFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) ThrowMeshError(path, "no such mesh file");
  if (!fs::is_regular_file(status))
    ThrowMeshError(path, "not a regular file (a folder, FIFO or device)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowMeshError(path, "cannot read the mesh file: " + ec.message());
  if (size == 0) ThrowMeshError(path, "the mesh file is empty");
  if (size > kMaxMeshFileBytes) {
    ThrowMeshError(path, "the mesh file has " + std::to_string(size) +
                             " bytes, over the limit of " + std::to_string(kMaxMeshFileBytes) +
                             " (kMaxMeshFileBytes)");
  }
  // By content as well as by name: assimp also reads a PLY named .txt.
  const std::string ext = Lower(path.extension().string());
  const std::string head = ReadBytes(path, 0, 4096);
  if (head.rfind("ply", 0) == 0 || ext == ".ply")
    CheckPly(path, size);
  else if (head.rfind("glTF", 0) == 0 || ext == ".glb")
    CheckGltf(path, size, true);
  else if (head.find("<COLLADA") != std::string::npos || ext == ".dae")
    CheckCollada(path, size);
  else if (ext == ".gltf")
    CheckGltf(path, size, false);
  else if (ext == ".stl" || Lower(head.substr(0, 5)) == "solid")
    CheckStl(path, size);
  else if (head.rfind("OFF", 0) == 0 || ext == ".off")
    CheckOff(path, size);
}

}  // namespace evacsim::engine
