// What run and map share about a scene's 3D world: the --messiness flag and
// printing what loading the world warned about.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "engine/sim/trial_setup.h"
#include "engine/world/furniture_placement.h"

namespace evacsim::app {

inline CLI::Option* AddMessinessOption(CLI::App* command, std::string* level) {
  return command
      ->add_option("--messiness", *level,
                   "Furniture in a mesh world: zero, medium or high (default: the scene's)")
      ->check(CLI::IsMember({"zero", "medium", "high"}));
}

// Unset when the flag was not given (the scene's level then holds).
inline std::optional<engine::Messiness> MessinessOption(const std::string& text) {
  engine::Messiness level;
  if (text.empty() || !engine::ParseMessiness(text, &level)) return std::nullopt;
  return level;
}

inline void PrintWarnings(const engine::WorldModel& model) {
  for (const std::string& line : model.warnings) std::cerr << line << "\n";
}

}  // namespace evacsim::app
