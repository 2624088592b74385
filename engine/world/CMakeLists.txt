# The worlds a trial runs in: the World interface, ellipse unions, grid maps,
# and the geodesic distance on a grid.
evacsim_library(evacsim_world engine/world
  ellipse_world.cc
  geodesic.cc
  grid_world.cc)
target_link_libraries(evacsim_world PUBLIC evacsim_guidance_mapping)
