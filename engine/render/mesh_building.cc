#include "engine/render/mesh_building.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::engine {
namespace {

constexpr float kPi = 3.14159265358979f;
const TriangleMesh::Color kWhite = {255, 255, 255};

void RequirePositive(float value, const char* name) {
  if (!(value > 0.0f) || !std::isfinite(value))
    throw std::invalid_argument(std::string(name) + " must be positive and finite");
}

void RequireAtLeast(int value, int least, const char* name) {
  if (value < least)
    throw std::invalid_argument(std::string(name) + " must be at least " + std::to_string(least));
}

// The quad a, b, c, d (counter-clockwise seen from outside) as two triangles.
void AddQuad(int a, int b, int c, int d, TriangleMesh* mesh) {
  mesh->triangles.emplace_back(a, b, c);
  mesh->triangles.emplace_back(a, c, d);
}

void Paint(const TriangleMesh::Color& color, TriangleMesh* mesh) {
  mesh->colors.assign(mesh->vertices.size(), color);
}

}  // namespace

void AppendTransformed(const TriangleMesh& part, const Eigen::Isometry3f& pose, TriangleMesh* out) {
  const int offset = static_cast<int>(out->vertices.size());
  // Colours stay one per vertex: a white fill for whichever side has none
  // (an empty mesh has no colours yet, and takes the part's).
  const bool coloured = !out->colors.empty() || !part.colors.empty();
  if (coloured) out->colors.resize(out->vertices.size(), kWhite);
  for (const Eigen::Vector3f& v : part.vertices) out->vertices.push_back(pose * v);
  if (coloured) {
    if (part.colors.size() == part.vertices.size())
      out->colors.insert(out->colors.end(), part.colors.begin(), part.colors.end());
    else
      out->colors.resize(out->vertices.size(), kWhite);
  }
  for (const Eigen::Vector3i& t : part.triangles)
    out->triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

TriangleMesh Box(const Eigen::Vector3f& half_extents, const TriangleMesh::Color& color) {
  for (int k = 0; k < 3; ++k) RequirePositive(half_extents[k], "box half extent");
  TriangleMesh mesh;
  // Vertex i has bit 0 for +x, bit 1 for +y, bit 2 for +z.
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? half_extents.x() : -half_extents.x(),
                               (i & 2) ? half_extents.y() : -half_extents.y(),
                               (i & 4) ? half_extents.z() : -half_extents.z());
  }
  AddQuad(1, 3, 7, 5, &mesh);  // +x
  AddQuad(0, 4, 6, 2, &mesh);  // -x
  AddQuad(2, 6, 7, 3, &mesh);  // +y
  AddQuad(0, 1, 5, 4, &mesh);  // -y
  AddQuad(4, 5, 7, 6, &mesh);  // +z
  AddQuad(0, 2, 3, 1, &mesh);  // -z
  Paint(color, &mesh);
  return mesh;
}

TriangleMesh Prism(float radius, float height, int sides, const TriangleMesh::Color& color) {
  RequirePositive(radius, "prism radius");
  RequirePositive(height, "prism height");
  RequireAtLeast(sides, 3, "prism sides");
  TriangleMesh mesh;
  // Bottom ring 0..sides-1, top ring sides..2*sides-1, then the two cap centres.
  for (float z : {-0.5f * height, 0.5f * height}) {
    for (int i = 0; i < sides; ++i) {
      const float angle = 2.0f * kPi * i / sides;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
    }
  }
  const int bottom_centre = 2 * sides, top_centre = 2 * sides + 1;
  mesh.vertices.emplace_back(0.0f, 0.0f, -0.5f * height);
  mesh.vertices.emplace_back(0.0f, 0.0f, 0.5f * height);
  for (int i = 0; i < sides; ++i) {
    const int next = (i + 1) % sides;
    AddQuad(i, next, sides + next, sides + i, &mesh);
    mesh.triangles.emplace_back(top_centre, sides + i, sides + next);
    mesh.triangles.emplace_back(bottom_centre, next, i);
  }
  Paint(color, &mesh);
  return mesh;
}

TriangleMesh Sphere(float radius, int rings, int segments, const TriangleMesh::Color& color) {
  RequirePositive(radius, "sphere radius");
  RequireAtLeast(rings, 2, "sphere rings");
  RequireAtLeast(segments, 3, "sphere segments");
  TriangleMesh mesh;
  // The north pole, the rings - 1 inner circles from north to south, the south pole.
  mesh.vertices.emplace_back(0.0f, 0.0f, radius);
  for (int j = 1; j < rings; ++j) {
    const float polar = kPi * j / rings;
    for (int i = 0; i < segments; ++i) {
      const float azimuth = 2.0f * kPi * i / segments;
      mesh.vertices.emplace_back(radius * std::sin(polar) * std::cos(azimuth),
                                 radius * std::sin(polar) * std::sin(azimuth),
                                 radius * std::cos(polar));
    }
  }
  mesh.vertices.emplace_back(0.0f, 0.0f, -radius);
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  auto at = [segments](int circle, int i) { return 1 + circle * segments + i % segments; };
  for (int i = 0; i < segments; ++i) {
    mesh.triangles.emplace_back(0, at(0, i), at(0, i + 1));
    for (int c = 0; c + 1 < rings - 1; ++c)
      AddQuad(at(c, i), at(c + 1, i), at(c + 1, i + 1), at(c, i + 1), &mesh);
    mesh.triangles.emplace_back(south, at(rings - 2, i + 1), at(rings - 2, i));
  }
  Paint(color, &mesh);
  return mesh;
}

}  // namespace evacsim::engine
