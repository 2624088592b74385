// Output files that are either complete or absent: a run that fails or is
// killed half-way never leaves a truncated trajectory.csv or summary.json.
#pragma once

#include <filesystem>
#include <string_view>

namespace evacsim::engine {

// Writes `contents` to a temporary file in the directory of `path`, flushes it
// to disk, then renames it over `path` (atomic on POSIX within one file
// system). On failure throws std::runtime_error with a one-line message that
// names the path and the errno text, and removes the temporary file.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Creates `dir` (and its parents) if needed and checks that a file can be
// created in it, by creating and removing one. Throws std::runtime_error with a
// one-line message naming the folder otherwise. Call it before a long run so
// that the run does not fail at the end.
void EnsureWritableDirectory(const std::filesystem::path& dir);

}  // namespace evacsim::engine
