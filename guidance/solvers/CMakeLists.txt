# The NMPC backends: Ipopt, and our structured interior-point method with its
# stage-wise KKT factorization (stage_kkt, block_tridiagonal_ldlt and
# bunch_kaufman are its internals).
evacsim_library(evacsim_guidance_solvers guidance/solvers
  block_tridiagonal_ldlt.cc
  bunch_kaufman.cc
  feasibility_restoration.cc
  interior_point_solver.cc
  ipopt_solver.cc
  stage_kkt.cc)
target_link_libraries(evacsim_guidance_solvers PUBLIC evacsim_guidance_nmpc PRIVATE PkgConfig::IPOPT)
