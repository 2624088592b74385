target_sources(engine_tests PRIVATE
  rendered_sight_test.cc)
