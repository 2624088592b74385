// The benchmarks of `evacsim bench`, one file each.
#pragma once

#include <CLI/CLI.hpp>

namespace evacsim::app {

// Each adds its subcommand to `bench`.
void AddMpcBench(CLI::App* bench);     // mpc_bench.cc: the NMPC on a closed loop
void AddMapBench(CLI::App* bench);     // map_bench.cc: offline-map builds and queries
void AddTrialsBench(CLI::App* bench);  // trials_bench.cc: sweep throughput
void AddWorldBench(CLI::App* bench);   // world_bench.cc: the 3D world of a mesh scene
void AddRenderBench(CLI::App* bench);  // render_bench.cc: off-screen frames of a mesh scene
void AddDetectBench(CLI::App* bench);  // detect_bench.cc: the UAV detector on rendered views
void AddTrial3dBench(CLI::App* bench);  // trial3d_bench.cc: a campus trial with the vision person

}  // namespace evacsim::app
