# The offline map: occupancy grid, free-space ellipses, route graph, turns.
evacsim_library(evacsim_guidance_mapping guidance/mapping
  distance_transform.cc
  ellipse.cc
  ellipse_overlap.cc
  ellipse_route.cc
  free_space_cover.cc
  offline_map.cc
  route_graph.cc
  turning_points.cc)
target_link_libraries(evacsim_guidance_mapping PUBLIC Eigen3::Eigen)
