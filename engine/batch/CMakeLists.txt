# Sweeps: start sampling, the worker-process runner, results.csv, the
# summary and the paper's Table I. A person who looks at images renders
# (evacsim_recording) in each worker.
evacsim_library(evacsim_batch engine/batch
  paper_table1.cc
  results_csv.cc
  start_sampling.cc
  sweep.cc
  sweep_summary.cc)
target_link_libraries(evacsim_batch
  PUBLIC evacsim_scene nlohmann_json::nlohmann_json
  PRIVATE evacsim_common evacsim_recording)
