#pragma once
// Force-included (-include) into every translation unit of test_no_alloc, core copy included, before
// Eigen: Eigen's assertions (with EIGEN_RUNTIME_NO_MALLOC, "heap allocation is forbidden") are
// recorded instead of aborting, so the test reports them as an ordinary failure.
namespace gaitid_test {
void eigen_assert_failed(const char* expr, const char* file, int line);
}
#define eigen_assert(x) \
  do { if (!(x)) ::gaitid_test::eigen_assert_failed(#x, __FILE__, __LINE__); } while (false)
