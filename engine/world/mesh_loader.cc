#include "engine/world/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "engine/world/mesh_error.h"
#include "engine/world/mesh_file_check.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;

std::string FirstLine(std::string text, std::size_t max_chars = 200) {
  text = text.substr(0, text.find_first_of("\r\n"));
  return text.size() > max_chars ? text.substr(0, max_chars) + "..." : text;
}

// The up axis the file declares, if any.
std::optional<Axis> DeclaredUp(const fs::path& path, const aiScene& scene) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".gltf" || ext == ".glb") return Axis::kY;
  std::ifstream in(path, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.find("<COLLADA") != std::string::npos) {
    const std::size_t at = head.find("<up_axis>");
    if (at == std::string::npos) return Axis::kY;  // Collada's default
    Axis axis = Axis::kY;
    const std::size_t letter = head.find_first_not_of(" \t\r\n", at + 9);
    if (letter != std::string::npos) ParseAxis(head.substr(letter, 1), &axis);
    return axis;
  }
  int up = -1;
  if (scene.mMetaData && scene.mMetaData->Get("UpAxis", up) && up >= 0 && up <= 2) {
    return static_cast<Axis>(up);
  }
  return std::nullopt;
}

TriangleMesh::Color ToColor(const aiColor4D& c) {
  auto byte = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {byte(c.r), byte(c.g), byte(c.b)};
}

TriangleMesh::Color MaterialColor(const aiScene& scene, const aiMesh& mesh) {
  aiColor4D diffuse(0.7f, 0.7f, 0.7f, 1.0f);
  if (mesh.mMaterialIndex < scene.mNumMaterials) {
    scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
  }
  return ToColor(diffuse);
}

struct Collector {
  const fs::path& path;
  const aiScene& scene;
  float scale;
  LoadedMesh out;

  void AddMesh(const aiMesh& mesh, const aiMatrix4x4& transform) {
    const int base = static_cast<int>(out.mesh.vertices.size());
    const TriangleMesh::Color flat = MaterialColor(scene, mesh);
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D v = transform * mesh.mVertices[i];
      const Eigen::Vector3f p = scale * Eigen::Vector3f(v.x, v.y, v.z);
      if (!p.allFinite()) {
        ThrowMeshError(path, "vertex " + std::to_string(base + i) + " is not finite (NaN or inf)");
      }
      out.mesh.vertices.push_back(p);
      out.mesh.colors.push_back(mesh.HasVertexColors(0) ? ToColor(mesh.mColors[0][i]) : flat);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) AddFace(mesh, mesh.mFaces[f], base);
  }

  void AddFace(const aiMesh& mesh, const aiFace& face, int base) {
    if (face.mNumIndices != 3) return;  // points and lines: not surfaces
    const unsigned* i = face.mIndices;
    if (i[0] >= mesh.mNumVertices || i[1] >= mesh.mNumVertices || i[2] >= mesh.mNumVertices) {
      ++out.dropped_degenerate;
      return;
    }
    const Eigen::Vector3i t(base + int(i[0]), base + int(i[1]), base + int(i[2]));
    const Eigen::Vector3f& a = out.mesh.vertices[t[0]];
    const Eigen::Vector3f& b = out.mesh.vertices[t[1]];
    const Eigen::Vector3f& c = out.mesh.vertices[t[2]];
    if ((b - a).cross(c - a).squaredNorm() <= 1e-20f) {
      ++out.dropped_degenerate;
      return;
    }
    out.mesh.triangles.push_back(t);
  }

  void AddNode(const aiNode& node, const aiMatrix4x4& parent, int depth) {
    if (depth > 256) ThrowMeshError(path, "the node hierarchy is over 256 levels deep");
    const aiMatrix4x4 transform = parent * node.mTransformation;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      if (node.mMeshes[m] < scene.mNumMeshes) AddMesh(*scene.mMeshes[node.mMeshes[m]], transform);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      AddNode(*node.mChildren[c], transform, depth + 1);
  }
};

void ChooseUp(const fs::path& path, const aiScene& scene, const MeshLoadOptions& options,
              LoadedMesh* loaded) {
  const UpEstimate geometry = EstimateUp(loaded->mesh);
  const std::optional<Axis> declared = DeclaredUp(path, scene);
  bool positive = true;
  if (options.up) {
    loaded->up = *options.up;
    loaded->up_source = "scene";
  } else if (declared) {
    loaded->up = *declared;
    loaded->up_source = "file";
  } else {
    loaded->up = geometry.axis;
    positive = geometry.positive;
    loaded->up_source = "geometry";
  }
  if (loaded->up_source != "geometry" && geometry.decisive && geometry.axis != loaded->up) {
    loaded->warnings.push_back(
        path.string() + ": warning: the " + loaded->up_source + " says " + ToString(loaded->up) +
        " is up, but the floor lies across " + ToString(geometry.axis) +
        "; if the mesh is on its side, set world.mesh.up: " + ToString(geometry.axis));
  }
  RotateToZUp(loaded->up, positive, &loaded->mesh);
}

}  // namespace

LoadedMesh LoadMesh(const fs::path& file, const MeshLoadOptions& options) {
  if (!(options.units_to_meters > 0.0) || !std::isfinite(options.units_to_meters)) {
    ThrowMeshError(file, "units_to_meters must be a positive number");
  }
  CheckMeshFile(file);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    ThrowMeshError(file, "cannot read the mesh: " + FirstLine(importer.GetErrorString()));
  }
  Collector collector{file, *scene, static_cast<float>(options.units_to_meters), {}};
  collector.AddNode(*scene->mRootNode, aiMatrix4x4(), 0);
  LoadedMesh loaded = std::move(collector.out);
  if (loaded.mesh.triangles.empty()) {
    ThrowMeshError(file, loaded.dropped_degenerate > 0
                             ? "no triangles: all " + std::to_string(loaded.dropped_degenerate) +
                                   " are degenerate"
                             : "the mesh has no triangles");
  }
  if (loaded.mesh.triangles.size() > kMaxMeshTriangles) {
    ThrowMeshError(file, "has " + std::to_string(loaded.mesh.triangles.size()) +
                             " triangles, over the limit of " + std::to_string(kMaxMeshTriangles) +
                             " (kMaxMeshTriangles)");
  }
  ChooseUp(file, *scene, options, &loaded);
  return loaded;
}

}  // namespace evacsim::engine
