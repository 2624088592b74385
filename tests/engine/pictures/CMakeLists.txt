target_sources(engine_tests PRIVATE
  map_picture_test.cc
  png_writer_test.cc
  raster_test.cc)
