target_sources(engine_tests PRIVATE
  map_generators_test.cc
  map_server_test.cc)
