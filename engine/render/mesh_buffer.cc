#include "engine/render/mesh_buffer.h"

#include <cstdint>
#include <unordered_map>

#include "engine/render/gl.h"

namespace evacsim::engine {
namespace {

struct Vertex {
  float position[3];
  std::uint8_t color[4];
};

}  // namespace

MeshBuffer::MeshBuffer() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ebo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, color)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);
}

MeshBuffer::~MeshBuffer() {
  if (vao_ == 0) return;
  glDeleteBuffers(1, &ebo_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

MeshBuffer::MeshBuffer(MeshBuffer&& other) noexcept
    : vao_(other.vao_),
      vbo_(other.vbo_),
      ebo_(other.ebo_),
      index_count_(other.index_count_),
      bounds_(other.bounds_) {
  other.vao_ = other.vbo_ = other.ebo_ = 0;
}

void MeshBuffer::Upload(const TriangleMesh& mesh, const std::vector<int>& triangles) {
  // Only the vertices the triangles use, renumbered.
  std::unordered_map<int, std::uint32_t> local;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  bounds_.setEmpty();
  const auto add = [&](int t) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      auto [it, fresh] = local.emplace(v, std::uint32_t(vertices.size()));
      if (fresh) {
        const Eigen::Vector3f& p = mesh.vertices[v];
        const TriangleMesh::Color c =
            mesh.colors.empty() ? TriangleMesh::Color{180, 180, 180} : mesh.colors[v];
        vertices.push_back({{p.x(), p.y(), p.z()}, {c[0], c[1], c[2], 255}});
        bounds_.extend(p);
      }
      indices.push_back(it->second);
    }
  };
  if (triangles.empty()) {
    for (int t = 0; t < int(mesh.triangles.size()); ++t) add(t);
  } else {
    for (int t : triangles) add(t);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Vertex), vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  index_count_ = indices.size();
}

void MeshBuffer::Draw() const {
  if (index_count_ == 0) return;
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, GLsizei(index_count_), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace evacsim::engine
