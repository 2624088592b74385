// What run and trials share about the person: --human overrides the scene's
// human.model, --keys its human.keys_file.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "engine/scene/scene.h"

namespace evacsim::app {

inline void AddHumanOptions(CLI::App* command, std::string* model, std::string* keys) {
  command
      ->add_option("--human", *model,
                   "The person: cone, vision or keys (default: the scene's human.model)")
      ->check(CLI::IsMember({"cone", "vision", "keys"}));
  command->add_option("--keys", *keys,
                      "Key file the keys person replays (default: the scene's human.keys_file)");
}

// Empty texts leave the scene as it is.
inline void ApplyHumanOptions(const std::string& model, const std::string& keys,
                              engine::Scene* scene) {
  if (!model.empty()) engine::ParseHumanModel(model, &scene->human.model);  // checked by CLI11
  if (!keys.empty()) scene->human.keys_file = std::filesystem::absolute(keys).string();
}

}  // namespace evacsim::app
