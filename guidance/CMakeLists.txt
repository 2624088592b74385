# guidance: the planner. Eigen and Ipopt only, and no engine header.
add_subdirectory(mapping)
add_subdirectory(nmpc)
add_subdirectory(solvers)

# The whole planner, for code that drops it into a robot.
add_library(evacsim_guidance INTERFACE)
target_link_libraries(evacsim_guidance INTERFACE
  evacsim_guidance_mapping evacsim_guidance_nmpc evacsim_guidance_solvers)
