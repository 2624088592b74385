# Test sources of tests/engine are listed here.
evacsim_test_binary(engine_tests integration
  atomic_file_test.cc
  cone_human_test.cc
  evaluation_test.cc
  geodesic_test.cc
  grid_world_test.cc
  handoff_test.cc
  map_generators_test.cc
  map_picture_test.cc
  map_server_test.cc
  png_writer_test.cc
  raster_test.cc
  scene_test.cc
  sweep_test.cc
  trajectory_log_test.cc
  trial_test.cc
  worker_pool_test.cc
  world_scenes_test.cc)
target_link_libraries(engine_tests PRIVATE GTest::gmock ZLIB::ZLIB)
