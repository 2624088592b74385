# The worlds a trial runs in: the World interface, ellipse unions, grid maps,
# the geodesic distance on a grid, and the 3D world of a building mesh
# (assimp, Bullet and OpenCV PRIVATE: bullet_scene.h hides Bullet behind a pimpl).
evacsim_library(evacsim_world engine/world
  building_extent.cc
  bullet_scene.cc
  ellipse_world.cc
  floor_height.cc
  furniture_placement.cc
  geodesic.cc
  grid_world.cc
  mesh_file_check.cc
  mesh_flattening.cc
  mesh_loader.cc
  mesh_world.cc
  up_axis.cc)
target_link_libraries(evacsim_world PUBLIC evacsim_guidance_mapping)
target_link_libraries(evacsim_world PRIVATE evacsim_common assimp::assimp
  nlohmann_json::nlohmann_json PkgConfig::BULLET opencv_core opencv_imgproc)
