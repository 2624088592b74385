target_sources(engine_tests PRIVATE
  deadlock_regression_test.cc
  row_journal_test.cc
  sweep_repeat_test.cc
  sweep_test.cc)
