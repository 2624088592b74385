# Rendering. evacsim_render_core is pure geometry and arithmetic, no OpenGL:
# the UAV's and the person's meshes, cameras and their placement per view,
# the render settings and the composite's layout, tested without a context.
# evacsim_render draws with OpenGL 3.3 core through OSMesa (never libGL
# beside it: its gl* symbols would win and every call would fail).
evacsim_library(evacsim_render_core engine/render
  avatar_model.cc
  camera.cc
  composite.cc
  mesh_building.cc
  render_settings.cc
  uav_model.cc
  view_cameras.cc)
target_link_libraries(evacsim_render_core PUBLIC evacsim_world opencv_core
  PRIVATE evacsim_common opencv_imgproc)

evacsim_library(evacsim_render engine/render
  chunked_mesh.cc
  mesh_buffer.cc
  offscreen_context.cc
  scene_renderer.cc
  shader_program.cc)
target_link_libraries(evacsim_render PUBLIC evacsim_render_core opencv_core
  PRIVATE PkgConfig::OSMESA opencv_imgproc)
