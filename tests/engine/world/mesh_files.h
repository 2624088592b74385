// Meshes written to files for the loader's tests: a small building made in
// code, and writers for OBJ, ASCII PLY and Collada with a chosen unit and up
// axis.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/world/triangle_mesh.h"
#include "tests/temp_dir.h"

namespace evacsim::testing {

// An axis-aligned box as 12 triangles, appended to `mesh`.
inline void AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                   engine::TriangleMesh* mesh) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                                i & 4 ? hi.z() : lo.z());
    mesh->colors.push_back({200, 200, 200});
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh->triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    mesh->triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

// Two rooms of about 6 m x 10 m side by side (x in [0, 12.04], y in
// [0, 10.06]) with a floor slab, 3 m walls 0.23 m thick, and a 1.24 m door
// between them; metres, z up. No face lies on a multiple of 0.1 m from the
// corner, so no 0.1 m cell boundary of the flattened map runs along one (a
// rounding would then move a whole wall by a cell).
inline engine::TriangleMesh TwoRooms() {
  engine::TriangleMesh m;
  AddBox({0, 0, -0.1f}, {12.04f, 10.06f, 0}, &m);        // floor slab
  AddBox({0, 0, 0}, {12.04f, 0.23f, 3}, &m);             // south
  AddBox({0, 9.83f, 0}, {12.04f, 10.06f, 3}, &m);        // north
  AddBox({0, 0, 0}, {0.23f, 10.06f, 3}, &m);             // west
  AddBox({11.81f, 0, 0}, {12.04f, 10.06f, 3}, &m);       // east
  AddBox({5.87f, 0, 0}, {6.11f, 4.43f, 3}, &m);          // middle wall, south of the door
  AddBox({5.87f, 5.67f, 0}, {6.11f, 10.06f, 3}, &m);     // ... north of it
  AddBox({5.87f, 4.43f, 2.23f}, {6.11f, 5.67f, 3}, &m);  // the door's lintel
  return m;
}

// The mesh as written in a file whose up axis is `up` and whose unit is
// `meter` metres: the inverse of what the loader applies.
inline engine::TriangleMesh AsWritten(engine::TriangleMesh m, char up, double meter) {
  for (Eigen::Vector3f& v : m.vertices) {
    Eigen::Vector3f w = v / static_cast<float>(meter);
    if (up == 'y') w = Eigen::Vector3f(w.x(), w.z(), -w.y());  // z up -> y up
    if (up == 'x') w = Eigen::Vector3f(w.z(), w.x(), w.y());   // z up -> x up
    v = w;
  }
  return m;
}

inline std::string ObjText(const engine::TriangleMesh& m) {
  std::ostringstream out;
  out.precision(9);
  for (const auto& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) {
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  return out.str();
}

inline std::string PlyText(const engine::TriangleMesh& m) {
  std::ostringstream out;
  out.precision(9);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return out.str();
}

// up_axis: "Y_UP", "Z_UP" or "" (none written: Collada's default, Y).
inline std::string ColladaText(const engine::TriangleMesh& m, const std::string& up_axis,
                               double meter) {
  std::ostringstream pos, idx;
  pos.precision(9);
  for (const auto& v : m.vertices) pos << v.x() << " " << v.y() << " " << v.z() << " ";
  for (const auto& t : m.triangles) idx << t[0] << " " << t[1] << " " << t[2] << " ";
  std::ostringstream out;
  out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")"
      << meter << "\"/>" << (up_axis.empty() ? "" : "<up_axis>" + up_axis + "</up_axis>")
      << R"(</asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count=")"
      << 3 * m.vertices.size() << "\">" << pos.str() << R"(</float_array>
      <technique_common><accessor source="#pa" count=")"
      << m.vertices.size()
      << R"(" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count=")"
      << m.triangles.size() << R"("><input semantic="VERTEX" source="#v" offset="0"/><p>)"
      << idx.str() << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  return out.str();
}

}  // namespace evacsim::testing
