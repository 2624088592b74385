// The hot path does not allocate (DESIGN.md, "Habits"): evaluation of the
// NLP, the warm start, and the guide's own work per period.
//
// This translation unit replaces the global operator new/delete, and on glibc
// also malloc/calloc/realloc (Eigen's dynamic matrices allocate with malloc,
// not new). The replacements count only while a counter is active, so the
// rest of the binary is unaffected.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "guidance/nmpc/guide.h"
#include "guidance/nmpc/nmpc_problem.h"
#include "guidance/nmpc/warm_start.h"
#include "tests/guidance/test_support.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};

void CountNew() {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
}

void* AlignedAlloc(std::size_t n, std::size_t align) {
  void* p = nullptr;
  if (posix_memalign(&p, std::max(align, sizeof(void*)), n ? n : 1) != 0) return nullptr;
  return p;
}

}  // namespace

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) noexcept {
  __libc_free(p);
}
}  // extern "C"
#endif

void* operator new(std::size_t n) {
  CountNew();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  CountNew();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  CountNew();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  CountNew();
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) {
  CountNew();
  if (void* p = AlignedAlloc(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  CountNew();
  if (void* p = AlignedAlloc(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  CountNew();
  return AlignedAlloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  CountNew();
  return AlignedAlloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace evacsim::guidance {
namespace {

// Counts the allocations made between construction and Stop().
class AllocationCounter {
 public:
  AllocationCounter() {
    g_news = 0;
    g_mallocs = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  void Stop() { g_counting = false; }
  long news() const { return g_news; }
  long mallocs() const { return g_mallocs; }
};

#define EXPECT_NO_ALLOCATION(counter, what)                           \
  do {                                                                \
    (counter).Stop();                                                 \
    EXPECT_EQ((counter).news(), 0) << what << ": operator new calls"; \
    EXPECT_EQ((counter).mallocs(), 0) << what << ": malloc calls";    \
  } while (0)

TEST(AllocationTest, TheCounterSeesNewAndEigenAllocations) {
  // The counter itself must be able to fail.
  {
    AllocationCounter c;
    int* volatile p = new int(3);
    c.Stop();
    delete p;
    EXPECT_GE(c.news(), 1);
  }
#if defined(__GLIBC__)
  {
    AllocationCounter c;
    Eigen::VectorXd v(1000);
    v.setZero();
    asm volatile("" : : "g"(v.data()) : "memory");  // keep the allocation
    c.Stop();
    EXPECT_GE(c.mallocs(), 1);
  }
#endif
}

NmpcInput Input() {
  return test_support::GenericInput();
}

TEST(AllocationTest, ProblemEvaluationDoesNotAllocate) {
  NmpcProblem problem{NmpcParams{}};
  const NmpcInput in = Input();
  Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(problem.num_variables(), -1.0, 2.0);
  Eigen::VectorXd grad(problem.num_variables()), g(problem.num_constraints()),
      lambda = Eigen::VectorXd::Constant(problem.num_constraints(), 0.3),
      jac(problem.jacobian_rows().size()), hess(problem.hessian_rows().size()),
      lo(problem.num_variables()), hi(problem.num_variables()), glo(problem.num_constraints()),
      ghi(problem.num_constraints());
  double f = 0.0;
  int s = 0;

  {
    AllocationCounter c;
    problem.SetInput(in, 17);
    EXPECT_NO_ALLOCATION(c, "SetInput");
  }
  {
    AllocationCounter c;
    s = problem.ChooseSwitchStep(in.next, z.data());
    EXPECT_NO_ALLOCATION(c, "ChooseSwitchStep");
  }
  {
    AllocationCounter c;
    problem.VariableBounds(lo.data(), hi.data());
    problem.ConstraintBounds(glo.data(), ghi.data());
    EXPECT_NO_ALLOCATION(c, "bounds");
  }
  {
    AllocationCounter c;
    f = problem.Objective(z.data());
    EXPECT_NO_ALLOCATION(c, "Objective");
  }
  {
    AllocationCounter c;
    problem.ObjectiveGradient(z.data(), grad.data());
    EXPECT_NO_ALLOCATION(c, "ObjectiveGradient");
  }
  {
    AllocationCounter c;
    problem.Constraints(z.data(), g.data());
    EXPECT_NO_ALLOCATION(c, "Constraints");
  }
  {
    AllocationCounter c;
    problem.JacobianValues(z.data(), jac.data());
    EXPECT_NO_ALLOCATION(c, "JacobianValues");
  }
  {
    AllocationCounter c;
    problem.HessianValues(z.data(), 0.7, lambda.data(), hess.data());
    EXPECT_NO_ALLOCATION(c, "HessianValues");
  }
  // The calls did real work.
  EXPECT_TRUE(std::isfinite(f));
  EXPECT_GT(grad.norm(), 0.0);
  EXPECT_GT(g.norm(), 0.0);
  EXPECT_GT(jac.norm(), 0.0);
  EXPECT_GT(hess.norm(), 0.0);
  EXPECT_GE(s, 1);
}

TEST(AllocationTest, WarmStartDoesNotAllocate) {
  NmpcProblem problem{NmpcParams{}};
  problem.SetInput(Input(), 17);
  Iterate from, out;
  from.Resize(problem);
  out.Resize(problem);
  ColdStart(problem, Input().initial, &from);
  from.z.setLinSpaced(from.z.size(), -0.5, 1.0);
  from.lambda.setConstant(0.25);
  from.z_lower.setConstant(0.5);
  from.z_upper.setConstant(0.75);
  from.has_duals = true;
  {
    AllocationCounter c;
    ShiftIterate(problem, from, 0.1, Input().initial, &out);
    EXPECT_NO_ALLOCATION(c, "ShiftIterate");
  }
  EXPECT_TRUE(out.has_duals);
  EXPECT_GT(out.lambda.norm(), 0.0);
  {
    AllocationCounter c;
    ColdStart(problem, Input().initial, &out);
    EXPECT_NO_ALLOCATION(c, "ColdStart");
  }
  SolveResult result;
  result.Resize(problem);
  result.iterate = from;
  {
    AllocationCounter c;
    result.ExtractTrajectory(problem);
    EXPECT_NO_ALLOCATION(c, "ExtractTrajectory");
  }
}

TEST(AllocationTest, CheckInputDoesNotAllocateOnAGoodInput) {
  // nmpc_problem.h: "Allocates only on failure."
  const NmpcInput in = Input();
  bool ok = false;
  {
    AllocationCounter c;
    ok = CheckInput(in).empty();
    EXPECT_NO_ALLOCATION(c, "CheckInput");
  }
  EXPECT_TRUE(ok);
}

// A backend that "solves" by returning its start: no allocation of its own,
// so any allocation is the guide's.
class EchoSolver : public NmpcSolver {
 public:
  const char* name() const override { return "echo"; }
  void Solve(const NmpcProblem& problem, const Iterate& start, SolveResult* result) override {
    result->iterate.z = start.z;
    result->iterate.lambda = start.lambda;
    result->iterate.z_lower = start.z_lower;
    result->iterate.z_upper = start.z_upper;
    result->iterate.has_duals = true;
    result->status = SolveStatus::kSuccess;
    result->iterations = 1;
    result->solve_ms = 0.0;
    result->objective = problem.Objective(start.z.data());
    result->ExtractTrajectory(problem);
  }
};

TEST(AllocationTest, GuideStepDoesNotAllocateInItsOwnCode) {
  // guide.h: Step "does not allocate in this code (the solver backend may)".
  Guide guide(NmpcParams{}, std::make_unique<EchoSolver>());
  const NmpcInput in = Input();
  guide.Step(in, 0.1);  // the first plan
  unicycle::Control u = unicycle::Control::Zero();
  {
    AllocationCounter c;
    for (int i = 0; i < 3; ++i) guide.Step(in, 0.1);
    u = guide.ControlAt(0.05);
    EXPECT_NO_ALLOCATION(c, "Guide::Step");
  }
  EXPECT_EQ(guide.stats().solves, 4);
  EXPECT_TRUE(u.allFinite());
}

}  // namespace
}  // namespace evacsim::guidance
