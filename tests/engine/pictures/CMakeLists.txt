target_sources(engine_tests PRIVATE
  canvas_test.cc
  map_picture_test.cc
  video_test.cc)
