#include "engine/common/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace evacsim::engine {

namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what, int error) {
  throw FileError(path.string() + ": cannot read " + what + ": " + std::strerror(error));
}

[[noreturn]] void Refuse(int fd, const std::filesystem::path& path, const std::string& what,
                         const std::string& problem) {
  ::close(fd);
  throw FileError(path.string() + ": cannot read " + what + ": " + problem);
}

std::string TooLarge(long long bytes) {
  return "it has " + std::to_string(bytes) + " bytes or more, over the limit of " +
         std::to_string(kMaxInputFileBytes) + " (kMaxInputFileBytes)";
}

}  // namespace

std::string ReadFile(const std::filesystem::path& path, const std::string& what) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) Fail(path, what, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    Fail(path, what, error);
  }
  if (S_ISDIR(st.st_mode)) Refuse(fd, path, what, std::strerror(EISDIR));
  if (!S_ISREG(st.st_mode)) Refuse(fd, path, what, "not a regular file");
  if (st.st_size > kMaxInputFileBytes) Refuse(fd, path, what, TooLarge(st.st_size));
  std::string data;
  data.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      Fail(path, what, error);
    }
    data.append(buf, static_cast<size_t>(n));
    if (static_cast<long long>(data.size()) > kMaxInputFileBytes) {  // it grew while read
      Refuse(fd, path, what, TooLarge(static_cast<long long>(data.size())));
    }
  }
  ::close(fd);
  return data;
}

}  // namespace evacsim::engine
