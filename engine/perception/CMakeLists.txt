# Perception: the UAV found in a rendered image by its colours (OpenCV only,
# no GL; the humans link it).
evacsim_library(evacsim_perception engine/perception
  uav_detector.cc)
target_link_libraries(evacsim_perception PUBLIC opencv_core PRIVATE evacsim_common opencv_imgproc)
