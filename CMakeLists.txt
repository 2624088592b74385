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
find_package(ZLIB REQUIRED)

# Our own code is warning-free; third-party headers are included as SYSTEM.
set(EVACSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# guidance: the planner. Eigen and Ipopt only.
add_library(evacsim_guidance STATIC
  guidance/block_tridiagonal_ldlt.cc
  guidance/bunch_kaufman.cc
  guidance/distance_transform.cc
  guidance/ellipse.cc
  guidance/ellipse_overlap.cc
  guidance/free_space_cover.cc
  guidance/guide.cc
  guidance/interior_point_solver.cc
  guidance/ipopt_solver.cc
  guidance/nmpc_params.cc
  guidance/nmpc_problem.cc
  guidance/offline_map.cc
  guidance/route_follower.cc
  guidance/solve_result.cc
  guidance/stage_kkt.cc
  guidance/stage_cost.cc
  guidance/turning_points.cc
  guidance/unicycle.cc
  guidance/warm_start.cc)
target_include_directories(evacsim_guidance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evacsim_guidance PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
target_compile_options(evacsim_guidance PRIVATE ${EVACSIM_WARNINGS})

# engine: worlds, agents, trial loop, metrics, recording.
add_library(evacsim_engine STATIC
  engine/atomic_file.cc
  engine/geodesic.cc
  engine/cone_human.cc
  engine/ellipse_world.cc
  engine/evaluation.cc
  engine/grid_world.cc
  engine/handoff.cc
  engine/map_generators.cc
  engine/map_picture.cc
  engine/map_server.cc
  engine/offline_map_io.cc
  engine/png_writer.cc
  engine/raster.cc
  engine/scene.cc
  engine/sweep.cc
  engine/trajectory_log.cc
  engine/trial_picture.cc
  engine/worker_pool.cc
  engine/trial.cc)
target_link_libraries(evacsim_engine PUBLIC evacsim_guidance yaml-cpp nlohmann_json::nlohmann_json)
target_link_libraries(evacsim_engine PRIVATE ZLIB::ZLIB)  # PNG output
target_compile_options(evacsim_engine PRIVATE ${EVACSIM_WARNINGS})

# app: the evacsim command line.
add_executable(evacsim
  app/main.cc
  app/bench_command.cc
  app/map_command.cc
  app/run_command.cc
  app/trials_command.cc)
target_link_libraries(evacsim PRIVATE evacsim_engine CLI11::CLI11)
target_compile_options(evacsim PRIVATE ${EVACSIM_WARNINGS})

if(EVACSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
