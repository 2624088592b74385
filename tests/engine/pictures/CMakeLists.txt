target_sources(engine_tests PRIVATE
  box_plot_test.cc
  canvas_test.cc
  map_picture_test.cc
  video_test.cc)
