// The structured solver allocates nothing once sized: every heap allocation of the process is
// counted (glibc's malloc family replaced for this test binary alone) while solve_into runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <vector>

#include "mpc_fixtures.hpp"
#include "zimp/controller/structured_solver.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// operator new, Eigen's aligned_malloc and std::string all end here.
extern "C" void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 : 0;  // ENOMEM
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
extern "C" void free(void* p) { __libc_free(p); }

namespace zimp::controller {
namespace {

long allocations_during(const std::function<void()>& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}

TEST(StructuredSolverMemory, TheCounterSeesAnAllocation) {
  // The test can fail: a vector's growth inside the counted section is seen.
  EXPECT_GT(allocations_during([] { std::vector<double> v(1000, 1.0); }), 0);
}

TEST(StructuredSolverMemory, NoHeapAllocationInsideASolveOnceSized) {
  const StructuredMpcSolver solver;
  solver.reserve(test::reference_mpc_params().horizon);
  // Three problems of the same dimensions with other contacts, rows and references.
  const MpcProblem first = mpc_fixtures::standing_srbd({true, true, true, true}, Vec3::Zero());
  const MpcProblem second = mpc_fixtures::standing_srbd({false, true, true, true}, Vec3(0, 3.0, 0));
  MpcProblem third = mpc_fixtures::standing_srbd({true, false, false, true}, Vec3(0.05, 0, 0));
  for (MpcStage& s : third.stages) {  // and an output cost (the end-effector term's form)
    s.y_map = Eigen::MatrixXd::Zero(1, third.nx());
    s.y_map(0, 2) = 1.0;
    s.y_map(0, 4) = -0.55;
    s.y_ref = Eigen::VectorXd::Constant(1, 0.3);
    s.y_weight = Eigen::VectorXd::Constant(1, 100.0);
  }
  SolveResult out;
  solver.solve_into(first, {}, out);  // sizes the result
  ASSERT_EQ(out.status, SolveStatus::Ok) << out.message;
  const WarmStart warm = shift_solution(out.solution, 0.02, test::reference_mpc_params().dt);
  long counted = 0;
  for (const MpcProblem* p : std::initializer_list<const MpcProblem*>{&first, &second, &third}) {
    counted += allocations_during([&] { solver.solve_into(*p, warm, out); });
    EXPECT_EQ(out.status, SolveStatus::Ok) << out.message;
  }
  EXPECT_EQ(counted, 0);
}

}  // namespace
}  // namespace zimp::controller
