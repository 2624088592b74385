target_sources(engine_tests PRIVATE
  floor_height_test.cc
  geodesic_test.cc
  grid_world_test.cc
  mesh_flattening_test.cc
  world_scenes_test.cc)
target_link_libraries(engine_tests PRIVATE opencv_imgproc)  # mesh_flattening_test's connectedComponents
