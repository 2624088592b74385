target_sources(engine_tests PRIVATE
  uav_detector_test.cc)
