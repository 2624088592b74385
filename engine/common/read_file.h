// Reading a whole input file, with the one-line error every reader reports.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

// "FILE: cannot read WHAT: reason".
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file. `what` names it in the error, e.g. "scene" or "image".
// Throws FileError when it cannot be opened or read (a directory included).
std::string ReadFile(const std::filesystem::path& path, const std::string& what);

}  // namespace evacsim::engine
