# The committed meshes are the generators' output, byte for byte: each test
# runs assets/<name>/generate.py into the build folder and compares the file
# with assets/<name>/<name>.ply (regenerate.cmake). A change to a generator or
# to assets/scan_mesh.py must come with the regenerated mesh:
#   python3 assets/campus/generate.py assets/campus/campus.ply
# Without python3 (setup.sh installs it) the tests fail, saying so.
find_package(Python3 COMPONENTS Interpreter)

foreach(asset IN ITEMS campus corridor_l)
  if(asset STREQUAL "campus")
    set(test_name AssetsRegenerate.Campus)
  else()
    set(test_name AssetsRegenerate.CorridorL)
  endif()
  if(Python3_Interpreter_FOUND)
    set(python "${Python3_EXECUTABLE}")
  else()
    set(python "")
  endif()
  add_test(NAME ${test_name}
           COMMAND ${CMAKE_COMMAND}
             "-DPYTHON=${python}"
             "-DGENERATOR=${PROJECT_SOURCE_DIR}/assets/${asset}/generate.py"
             "-DCOMMITTED=${PROJECT_SOURCE_DIR}/assets/${asset}/${asset}.ply"
             "-DOUT=${PROJECT_BINARY_DIR}/assets_check/${asset}.ply"
             -P "${CMAKE_CURRENT_SOURCE_DIR}/regenerate.cmake")
  set_tests_properties(${test_name} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()
