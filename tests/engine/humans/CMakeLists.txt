target_sources(engine_tests PRIVATE
  cone_human_test.cc)
