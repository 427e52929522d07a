// "No allocation" proof for tests: for the duration of a scope, counts every global
// operator new / delete (replaced in no_alloc.cpp; malloc itself is left alone so that
// AddressSanitizer keeps working) and arms Eigen's runtime no-malloc check (Eigen calls
// malloc directly). Use REQUIRE_NO_ALLOCATION({ ... }) around every update path.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace leeway::test {

/// Thrown by eigen_assert in test builds (see eigen_test_config.hpp).
class EigenAssertion : public std::logic_error {
 public:
  using std::logic_error::logic_error;
  /// True when the assertion is Eigen's "heap allocation is forbidden" check.
  bool is_malloc_check() const;
};

/// What happened inside a guarded scope.
struct AllocationReport {
  std::size_t news = 0;         ///< calls of any global operator new
  std::size_t deletes = 0;      ///< calls of any global operator delete
  bool eigen_malloc = false;    ///< Eigen tried to call malloc (the scope was cut short there)
  std::size_t total() const { return news + deletes + (eigen_malloc ? 1u : 0u); }
  std::string describe() const;
};

/// RAII: counts operator new/delete on this thread and forbids Eigen's malloc while alive.
class AllocationGuard {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  AllocationReport report() const;

 private:
  std::size_t news_at_start_;
  std::size_t deletes_at_start_;
  bool eigen_was_allowed_;
};

/// Runs f under an AllocationGuard and returns what it allocated.
template <class F>
AllocationReport count_allocations(F&& f) {
  AllocationReport r;
  {
    AllocationGuard guard;
    try {
      f();
    } catch (const EigenAssertion& e) {
      if (!e.is_malloc_check()) throw;
      r = guard.report();
      r.eigen_malloc = true;
      return r;
    }
    r = guard.report();
  }
  return r;
}

}  // namespace leeway::test

/// Fails the current Catch2 test when the statements allocate.
#define REQUIRE_NO_ALLOCATION(...)                                                        \
  do {                                                                                    \
    const ::leeway::test::AllocationReport leeway_alloc_report_ =                         \
        ::leeway::test::count_allocations([&]() { __VA_ARGS__; });                        \
    INFO(leeway_alloc_report_.describe());                                                \
    REQUIRE(leeway_alloc_report_.total() == 0u);                                          \
  } while (false)
