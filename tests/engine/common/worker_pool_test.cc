// WorkerPool: tasks in forked worker processes, their lines back in the
// parent, task errors and crashed workers as exceptions, and no child left
// behind.
#include "engine/common/worker_pool.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace evacsim::engine {
namespace {

using ::testing::HasSubstr;

// Every line the pool gives, until Next() says it is done.
std::vector<std::string> Drain(WorkerPool& pool) {
  std::vector<std::string> lines;
  for (std::string line; pool.Next(&line);) lines.push_back(line);
  return lines;
}

// The message of the std::runtime_error that draining the pool throws.
std::string DrainError(WorkerPool& pool) {
  try {
    Drain(pool);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

// True when this process has no child left, running or unreaped.
bool NoChildLeft() {
  errno = 0;
  const pid_t r = waitpid(-1, nullptr, WNOHANG);
  return r == -1 && errno == ECHILD;
}

// A task whose line depends on i only, with some work in it.
std::string Work(std::size_t i) {
  unsigned long long h = 1469598103934665603ULL;
  for (std::size_t k = 0; k <= i * 1000; ++k) h = (h ^ k) * 1099511628211ULL;
  return std::to_string(i) + " " + std::to_string(h);
}

TEST(WorkerPool, GivesTheSerialResultsWithAnyNumberOfWorkers) {
  constexpr std::size_t kCount = 25;
  std::multiset<std::string> serial;
  for (std::size_t i = 0; i < kCount; ++i) serial.insert(Work(i));
  for (const int workers : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(workers) + " workers");
    std::vector<std::string> lines;
    {
      WorkerPool pool(workers, kCount, Work);
      lines = Drain(pool);
      std::string more = "untouched";
      EXPECT_FALSE(pool.Next(&more));  // and stays done
      EXPECT_EQ(more, "untouched");
    }
    EXPECT_EQ(std::multiset<std::string>(lines.begin(), lines.end()), serial);
    // Each index ran exactly once.
    std::map<std::size_t, int> runs;
    for (const std::string& line : lines) ++runs[std::stoul(line)];
    EXPECT_EQ(runs.size(), kCount);
    for (const auto& [i, n] : runs) EXPECT_EQ(n, 1) << "index " << i;
    EXPECT_TRUE(NoChildLeft());
  }
}

TEST(WorkerPool, RunsTheTasksInOtherProcessesThatShareTheWork) {
  const pid_t parent = getpid();
  const auto task = [](std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return std::to_string(getpid());
  };
  for (const int workers : {1, 2}) {
    WorkerPool pool(workers, 20, task);
    const std::vector<std::string> lines = Drain(pool);
    ASSERT_EQ(lines.size(), 20u);
    const std::set<std::string> pids(lines.begin(), lines.end());
    EXPECT_EQ(pids.count(std::to_string(parent)), 0u);
    // 20 tasks of 20 ms: every worker gets some.
    EXPECT_EQ(pids.size(), std::size_t(workers));
  }
}

TEST(WorkerPool, SideEffectsOfATaskStayInItsWorker) {
  int calls = 0;
  std::vector<std::size_t> seen;
  const int before = 7;  // built before the pool: the workers see it
  {
    WorkerPool pool(2, 6, [&](std::size_t i) {
      ++calls;
      seen.push_back(i);
      return std::to_string(before + int(i));
    });
    const std::vector<std::string> lines = Drain(pool);
    EXPECT_EQ(std::set<std::string>(lines.begin(), lines.end()),
              (std::set<std::string>{"7", "8", "9", "10", "11", "12"}));
  }
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(seen.empty());
}

TEST(WorkerPool, MoreWorkersThanTasksAndNoTasks) {
  {
    WorkerPool pool(3, 2, Work);
    const std::vector<std::string> lines = Drain(pool);
    EXPECT_EQ(std::multiset<std::string>(lines.begin(), lines.end()),
              (std::multiset<std::string>{Work(0), Work(1)}));
  }
  {
    WorkerPool pool(2, 0, Work);
    std::string line;
    EXPECT_FALSE(pool.Next(&line));
  }
  EXPECT_TRUE(NoChildLeft());
}

TEST(WorkerPool, LinesLongerThanAPipeBufferArriveWhole) {
  // 200 kB a line, more than the 64 kB a pipe holds, from two workers at once.
  const auto task = [](std::size_t i) { return std::string(200000, char('a' + i)); };
  WorkerPool pool(2, 4, task);
  const std::vector<std::string> lines = Drain(pool);
  ASSERT_EQ(lines.size(), 4u);
  std::set<std::string> expected;
  for (std::size_t i = 0; i < 4; ++i) expected.insert(task(i));
  EXPECT_EQ(std::set<std::string>(lines.begin(), lines.end()), expected);
}

TEST(WorkerPool, ATaskThatThrowsMakesNextThrowItsMessage) {
  for (const int workers : {1, 2}) {
    {
      WorkerPool pool(workers, 10, [](std::size_t i) -> std::string {
        if (i == 3) throw std::runtime_error("trial 3 went wrong");
        return Work(i);
      });
      EXPECT_EQ(DrainError(pool), "trial 3 went wrong");
    }
    EXPECT_TRUE(NoChildLeft()) << workers << " workers";
  }
  // Whatever was thrown.
  WorkerPool pool(1, 2, [](std::size_t) -> std::string { throw 42; });
  EXPECT_THAT(DrainError(pool), HasSubstr("unknown error"));
}

TEST(WorkerPool, AWorkerThatCrashesMakesNextThrowNamingTheSignal) {
  {
    WorkerPool pool(2, 8, [](std::size_t i) -> std::string {
      if (i == 2) std::abort();
      return Work(i);
    });
    const std::string error = DrainError(pool);
    EXPECT_THAT(error, HasSubstr("signal " + std::to_string(SIGABRT)));
    EXPECT_THAT(error, HasSubstr("Aborted"));
  }
  EXPECT_TRUE(NoChildLeft());
  {
    WorkerPool pool(1, 4, [](std::size_t i) -> std::string {
      if (i == 1) raise(SIGKILL);
      return Work(i);
    });
    const std::string error = DrainError(pool);
    EXPECT_THAT(error, HasSubstr("signal " + std::to_string(SIGKILL)));
    EXPECT_THAT(error, HasSubstr("Killed"));
  }
  EXPECT_TRUE(NoChildLeft());
  {  // a worker that exits by itself with a failure status
    WorkerPool pool(1, 4, [](std::size_t i) -> std::string {
      if (i == 1) _exit(7);
      return Work(i);
    });
    EXPECT_THAT(DrainError(pool), HasSubstr("exit status 7"));
  }
  EXPECT_TRUE(NoChildLeft());
}

TEST(WorkerPool, DestroyingThePoolEarlyKillsAndReapsEveryWorker) {
  const auto start = std::chrono::steady_clock::now();
  {
    WorkerPool pool(3, 30, [](std::size_t i) {
      if (i > 0) std::this_thread::sleep_for(std::chrono::seconds(60));
      return std::string("first");
    });
    std::string line;
    ASSERT_TRUE(pool.Next(&line));
    EXPECT_EQ(line, "first");
  }  // two or three workers are asleep in a task
  EXPECT_TRUE(NoChildLeft());
  // They were killed, not waited for.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  {
    WorkerPool pool(2, 5, Work);  // never read at all
  }
  EXPECT_TRUE(NoChildLeft());
}

}  // namespace
}  // namespace evacsim::engine
