# Perception: the UAV found in a rendered image by its colours (OpenCV only,
# no GL; the humans link it).
evacsim_library(evacsim_perception engine/perception
  uav_detector.cc)
target_link_libraries(evacsim_perception PUBLIC opencv_core PRIVATE evacsim_common opencv_imgproc)

# The detector's test set and its scorer: the campus rendered off-screen with
# known poses (GL and scenes; only the tests and the benchmark link it).
evacsim_library(evacsim_perception_eval engine/perception
  detection_score.cc
  detection_test_set.cc)
target_link_libraries(evacsim_perception_eval
  PUBLIC evacsim_perception evacsim_render_core opencv_core
  PRIVATE evacsim_render evacsim_scene evacsim_sim evacsim_common)
