// The --seed flag of run and the benchmarks: an integer from 0 to 2^64 - 1,
// as the scene's sim.seed takes, checked while the command line is parsed
// (CLI11 alone would wrap -1 round to 2^64 - 1).
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>

namespace evacsim::app {

inline CLI::Option* AddSeedOption(CLI::App* command, std::uint64_t* seed, const std::string& help) {
  const CLI::Validator whole(
      [](std::string& text) {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool ok = !text.empty() && text[0] != '-' && text[0] != '+' && ec == std::errc() &&
                        end == text.data() + text.size();
        return ok ? std::string()
                  : "must be an integer from 0 to 18446744073709551615 (got '" +
                        text.substr(0, 30) + "')";
      },
      "SEED");
  return command->add_option("--seed", *seed, help)->check(whole);
}

}  // namespace evacsim::app
