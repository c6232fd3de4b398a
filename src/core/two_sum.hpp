#pragma once
// Internal: Knuth's TwoSum, the error-free transformation of a sum: a + b = s + e exactly, s
// the rounded sum (round to nearest; no multiplication, so nothing for a compiler to contract).

namespace cdist::detail {

inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

}  // namespace cdist::detail
