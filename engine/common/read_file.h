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

// The most bytes any input file may have (a scene, a map and its image, a
// results.csv, a key file, a trajectory log): checked before it is read.
inline constexpr long long kMaxInputFileBytes = 1LL << 30;

// The whole file. `what` names it in the error, e.g. "scene" or "image".
// Throws FileError when it cannot be opened or read, is not a regular file
// (a directory, a FIFO, /dev/zero: refused without blocking or reading), or
// is larger than kMaxInputFileBytes.
std::string ReadFile(const std::filesystem::path& path, const std::string& what);

}  // namespace evacsim::engine
