# Top-down pictures of maps and trials, and the trial video.
evacsim_library(evacsim_pictures engine/pictures
  map_picture.cc
  offline_map_picture.cc
  png_writer.cc
  raster.cc
  trial_picture.cc)
target_link_libraries(evacsim_pictures
  PUBLIC evacsim_sim evacsim_guidance_mapping
  PRIVATE evacsim_common ZLIB::ZLIB)
