# The trial loop (guided and hand-off), what a trial takes, its evaluation,
# the choice of NMPC backend, the pose source and the trajectory log.
evacsim_library(evacsim_sim engine/sim
  evaluation.cc
  failed_solve_recorder.cc
  handoff_trial.cc
  pose_tracking.cc
  trajectory_log.cc
  trial.cc
  trial_human.cc
  trial_setup.cc)
target_link_libraries(evacsim_sim
  PUBLIC evacsim_humans evacsim_world evacsim_guidance_nmpc nlohmann_json::nlohmann_json
  PRIVATE evacsim_common evacsim_guidance_solvers)
