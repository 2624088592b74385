target_sources(engine_tests PRIVATE
  bullet_scene_test.cc
  floor_height_test.cc
  geodesic_test.cc
  grid_world_test.cc
  mesh_flattening_test.cc
  mesh_loader_test.cc
  mesh_world_test.cc
  world_scenes_test.cc)
target_link_libraries(engine_tests PRIVATE opencv_imgproc)  # mesh_flattening_test's connectedComponents
