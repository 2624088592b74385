// The one error a mesh file gets: "FILE: problem", one line.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void ThrowMeshError(const std::filesystem::path& file,
                                        const std::string& problem) {
  throw MeshError(file.string() + ": " + problem);
}

}  // namespace evacsim::engine
