target_sources(guidance_tests PRIVATE
  block_tridiagonal_ldlt_test.cc
  bunch_kaufman_test.cc
  feasibility_restoration_test.cc
  interior_point_solver_test.cc
  ipopt_solver_test.cc
  recorded_failures_test.cc
  stage_kkt_test.cc)
