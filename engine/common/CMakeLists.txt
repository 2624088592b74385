# What every engine folder uses: poses and angles, statistics, file reading
# and atomic writing, text quoted in messages, the YAML reader, the worker pool.
evacsim_library(evacsim_common engine/common
  atomic_file.cc
  csv_cells.cc
  printable.cc
  read_file.cc
  statistics.cc
  worker_pool.cc
  yaml_reader.cc)
target_link_libraries(evacsim_common PUBLIC Eigen3::Eigen yaml-cpp)
