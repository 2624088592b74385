#include "engine/sim/failed_solve_recorder.h"

#include <fstream>
#include <mutex>
#include <sstream>
#include <utility>

#include "guidance/nmpc/solve_case.h"

namespace evacsim::engine {
namespace {

std::mutex file_mutex;  // one file for every trial of the process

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
    std::ofstream(path_, std::ios::app) << line.str();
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
