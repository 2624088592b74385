# The guidance layer's unit tests, in one binary to keep CI link time low.
evacsim_test_binary(guidance_tests unit)
# The offline-map tests also run on the generated and the real maps (engine/maps).
target_link_libraries(guidance_tests PRIVATE evacsim_guidance evacsim_maps)
add_subdirectory(mapping)
add_subdirectory(nmpc)
add_subdirectory(solvers)
