target_sources(guidance_tests PRIVATE
  distance_transform_test.cc
  ellipse_overlap_test.cc
  ellipse_route_test.cc
  free_space_cover_test.cc
  offline_map_test.cc
  turning_points_test.cc)
