#include "app/commands.h"

namespace evacsim::app {

void AddBenchCommand(CLI::App& app) { app.add_subcommand("bench", "Benchmarks"); }

}  // namespace evacsim::app
