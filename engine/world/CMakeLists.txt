# The worlds a trial runs in: the World interface, ellipse unions, grid maps,
# the geodesic distance on a grid, and the Bullet collision world of a 3D
# scene (Bullet PRIVATE: bullet_scene.h hides it behind a pimpl).
evacsim_library(evacsim_world engine/world
  bullet_scene.cc
  ellipse_world.cc
  geodesic.cc
  grid_world.cc)
target_link_libraries(evacsim_world PUBLIC evacsim_guidance_mapping)
target_link_libraries(evacsim_world PRIVATE PkgConfig::BULLET)
