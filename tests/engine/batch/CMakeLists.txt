target_sources(engine_tests PRIVATE
  deadlock_regression_test.cc
  sweep_test.cc)
