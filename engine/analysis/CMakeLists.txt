# The paper's trajectory statistics (Sec. IV-D, Fig. 9): per-run path
# metrics, and one-way ANOVA and Tukey HSD between groups of runs.
evacsim_library(evacsim_analysis engine/analysis
  group_analysis.cc
  one_way_anova.cc
  path_metrics.cc
  run_paths.cc
  studentized_range.cc
  tukey_hsd.cc)
target_link_libraries(evacsim_analysis
  PUBLIC Boost::headers nlohmann_json::nlohmann_json
  PRIVATE evacsim_common)
