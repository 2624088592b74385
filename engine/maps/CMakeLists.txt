# 2D maps: ROS map_server files (read, with OpenCV decoding the image, and
# write), the generated Table I maps, and the offline map's JSON output.
evacsim_library(evacsim_maps engine/maps
  map_generators.cc
  map_image.cc
  map_server.cc
  offline_map_json.cc)
target_link_libraries(evacsim_maps
  PUBLIC evacsim_guidance_mapping nlohmann_json::nlohmann_json
  PRIVATE evacsim_common opencv_core opencv_imgcodecs)
