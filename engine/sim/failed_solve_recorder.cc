#include "engine/sim/failed_solve_recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <mutex>
#include <sstream>
#include <utility>

#include "guidance/nmpc/solve_case.h"

namespace evacsim::engine {
namespace {

std::mutex file_mutex;  // one file for every trial of the process

// The line in one write(2) to a file opened O_APPEND: the sweep's worker
// processes append to the same file, and a line (tens of kilobytes) written
// through a stream buffer goes out in pieces that interleave with theirs.
void AppendLine(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;  // a diagnostic aid: the solve goes on unrecorded
  [[maybe_unused]] const ssize_t written = ::write(fd, line.data(), line.size());
  ::close(fd);
}

class FailedSolveRecorder : public guidance::NmpcSolver {
 public:
  FailedSolveRecorder(std::unique_ptr<guidance::NmpcSolver> inner, std::string path)
      : inner_(std::move(inner)), path_(std::move(path)) {}
  const char* name() const override { return inner_->name(); }

  void Solve(const guidance::NmpcProblem& problem, const guidance::Iterate& start,
             guidance::SolveResult* result) override {
    inner_->Solve(problem, start, result);
    if (guidance::IsUsable(result->status)) return;
    std::ostringstream line;
    guidance::WriteSolveCase(
        line,
        std::string(guidance::ToString(result->status)) + "/" + std::to_string(result->iterations),
        problem, start);
    const std::lock_guard<std::mutex> lock(file_mutex);
    AppendLine(path_, line.str());
  }

 private:
  std::unique_ptr<guidance::NmpcSolver> inner_;
  std::string path_;
};

}  // namespace

std::unique_ptr<guidance::NmpcSolver> RecordFailedSolves(
    std::unique_ptr<guidance::NmpcSolver> inner, std::string path) {
  return std::make_unique<FailedSolveRecorder>(std::move(inner), std::move(path));
}

}  // namespace evacsim::engine
