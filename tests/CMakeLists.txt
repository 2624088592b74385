find_package(GTest REQUIRED)
include(GoogleTest)

# Data made outside the project (../shared/data beside the clone). A clone on
# its own has none: the tests that need it skip, naming the file (see
# shared_data.h). Point it elsewhere to try that: -DEVACSIM_SHARED_DIR=/nonexistent.
set(EVACSIM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder whose data/ the shared_data tests read")
cmake_path(ABSOLUTE_PATH EVACSIM_SHARED_DIR BASE_DIRECTORY "${PROJECT_SOURCE_DIR}" NORMALIZE
           OUTPUT_VARIABLE evacsim_shared_dir)

# One test binary per source layer keeps the translation units few (CI time);
# each folder under tests/ adds its sources to its layer's binary.
#
# evacsim_test_binary(name kind sources...): kind (unit or integration) is the
# label of the binary's tests unless evacsim_test_labels says otherwise. The
# tests are listed when ctest first needs them (PRE_TEST), not at build time.
# A value-parameterised test is named by its suffix alone (NO_PRETTY_VALUES:
# "Scene/BadScene.GivesFileLineAndProblem/GoalOutside"), without the bytes of
# its parameter, which change from build to build. Each test writes its
# GoogleTest report, with the figures it records (tests/figures.h), to
# test-results/<Suite>.<Test>.xml in the build folder.
function(evacsim_test_binary name kind)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${EVACSIM_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    EVACSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EVACSIM_SHARED_DIR="${evacsim_shared_dir}"
    EVACSIM_BINARY="$<TARGET_FILE:evacsim>"
    EVACSIM_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-results")
  gtest_discover_tests(${name} TEST_LIST ${name}_TESTS DISCOVERY_MODE PRE_TEST
                       DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                       XML_OUTPUT_DIR "${PROJECT_BINARY_DIR}/test-results")
  set_property(TARGET ${name} PROPERTY EVACSIM_TEST_KIND ${kind})
endfunction()

# A gtest test-name pattern ("Suite.Test", "Suite.*", "*Foo.*") as an
# anchored regular expression.
function(evacsim_pattern_regex out pattern)
  if(pattern MATCHES "[][()+^$|\\{}]")
    message(FATAL_ERROR "test label pattern '${pattern}': only letters, digits, '.', '/', '_', "
                        "'*' and '?' are allowed")
  endif()
  string(REPLACE "." "\\." regex "${pattern}")
  string(REPLACE "*" ".*" regex "${regex}")
  string(REPLACE "?" "." regex "${regex}")
  set(${out} "^(${regex})$" PARENT_SCOPE)
endfunction()

# evacsim_test_labels(name [UNIT patterns...] [INTEGRATION patterns...]
#                     [SLOW patterns...])
# Labels say what a test is: `unit` for a fast test of one piece,
# `integration` for closed loops, sweeps and the CLI (the binary's kind unless
# listed under the other one), `slow` for the tests measured over 5 s (-j1),
# `shared_data` for the tests of the suites whose name ends in SharedData,
# which read ../shared/data (tests/shared_data.h), `render` for those of the
# suites whose name starts with Render, which draw off-screen images, and
# `slurm` for those of the suites whose name starts with Slurm, which test the
# batch scripts (app/slurm), some on a Slurm of their own. Every test gets its
# labels once, after the tests are listed; a pattern that matches no test is
# warned about at each ctest run, so that a renamed test does not lose its label.
function(evacsim_test_labels name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "UNIT;INTEGRATION;SLOW")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "evacsim_test_labels(${name}): unknown ${arg_UNPARSED_ARGUMENTS}")
  endif()
  get_property(kind TARGET ${name} PROPERTY EVACSIM_TEST_KIND)
  if(kind STREQUAL "unit")
    set(other integration)
    set(other_patterns ${arg_INTEGRATION})
    set(unexpected ${arg_UNIT})
  else()
    set(other unit)
    set(other_patterns ${arg_UNIT})
    set(unexpected ${arg_INTEGRATION})
  endif()
  if(unexpected)
    message(FATAL_ERROR "evacsim_test_labels(${name}): its tests are ${kind} already")
  endif()
  string(CONCAT script "# Written by evacsim_test_labels (tests/CMakeLists.txt); ctest reads it\n"
                "# after it has listed the tests of ${name}.\n")
  foreach(table IN ITEMS other slow)
    if(table STREQUAL "other")
      set(patterns ${other_patterns})
    else()
      set(patterns ${arg_SLOW})
    endif()
    string(APPEND script "set(evacsim_${table}_patterns")
    foreach(pattern IN LISTS patterns)
      evacsim_pattern_regex(regex "${pattern}")
      string(APPEND script " [==[${pattern}]==] [==[${regex}]==]")
    endforeach()
    string(APPEND script ")\n")
  endforeach()
  string(APPEND script [=[
if(NOT DEFINED @name@_TESTS)
  return()  # not built yet: ctest lists @name@_NOT_BUILT instead
endif()
set(evacsim_unmatched ${evacsim_other_patterns} ${evacsim_slow_patterns})
foreach(evacsim_test IN LISTS @name@_TESTS)
  set(evacsim_labels @kind@)
  foreach(evacsim_table IN ITEMS other slow)
    set(evacsim_list ${evacsim_${evacsim_table}_patterns})
    while(NOT "${evacsim_list}" STREQUAL "")
      list(POP_FRONT evacsim_list evacsim_pattern evacsim_regex)
      if(evacsim_test MATCHES "${evacsim_regex}")
        if(evacsim_table STREQUAL "other")
          set(evacsim_labels @other@)
        else()
          list(APPEND evacsim_labels slow)
        endif()
        list(REMOVE_ITEM evacsim_unmatched "${evacsim_pattern}" "${evacsim_regex}")
      endif()
    endwhile()
  endforeach()
  list(REMOVE_DUPLICATES evacsim_labels)
  if(evacsim_test MATCHES "^([^./]*/)?[^./]*SharedData\\.")
    list(APPEND evacsim_labels shared_data)
  endif()
  if(evacsim_test MATCHES "^([^./]*/)?Render[^./]*\\.")
    list(APPEND evacsim_labels render)
  endif()
  if(evacsim_test MATCHES "^([^./]*/)?Slurm[^./]*\\.")
    list(APPEND evacsim_labels slurm)
  endif()
  set_tests_properties("${evacsim_test}" PROPERTIES LABELS "${evacsim_labels}")
endforeach()
while(NOT "${evacsim_unmatched}" STREQUAL "")
  list(POP_FRONT evacsim_unmatched evacsim_pattern evacsim_regex)
  message(WARNING "@name@: the label pattern '${evacsim_pattern}' matches no test")
endwhile()
]=])
  string(CONFIGURE "${script}" script @ONLY)
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${file}" "${script}")
  # After the include that lists the tests (gtest_discover_tests appended it).
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

add_subdirectory(assets)
add_subdirectory(guidance)
add_subdirectory(engine)
add_subdirectory(app)
