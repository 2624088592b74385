# Top-down pictures of maps and trials and the box plots of `analyze` (drawn
# on OpenCV canvases), their PNG bytes, and the trial video (the only target
# with OpenCV's videoio).
evacsim_library(evacsim_pictures engine/pictures
  box_plot.cc
  canvas.cc
  map_picture.cc
  offline_map_picture.cc
  trial_picture.cc
  video.cc)
target_link_libraries(evacsim_pictures
  PUBLIC evacsim_sim evacsim_guidance_mapping opencv_core
  PRIVATE evacsim_common opencv_imgproc opencv_imgcodecs opencv_videoio)
