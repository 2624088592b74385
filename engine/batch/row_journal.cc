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

void RowJournal::Open() {
  const bool fresh = !keep_ || !std::filesystem::exists(file_);
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (fresh ? O_TRUNC : 0),
               0644);
  if (fd_ < 0) throw std::runtime_error(file_.string() + ": cannot open: " + std::strerror(errno));
  if (fresh) WriteAll(fd_, Header(), file_);
}

RowJournal::~RowJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RowJournal::Append(const TrialRow& row) {
  if (fd_ < 0) Open();
  const std::string csv = ResultsCsv({row});
  WriteAll(fd_, csv.substr(Header().size()), file_);
}

std::vector<TrialRow> ReadRowJournal(const std::filesystem::path& file) {
  std::string text = ReadFile(file, "journal");
  const size_t end = text.rfind('\n');
  text.resize(end == std::string::npos ? 0 : end + 1);  // a torn last line left out
  if (text.empty()) return {};
  return ParseResultsCsv(text, file.string());
}

}  // namespace evacsim::engine
