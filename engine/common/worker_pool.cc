#include "engine/common/worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>

namespace evacsim::engine {

namespace {

using Counter = std::atomic<std::size_t>;
static_assert(Counter::is_always_lock_free, "the shared counter must be lock-free");

void WriteAll(int fd, const std::string& text) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);  // the parent is gone
    done += size_t(n);
  }
}

std::string OneLine(std::string text) {
  for (char& c : text) c = c == '\n' ? ' ' : c;
  return text;
}

}  // namespace

WorkerPool::WorkerPool(int workers, std::size_t count,
                       const std::function<std::string(std::size_t)>& task) {
  if (workers < 1) throw std::invalid_argument("a worker pool needs at least one worker");
  void* shared =
      mmap(nullptr, sizeof(Counter), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error(std::string("mmap: ") + std::strerror(errno));
  counter_ = shared;
  Counter* next = new (shared) Counter(0);
  std::fflush(stdout);  // or the children would flush the parent's buffers again
  std::fflush(stderr);
  for (int k = 0; k < workers; ++k) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = fork();
    if (pid < 0) {
      close(fds[0]);
      close(fds[1]);
      throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      close(fds[0]);
      for (const Worker& w : workers_) close(w.fd);
      for (std::size_t i; (i = (*next)++) < count;) {
        try {
          WriteAll(fds[1], "R " + OneLine(task(i)) + "\n");
        } catch (const std::exception& e) {
          WriteAll(fds[1], "E " + OneLine(e.what()) + "\n");
          _exit(1);
        } catch (...) {
          WriteAll(fds[1], "E unknown error in a worker\n");
          _exit(1);
        }
      }
      _exit(0);  // no destructor of the parent's objects runs twice
    }
    close(fds[1]);
    workers_.push_back({int(pid), fds[0], {}, {}});
  }
}

WorkerPool::~WorkerPool() {
  for (Worker& w : workers_) {
    if (w.fd >= 0) close(w.fd);
    if (w.pid > 0) {
      kill(w.pid, SIGKILL);
      while (waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  }
  if (counter_) munmap(counter_, sizeof(Counter));
}

void WorkerPool::Reap(Worker& w) {
  close(w.fd);
  w.fd = -1;
  int status = 0;
  while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
  }
  w.pid = -1;
  if (WIFSIGNALED(status)) {
    w.death = "a worker process died (signal " + std::to_string(WTERMSIG(status)) + ": " +
              strsignal(WTERMSIG(status)) + ")";
  } else if (WEXITSTATUS(status) != 0) {
    w.death = "a worker process failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  }
}

bool WorkerPool::Next(std::string* line) {
  for (;;) {
    for (Worker& w : workers_) {
      const size_t end = w.buffer.find('\n');
      if (end == std::string::npos) {
        // Its lines are all read: a worker that ended badly without saying
        // why (a crash) fails the pool.
        if (w.fd < 0 && !w.death.empty()) throw std::runtime_error(w.death);
        continue;
      }
      const std::string message = w.buffer.substr(0, end);
      w.buffer.erase(0, end + 1);
      if (message.rfind("E ", 0) == 0) throw std::runtime_error(message.substr(2));
      *line = message.substr(2);
      return true;
    }
    std::vector<pollfd> fds;
    for (const Worker& w : workers_) {
      if (w.fd >= 0) fds.push_back({w.fd, POLLIN, 0});
    }
    if (fds.empty()) return false;
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (Worker& w : workers_) {
      if (w.fd < 0) continue;
      const auto it =
          std::find_if(fds.begin(), fds.end(), [&](const pollfd& p) { return p.fd == w.fd; });
      if (it == fds.end() || it->revents == 0) continue;
      char chunk[4096];
      const ssize_t n = read(w.fd, chunk, sizeof chunk);
      if (n > 0) {
        w.buffer.append(chunk, size_t(n));
      } else if (n == 0 || errno != EINTR) {
        Reap(w);
      }
    }
  }
}

}  // namespace evacsim::engine
