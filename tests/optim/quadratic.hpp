// A two-dimensional quadratic with a known gradient, shared by the SPSA test files.
#pragma once

#include "leeway/core/scalar.hpp"

namespace leeway::test {

// f(x) = x0^2 + 3 x1^2 + x0, gradient (2 x0 + 1, 6 x1).
template <class S>
S quad2(const Vector<S, 2>& x) {
  return x(0) * x(0) + S(3) * x(1) * x(1) + x(0);
}

}  // namespace leeway::test
