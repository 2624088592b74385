// evacsim bench: the benchmarks, each in its own file; each prints one JSON
// object on the last line of stdout.
#include "app/bench/bench.h"
#include "app/commands.h"

namespace evacsim::app {

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks; the last stdout line is JSON");
  bench->require_subcommand(0, 1);
  bench->callback([bench] {
    if (bench->get_subcommands().empty()) {
      throw CLI::ValidationError(
          "bench needs a benchmark: mpc, map, trials, world, render, detect or trial3d");
    }
  });
  AddMpcBench(bench);
  AddMapBench(bench);
  AddTrialsBench(bench);
  AddWorldBench(bench);
  AddRenderBench(bench);
  AddDetectBench(bench);
  AddTrial3dBench(bench);
}

}  // namespace evacsim::app
