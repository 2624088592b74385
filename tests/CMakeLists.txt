find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per source layer keeps the translation units few (CI time);
# each folder under tests/ adds its sources to its layer's binary, and labels
# let `ctest -L unit` pick a layer.
function(evacsim_test_binary name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${EVACSIM_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    EVACSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EVACSIM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    EVACSIM_BINARY="$<TARGET_FILE:evacsim>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(guidance)
add_subdirectory(engine)
add_subdirectory(app)
