// evacsim: simulator and planner for robot-guided evacuation.
#include <cstdio>
#include <exception>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"evacsim: robot-guided evacuation with a viewpoint-constrained NMPC"};
  // Checked after parsing, so that an unknown word is named as such instead
  // of being reported as a missing subcommand.
  app.require_subcommand(0, 1);
  app.get_formatter()->column_width(40);
  evacsim::app::AddRunCommand(app);
  evacsim::app::AddMapCommand(app);
  evacsim::app::AddTrialsCommand(app);
  evacsim::app::AddRenderCommand(app);
  evacsim::app::AddVideoCommand(app);
  evacsim::app::AddPlayCommand(app);
  evacsim::app::AddAnalyzeCommand(app);
  evacsim::app::AddBenchCommand(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::fprintf(stderr,
                   "evacsim: a subcommand is required: run, trials, merge, map, render, video, "
                   "play, analyze, bench "
                   "(see evacsim --help)\n");
      return 2;
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "evacsim: %s (see evacsim --help)\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evacsim: %s\n", e.what());
    return 1;
  }
  return 0;
}
