#include "engine/scene/mesh_world_builder.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "engine/world/building_extent.h"
#include "engine/world/bullet_scene.h"
#include "engine/world/mesh_error.h"
#include "engine/world/mesh_flattening.h"
#include "engine/world/mesh_loader.h"
#include "engine/world/mesh_world.h"

namespace evacsim::engine {
namespace {

SceneError Fail(const Scene& scene, int line, const std::string& problem) {
  return SceneError(scene.file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                    problem);
}

std::string Format(const Eigen::AlignedBox2d& box) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[[%.1f, %.1f], [%.1f, %.1f]]", box.min().x(), box.min().y(),
                box.max().x(), box.max().y());
  return buf;
}

LoadedMesh Load(const Scene& scene) {
  MeshLoadOptions options;
  options.units_to_meters = scene.world.mesh.units_to_meters;
  options.up = scene.world.mesh.up;
  try {
    return LoadMesh(scene.Resolve(scene.world.mesh.file), options);
  } catch (const MeshError& e) {
    throw Fail(scene, scene.world.mesh.line, std::string("world.mesh: ") + e.what());
  }
}

// The flattening's parameters; the area is the scene's bounds, or the
// building's extent with what lies outside it reported.
FlattenParams Flattening(const Scene& scene, const LoadedMesh& loaded,
                         std::vector<std::string>* warnings) {
  const SceneMesh& spec = scene.world.mesh;
  FlattenParams params;
  params.cell_m = spec.cell_m;
  params.band_low_m = spec.band_low_m;
  params.missing_floor = spec.missing_floor;
  params.band_high_m = spec.band_high_m.value_or(scene.uav.height_m + scene.uav.radius_m);
  if (spec.bounds) {
    params.bounds = *spec.bounds;
    return params;
  }
  const BuildingExtent extent = FindBuildingExtent(loaded.mesh);
  params.bounds = extent.box;
  if (extent.left_out > 0) {
    warnings->push_back(scene.Resolve(spec.file).string() +
                        ": warning: " + std::to_string(extent.left_out) +
                        " triangles lie outside the building's extent " + Format(extent.box) +
                        " and are left out of the map; set world.mesh.bounds to change it");
  }
  return params;
}

FlatMap Flatten(const Scene& scene, const TriangleMesh& mesh,
                const std::vector<FurnitureBox>& furniture, const FlattenParams& params) {
  try {
    return FlattenMesh(mesh, furniture, params);
  } catch (const std::exception& e) {  // limits and parameters
    throw Fail(scene, scene.world.mesh.line, std::string("world.mesh: ") + e.what());
  }
}

std::vector<FurnitureBox> Furnish(const Scene& scene, const FlatMap& bare,
                                  std::vector<int>* blocked) {
  FurnitureLayout layout = scene.world.furniture;
  if (!scene.world_only) {
    layout.keep_clear = {scene.human_start.position, scene.uav_start.position, scene.goal};
  }
  try {
    return PlaceFurniture(
        layout, scene.messiness, scene.sim.seed, bare.grid,
        [&bare](const Eigen::Vector2d& p) { return bare.FloorAt(p); }, blocked);
  } catch (const std::invalid_argument& e) {
    throw Fail(scene, scene.world.furniture_line, std::string("world.furniture: ") + e.what());
  }
}

}  // namespace

MeshWorldParts BuildMeshWorldParts(const Scene& scene) {
  MeshWorldParts parts;
  LoadedMesh loaded = Load(scene);
  parts.warnings = loaded.warnings;
  if (loaded.dropped_degenerate > 0) {
    parts.warnings.push_back(scene.Resolve(scene.world.mesh.file).string() +
                             ": warning: " + std::to_string(loaded.dropped_degenerate) +
                             " degenerate triangles dropped");
  }
  const FlattenParams params = Flattening(scene, loaded, &parts.warnings);
  auto flat = std::make_shared<FlatMap>(Flatten(scene, loaded.mesh, {}, params));
  parts.furniture = Furnish(scene, *flat, &parts.blocked_pathways);
  if (!parts.furniture.empty()) {
    flat = std::make_shared<FlatMap>(Flatten(scene, loaded.mesh, parts.furniture, params));
  }
  parts.flat = std::move(flat);
  parts.bullet = std::make_shared<const BulletScene>(loaded.mesh, parts.furniture);
  parts.mesh = std::make_shared<const TriangleMesh>(std::move(loaded.mesh));
  return parts;
}

WorldModel BuildMeshWorldModel(const Scene& scene) {
  MeshWorldParts parts = BuildMeshWorldParts(scene);
  guidance::OfflineMapParams map_params;
  // With a pose source the UAV may be up to noise * sqrt(2) from where it
  // plans to be: the planner keeps that much further from the walls, so that
  // the sphere itself (world.uav_radius_m) stays clear.
  map_params.uav_radius_m =
      scene.uav.radius_m + (scene.tracking ? std::sqrt(2.0) * scene.tracking->noise_m : 0.0);
  std::shared_ptr<const guidance::OfflineMap> map;
  try {
    map = std::make_shared<const guidance::OfflineMap>(parts.flat->grid, map_params);
  } catch (const std::invalid_argument& e) {  // e.g. no free cell in the flattened map
    throw Fail(scene, scene.world.mesh.line, std::string("world.mesh: ") + e.what());
  }
  MeshWorldParams world;
  world.eye_height_m = scene.human.eye_height_m;
  world.uav_height_m = scene.uav.height_m;
  world.uav_radius_m = scene.uav.radius_m;
  WorldModel model;
  model.world = std::make_shared<MeshWorld>(parts.bullet, parts.flat, world);
  model.grid = std::shared_ptr<const guidance::OccupancyGrid>(map, &map->grid());
  model.ellipses = map->ellipses();
  model.map = std::move(map);
  model.mesh = std::move(parts.mesh);
  model.furniture = std::move(parts.furniture);
  model.blocked_pathways = std::move(parts.blocked_pathways);
  model.warnings = std::move(parts.warnings);
  return model;
}

}  // namespace evacsim::engine
