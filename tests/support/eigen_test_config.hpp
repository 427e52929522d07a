// Force-included (-include) into every translation unit of leeway's tests, before any other
// header, so that all of them see the same Eigen configuration:
// - EIGEN_RUNTIME_NO_MALLOC: Eigen checks at run time that it may call malloc;
// - eigen_assert throws leeway::test::EigenAssertion instead of aborting, so that a failed
//   Eigen assertion, including a forbidden heap allocation, fails one test case with a message.
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC 1

namespace leeway::test {
[[noreturn]] void eigen_assertion_failed(const char* expression, const char* file, int line);
}  // namespace leeway::test

#define eigen_assert(x)                                                  \
  do {                                                                   \
    if (!static_cast<bool>(x)) {                                         \
      ::leeway::test::eigen_assertion_failed(#x, __FILE__, __LINE__);    \
    }                                                                    \
  } while (false)
