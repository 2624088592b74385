// Each evacsim subcommand registers itself on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace evacsim::app {

void AddRunCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddMapCommand(CLI::App& app);
void AddTrialsCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddVideoCommand(CLI::App& app);
void AddPlayCommand(CLI::App& app);
void AddAnalyzeCommand(CLI::App& app);

}  // namespace evacsim::app
