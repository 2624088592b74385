# The viewpoint NMPC: model, costs, transcription, the solver interface, the
# receding-horizon guide and the route follower.
evacsim_library(evacsim_guidance_nmpc guidance/nmpc
  deadlock_watch.cc
  guide.cc
  nmpc_params.cc
  nmpc_problem.cc
  route_follower.cc
  solve_case.cc
  solve_result.cc
  stage_cost.cc
  unicycle.cc
  warm_start.cc)
target_link_libraries(evacsim_guidance_nmpc PUBLIC evacsim_guidance_mapping Eigen3::Eigen)
