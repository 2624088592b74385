target_sources(engine_tests PRIVATE
  scene_test.cc)
