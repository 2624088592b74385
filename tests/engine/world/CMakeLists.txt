target_sources(engine_tests PRIVATE
  bullet_scene_test.cc
  geodesic_test.cc
  grid_world_test.cc
  mesh_loader_test.cc
  world_scenes_test.cc)
