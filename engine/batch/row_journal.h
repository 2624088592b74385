// results.partial.csv: the rows of a sweep's finished trials, appended one
// line at a time as they finish, so that a sweep that is stopped part-way
// can be resumed (evacsim trials --resume) without running them again.
#pragma once

#include <filesystem>
#include <vector>

#include "engine/batch/sweep.h"

namespace evacsim::engine {

class RowJournal {
 public:
  // Appends to `file` (keep; after its last whole line, so that a line torn
  // by a kill is dropped) or starts it anew, on the first row: a sweep that
  // fails before any trial has finished leaves no journal.
  RowJournal(const std::filesystem::path& file, bool keep);
  ~RowJournal();
  RowJournal(const RowJournal&) = delete;
  RowJournal& operator=(const RowJournal&) = delete;

  // The row as one line, in one write, flushed to disk. Throws
  // std::runtime_error naming the file.
  void Append(const TrialRow& row);

 private:
  void Open();

  std::filesystem::path file_;
  bool keep_;
  int fd_ = -1;
};

// The rows of a journal; a last line cut off by a kill (no newline) is left
// out. Throws std::runtime_error naming the file on any other bad line.
std::vector<TrialRow> ReadRowJournal(const std::filesystem::path& file);

}  // namespace evacsim::engine
