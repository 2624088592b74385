# The engine's tests, in one binary; each folder lists its own sources.
evacsim_test_binary(engine_tests integration)
target_link_libraries(engine_tests PRIVATE
  evacsim_batch evacsim_scene evacsim_sim evacsim_maps evacsim_pictures evacsim_world
  evacsim_humans evacsim_common evacsim_guidance
  opencv_core opencv_imgcodecs opencv_videoio)  # tests that write and read back images and video
add_subdirectory(batch)
add_subdirectory(common)
add_subdirectory(humans)
add_subdirectory(maps)
add_subdirectory(pictures)
add_subdirectory(scene)
add_subdirectory(sim)
add_subdirectory(world)
