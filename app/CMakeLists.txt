# app: the evacsim command line.
add_executable(evacsim
  main.cc
  analyze_command.cc
  bench/bench_command.cc
  bench/detect_bench.cc
  bench/map_bench.cc
  bench/mpc_bench.cc
  bench/render_bench.cc
  bench/trial3d_bench.cc
  bench/trials_bench.cc
  bench/world_bench.cc
  map_command.cc
  play_command.cc
  play_frame.cc
  play_loop.cc
  play_window.cc
  render_command.cc
  run_command.cc
  trials_command.cc
  video_command.cc)
set(app_root "${PROJECT_BINARY_DIR}/include/evacsim_app")
file(MAKE_DIRECTORY "${app_root}")
file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${app_root}/app" SYMBOLIC)
target_include_directories(evacsim PRIVATE "${app_root}")
# opencv_highgui (play's window) brings libGL behind it; libOSMesa, linked directly
# through evacsim_render, comes first in the lookup, so its gl* functions win.
target_link_libraries(evacsim PRIVATE
  evacsim_analysis evacsim_batch evacsim_perception_eval evacsim_recording evacsim_scene evacsim_sim evacsim_maps evacsim_pictures evacsim_world
  evacsim_common evacsim_guidance CLI11::CLI11
  opencv_highgui     # play's window
  opencv_imgcodecs)  # bench detect --misses
target_compile_options(evacsim PRIVATE ${EVACSIM_WARNINGS})
# ./build/evacsim, as the README and setup.sh call it.
set_target_properties(evacsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
