# The guidance layer's tests, in one binary to keep CI link time low.
evacsim_test_binary(guidance_tests unit)
# The offline-map tests also run on the generated and the real maps (engine/maps).
target_link_libraries(guidance_tests PRIVATE evacsim_guidance evacsim_maps)
add_subdirectory(mapping)
add_subdirectory(nmpc)
add_subdirectory(solvers)

# Unit tests but for the closed loop of a guide and a human along a corridor.
# Slow: over 5 s in a -j1 run on the quiet machine (240 problems solved by
# both backends: 12.2 s).
evacsim_test_labels(guidance_tests
  INTEGRATION
    GuideTest.LeadsTheHumanTheWholeWayAlongALongCorridor
  SLOW
    InteriorPointSolverTest.AgreesWithIpoptOnRandomProblems)
