# The guidance layer's unit tests, in one binary to keep CI link time low.
evacsim_test_binary(guidance_tests unit
  allocation_test.cc
  block_tridiagonal_ldlt_test.cc
  bunch_kaufman_test.cc
  distance_transform_test.cc
  ellipse_overlap_test.cc
  free_space_cover_test.cc
  guide_test.cc
  interior_point_solver_test.cc
  ipopt_solver_test.cc
  nmpc_params_test.cc
  nmpc_problem_test.cc
  offline_map_test.cc
  route_follower_test.cc
  stage_cost_test.cc
  stage_kkt_test.cc
  turning_points_test.cc
  unicycle_test.cc
  warm_start_test.cc)
