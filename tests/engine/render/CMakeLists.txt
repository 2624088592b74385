target_sources(engine_tests PRIVATE
  avatar_model_test.cc
  render_test.cc
  mesh_building_test.cc
  uav_model_test.cc)
