// What a mesh file must pass before assimp reads it. assimp believes the
// counts a file declares and allocates them up front: a 198-byte PLY that
// declares 2e9 vertices takes all memory. So the counts a PLY, OFF, STL,
// Collada or glTF file declares are checked against the bytes that could
// hold them, and only regular files of bounded size are read at all.
#pragma once

#include <cstdint>
#include <filesystem>

namespace evacsim::engine {

inline constexpr std::uintmax_t kMaxMeshFileBytes = 1ull << 30;  // 1 GiB
inline constexpr std::uint64_t kMaxMeshTriangles = 20'000'000;

// Throws MeshError ("FILE: problem") for a missing file, one that is not a
// regular file (a folder, a FIFO, /dev/zero), one over kMaxMeshFileBytes, and
// declared counts that the file's size cannot hold or over kMaxMeshTriangles.
void CheckMeshFile(const std::filesystem::path& path);

}  // namespace evacsim::engine
