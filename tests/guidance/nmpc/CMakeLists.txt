target_sources(guidance_tests PRIVATE
  allocation_test.cc
  deadlock_watch_test.cc
  guide_test.cc
  nmpc_params_test.cc
  nmpc_problem_test.cc
  route_follower_test.cc
  solve_case_test.cc
  stage_cost_test.cc
  unicycle_test.cc
  warm_start_test.cc)
