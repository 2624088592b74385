# cmake -DPYTHON=... -DGENERATOR=... -DCOMMITTED=... -DOUT=... -P regenerate.cmake
# Runs the generator into OUT and fails unless OUT and COMMITTED are the same
# bytes. Called by the AssetsRegenerate tests (tests/assets/CMakeLists.txt).
if(NOT PYTHON)
  message(FATAL_ERROR "python3 was not found when the build was configured: install it "
                      "(setup.sh does) and configure again; ${GENERATOR} cannot be checked")
endif()
if(NOT EXISTS "${COMMITTED}")
  message(FATAL_ERROR "the committed mesh ${COMMITTED} is missing")
endif()
get_filename_component(out_dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${out_dir}")
file(REMOVE "${OUT}")
execute_process(COMMAND "${PYTHON}" "${GENERATOR}" "${OUT}"
                RESULT_VARIABLE result ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed (${result}):\n${out}${err}")
endif()
message(STATUS "${err}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}" "${COMMITTED}"
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  file(SIZE "${OUT}" new_size)
  file(SIZE "${COMMITTED}" old_size)
  message(FATAL_ERROR "${OUT} (${new_size} bytes) differs from the committed ${COMMITTED} "
                      "(${old_size} bytes): regenerate it with\n  python3 ${GENERATOR} ${COMMITTED}")
endif()
