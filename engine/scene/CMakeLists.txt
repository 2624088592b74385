# Scene files: the reader, and the trial a scene describes.
evacsim_library(evacsim_scene engine/scene
  mesh_scene_reader.cc
  mesh_world_builder.cc
  render_scene_reader.cc
  scene_reader.cc
  trial_builder.cc)
target_link_libraries(evacsim_scene
  PUBLIC evacsim_sim evacsim_render_core
  PRIVATE evacsim_common evacsim_maps)
