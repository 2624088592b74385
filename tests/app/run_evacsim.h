// Runs the real evacsim binary for the CLI tests and captures what it says.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tests/temp_dir.h"

namespace evacsim::testing {

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A word for the shell, single-quoted.
inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Output {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command line in the source folder (where scenes/ is).
inline Output RunCommand(const std::string& line) {
  const TempDir capture;
  const std::string command = "cd " + Quote(EVACSIM_SOURCE_DIR) + " && " + line + " >" +
                              Quote((capture / "out").string()) + " 2>" +
                              Quote((capture / "err").string());
  const int status = std::system(command.c_str());
  Output o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = ReadText(capture / "out");
  o.err = ReadText(capture / "err");
  return o;
}

// Runs `evacsim ARGS` in the source folder.
inline Output Evacsim(const std::string& args) {
  return RunCommand(Quote(EVACSIM_BINARY) + " " + args);
}

}  // namespace evacsim::testing
