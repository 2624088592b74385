# Test sources of tests/app are listed here.
# The CLI smoke tests run the real evacsim binary (EVACSIM_BINARY).
evacsim_test_binary(app_tests integration
  cli_test.cc
  map_cli_test.cc
  trials_cli_test.cc)
target_link_libraries(app_tests PRIVATE GTest::gmock)
add_dependencies(app_tests evacsim)
