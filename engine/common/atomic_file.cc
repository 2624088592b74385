#include "engine/common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace evacsim::engine {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& what, const fs::path& path, int error) {
  throw std::runtime_error(what + " '" + path.string() + "': " + std::strerror(error));
}

// Opens a new file next to `path` that no one else uses (O_EXCL), with mode
// 0666 minus the umask like any other output file. Returns the descriptor and
// sets *temp, or returns -1 with errno set.
int OpenTemporary(const fs::path& path, fs::path* temp) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int attempt = 0; attempt < 100; ++attempt) {
    *temp = dir / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                   std::to_string(counter++));
    const int fd = ::open(temp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

bool WriteAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

}  // namespace

void WriteFileAtomically(const fs::path& path, std::string_view contents) {
  if (path.filename().empty()) Fail("cannot write", path, EISDIR);
  fs::path temp;
  const int fd = OpenTemporary(path, &temp);
  if (fd < 0) Fail("cannot write", path, errno);
  const bool ok = WriteAll(fd, contents) && ::fsync(fd) == 0;
  const int write_error = errno;
  const bool closed = ::close(fd) == 0;
  const int close_error = errno;
  if (!ok || !closed || std::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = !ok ? write_error : !closed ? close_error : errno;
    ::unlink(temp.c_str());
    Fail("cannot write", path, error);
  }
}

void EnsureWritableDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder '" + dir.string() + "': " + ec.message());
  }
  if (!fs::is_directory(dir, ec)) Fail("output folder is not a directory", dir, ENOTDIR);
  fs::path probe;
  const int fd = OpenTemporary(dir / "write_probe", &probe);
  if (fd < 0) Fail("output folder is not writable", dir, errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace evacsim::engine
