target_sources(engine_tests PRIVATE
  sweep_test.cc)
