#pragma once
// For the no-allocation tests (adaptarm_add_no_malloc_test in tests/CMakeLists.txt): the library's
// sources are compiled again with Eigen's runtime allocation guard and assertions on, so an Eigen
// heap allocation while a NoEigenMalloc is alive aborts the test with Eigen's assertion.
#include <gtest/gtest.h>

#include <Eigen/Core>

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test needs EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace adaptarm::testing {

/// Forbids Eigen heap allocations for its lifetime.
class NoEigenMalloc {
 public:
  NoEigenMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoEigenMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  NoEigenMalloc(const NoEigenMalloc&) = delete;
  NoEigenMalloc& operator=(const NoEigenMalloc&) = delete;
};

/// The check must be able to fail: an allocation under the guard aborts.
inline void expect_guard_aborts_an_allocation() {
  EXPECT_DEATH(
      {
        const NoEigenMalloc guard;
        Eigen::VectorXd v(100);
        v.setZero();
      },
      "heap allocation is forbidden");
}

}  // namespace adaptarm::testing
