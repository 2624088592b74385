# The worlds a trial runs in: the World interface, ellipse unions, grid maps,
# and the geodesic distance on a grid.
evacsim_library(evacsim_world engine/world
  ellipse_world.cc
  floor_height.cc
  geodesic.cc
  grid_world.cc
  mesh_flattening.cc)
target_link_libraries(evacsim_world PUBLIC evacsim_guidance_mapping)
target_link_libraries(evacsim_world PRIVATE evacsim_common opencv_core opencv_imgproc)  # mesh_flattening
