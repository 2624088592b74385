// The one error a mesh file gets: "FILE: problem", one line.
#pragma once

#include <stdexcept>

namespace evacsim::engine {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace evacsim::engine
