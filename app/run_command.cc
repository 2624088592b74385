#include "app/commands.h"

namespace evacsim::app {

void AddRunCommand(CLI::App& app) { app.add_subcommand("run", "Run one guided trial"); }

}  // namespace evacsim::app
