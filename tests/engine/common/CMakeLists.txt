target_sources(engine_tests PRIVATE
  atomic_file_test.cc
  worker_pool_test.cc)
