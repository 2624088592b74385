# The meshes the renderer draws for the UAV and the person: pure geometry in
# their own frames, no OpenGL, so they are tested and reused without a context.
evacsim_library(evacsim_render_models engine/render
  avatar_model.cc
  mesh_building.cc
  uav_model.cc)
target_link_libraries(evacsim_render_models PUBLIC evacsim_world)  # triangle_mesh.h
