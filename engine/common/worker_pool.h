// Runs independent tasks in forked worker processes. For solvers that are
// not thread-safe (Debian's sequential MUMPS): each worker is a copy of the
// caller, so the tasks see every object the caller built, read-only.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace evacsim::engine {

class WorkerPool {
 public:
  // task(i) for every i in [0, count), each in one of `workers` processes,
  // which claim the next i as they get free. A task returns one line of text
  // (no newline in it). Call from a single-threaded process.
  WorkerPool(int workers, std::size_t count, const std::function<std::string(std::size_t)>& task);
  ~WorkerPool();  // kills and reaps any worker still running
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // The next finished task's line, in the order they finish; false once all
  // are done. Throws std::runtime_error with the task's message if a task
  // threw, or when a worker died.
  bool Next(std::string* line);

 private:
  struct Worker {
    int pid = -1;
    int fd = -1;  // the read end of its pipe
    std::string buffer;
    std::string death;  // why it ended badly, if it did
  };
  void Reap(Worker& w);  // closes the pipe and waits for the process

  std::vector<Worker> workers_;
  void* counter_ = nullptr;  // a std::atomic<size_t> in shared memory
};

}  // namespace evacsim::engine
