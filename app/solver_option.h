// The --solver flag of run, trials and bench: an NMPC backend by name,
// checked while the command line is parsed, so that a bad name fails before
// any scene is read.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "engine/sim/solver_kind.h"

namespace evacsim::app {

// Adds --solver to `command`; *kind is set only when the flag is given.
inline CLI::Option* AddSolverOption(CLI::App* command, std::optional<engine::SolverKind>* kind,
                                    const std::string& help) {
  const CLI::Validator known(
      [](std::string& text) {
        engine::SolverKind parsed;
        return engine::ParseSolverKind(text, &parsed)
                   ? std::string()
                   : "must be ipopt or structured (got '" + text + "')";
      },
      "ipopt|structured");
  return command
      ->add_option_function<std::string>(
          "--solver",
          [kind](const std::string& text) {
            engine::SolverKind parsed;
            if (engine::ParseSolverKind(text, &parsed)) *kind = parsed;
          },
          help)
      ->check(known);
}

}  // namespace evacsim::app
