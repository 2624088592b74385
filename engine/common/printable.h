// Text from a file, quoted in a one-line message: unprintable bytes escaped
// and cut short, so that a message never carries a file's binary or its bulk.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace evacsim::engine {

// At most max_chars of `text`, each byte outside printable ASCII (and the
// backslash) as \xNN, "..." after a cut.
std::string Printable(std::string_view text, std::size_t max_chars = 40);

}  // namespace evacsim::engine
