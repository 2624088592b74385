cmake_minimum_required(VERSION 3.22)
project(evacsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(EVACSIM_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(assimp 5 REQUIRED)  # mesh files of any format, for the 3D world
find_package(Boost 1.74 REQUIRED)  # header-only: Geometry (Fréchet) and Math (F distribution)
# Bullet's CMake config gives paths relative to nothing (Debian 3.24), so
# pkg-config; single precision, as the mesh is stored in floats.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# OpenGL without a display or GPU (llvmpipe); it exports the gl* functions.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Our own code is warning-free; third-party headers are included as SYSTEM.
set(EVACSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# evacsim_library(NAME FOLDER sources...): one concept folder as one static
# library. Its include root in the build tree holds only FOLDER (a link to
# the sources), so a target sees the headers of the targets it links and no
# others: a guidance target that includes an engine header does not compile.
function(evacsim_library name folder)
  add_library(${name} STATIC ${ARGN})
  set(root "${PROJECT_BINARY_DIR}/include/${name}")
  get_filename_component(parent "${root}/${folder}" DIRECTORY)
  file(MAKE_DIRECTORY "${parent}")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${root}/${folder}" SYMBOLIC)
  target_include_directories(${name} PUBLIC "${root}")
  target_compile_options(${name} PRIVATE ${EVACSIM_WARNINGS})
endfunction()

add_subdirectory(guidance)
add_subdirectory(engine)
add_subdirectory(app)

if(EVACSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
