target_sources(engine_tests PRIVATE
  group_analysis_test.cc
  one_way_anova_test.cc
  path_metrics_test.cc
  run_paths_test.cc
  studentized_range_test.cc
  tukey_hsd_test.cc)
