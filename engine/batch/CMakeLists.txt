# Sweeps: start sampling, the worker-process runner, results.csv and its
# journal, run folders, the summary and the paper's Tables I and II. A person who looks at images renders
# (evacsim_recording) in each worker.
evacsim_library(evacsim_batch engine/batch
  paper_table1.cc
  paper_table2.cc
  results_csv.cc
  row_journal.cc
  run_folder.cc
  start_sampling.cc
  sweep.cc
  sweep_summary.cc)
target_link_libraries(evacsim_batch
  PUBLIC evacsim_scene nlohmann_json::nlohmann_json
  PRIVATE evacsim_common evacsim_recording)
