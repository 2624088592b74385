# Scene files: the reader, and the trial a scene describes.
evacsim_library(evacsim_scene engine/scene
  scene_reader.cc
  trial_builder.cc)
target_link_libraries(evacsim_scene
  PUBLIC evacsim_sim
  PRIVATE evacsim_common evacsim_maps)
