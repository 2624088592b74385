# The people being guided, behind the Human interface the trial loop talks to,
# and how they perceive the UAV (UavSight).
evacsim_library(evacsim_humans engine/humans
  cone_human.cc
  cone_sight.cc
  handoff_follower.cc
  key_human.cc
  key_script.cc
  vision_human.cc)
target_link_libraries(evacsim_humans PUBLIC evacsim_common evacsim_world)
