#include "engine/batch/row_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "engine/batch/results_csv.h"
#include "engine/common/read_file.h"

namespace evacsim::engine {

namespace {

std::string Header() {
  return ResultsCsv({});
}  // with its newline

void WriteAll(int fd, const std::string& text, const std::filesystem::path& file) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
    done += size_t(n);
  }
  if (::fsync(fd) != 0) {
    throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
  }
}

}  // namespace

RowJournal::RowJournal(const std::filesystem::path& file, bool keep) : file_(file), keep_(keep) {}

// How much of a journal to keep when appending to it: up to its last whole
// line, and nothing unless its header is whole.
static size_t WholeLines(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return 0;
  const std::string text = ReadFile(file, "journal");
  const size_t end = text.rfind('\n');
  if (end == std::string::npos || text.compare(0, Header().size(), Header()) != 0) return 0;
  return end + 1;
}

void RowJournal::Open() {
  const size_t keep = keep_ ? WholeLines(file_) : 0;
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0 || ::ftruncate(fd_, off_t(keep)) != 0) {
    throw std::runtime_error(file_.string() + ": cannot open: " + std::strerror(errno));
  }
  if (keep == 0) WriteAll(fd_, Header(), file_);
}

RowJournal::~RowJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RowJournal::Append(const TrialRow& row) {
  if (fd_ < 0) Open();
  WriteAll(fd_, ResultsCsvLine(row) + "\n", file_);
}

std::vector<TrialRow> ReadRowJournal(const std::filesystem::path& file) {
  std::string text = ReadFile(file, "journal");
  const size_t end = text.rfind('\n');
  text.resize(end == std::string::npos ? 0 : end + 1);  // a torn last line left out
  if (text.empty()) return {};
  return ParseResultsCsv(text, file.string());
}

}  // namespace evacsim::engine
