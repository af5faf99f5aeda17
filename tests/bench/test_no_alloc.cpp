// No heap allocation on the right-hand-side path.
//
// This target compiles its own static copy of core/src/*.cpp with EIGEN_RUNTIME_NO_MALLOC (and a
// recording eigen_assert, see no_alloc_assert.hpp), so Eigen::internal::set_is_malloc_allowed(false)
// catches every Eigen heap allocation inside the core. Global operator new/delete are replaced by
// counting versions, which catch std::vector / std::string / make_shared allocations as well.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include "gait_scenarios.hpp"

// ---- counting global operator new --------------------------------------------------------------
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
int g_eigen_failures = 0;
std::string g_eigen_first;

void* counted_alloc(std::size_t n, std::size_t align = 0) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

namespace gaitid_test {
void eigen_assert_failed(const char* expr, const char* file, int line) {
  if (g_eigen_failures++ == 0) g_eigen_first = std::string(file) + ":" + std::to_string(line) + ": " + expr;
}
}  // namespace gaitid_test

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using namespace gaitid::bench;

/// Everything allocated inside the guard is counted (operator new) or recorded (Eigen).
struct Guard {
  long news0;
  int eig0;
  Guard() : news0(g_news.load()), eig0(g_eigen_failures) {
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  void stop() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long news() const { return g_news.load() - news0; }
  int eigen() const { return g_eigen_failures - eig0; }
};

const core::Model& gait_model() {
  static const core::Model m = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  return m;
}

void check_rhs(bool fourier, bool all_free) {
  const core::Model& model = gait_model();
  const RhsScenario s = double_support(model, fourier, all_free);
  core::OdeSystem sys(model, s.inputs);
  const Eigen::VectorXd y0 = prepare(sys, s);
  Eigen::VectorXd y = y0, ydot(sys.size());
  int bad = 0;
  Guard guard;
  for (int k = 0; k < 1000; ++k) {
    y(0) = y0(0) + 1e-6 * k;  // a new state every call
    bad += sys.rhs(s.t + 1e-4 * k, y, ydot) != 0;
  }
  guard.stop();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(guard.news(), 0) << "operator new called inside rhs";
  EXPECT_EQ(guard.eigen(), 0) << "Eigen assertion inside rhs, first: " << g_eigen_first;
}

TEST(NoAlloc, RhsSourceSplitFourier) { check_rhs(true, false); }
TEST(NoAlloc, RhsConstantDrivers) { check_rhs(false, false); }
TEST(NoAlloc, RhsAllFree) { check_rhs(false, true); }

TEST(NoAlloc, StanceRhs) {  // CubicSpline moment and QuinticHermite pelvis drivers
  const core::Model& model = gait_model();
  const StanceScenario s = stance(model, true);
  core::OdeSystem sys(model, s.inputs);
  Eigen::VectorXd y = sys.initial_state(), ydot(sys.size());
  sys.init_contacts(0.0, y);
  Guard guard;
  for (int k = 0; k < 1000; ++k) sys.rhs(0.0007 * k, y, ydot);
  guard.stop();
  EXPECT_EQ(guard.news(), 0);
  EXPECT_EQ(guard.eigen(), 0) << g_eigen_first;
}

// The detector itself: both kinds of allocation inside the guard must be seen.
TEST(NoAlloc, DetectorCatchesAllocations) {
  Guard guard;
  {
    Eigen::VectorXd v(7);  // Eigen heap allocation (malloc, not operator new)
    v.setOnes();
    std::vector<double> w(5, 1.0);  // operator new
    volatile double sink = v.sum() + w[2];
    (void)sink;
  }
  guard.stop();
  EXPECT_GT(guard.news(), 0);
  EXPECT_GT(guard.eigen(), 0);
}

}  // namespace
