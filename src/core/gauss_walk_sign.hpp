#pragma once
// Internal: the exact, symbolically perturbed sign of a dot product n·w, used by the Gauss-map
// walk to decide which hull facets face the direction w.
//
// Exact: the sign is that of the dot product of the two double vectors as real numbers, not
// of its rounded value. A floating-point filter decides almost every call; the rare product
// within rounding of zero is evaluated exactly (error-free products with fma, then an exact
// sum as a Shewchuk expansion).
//
// Perturbed: an exact zero is resolved as if w were w + ε e_x + ε² e_y + ε³ e_z for an
// infinitesimal ε > 0 (simulation of simplicity), i.e. by the sign of n_x, then n_y, then n_z.
// That is the sign of n·w' for one fixed direction w' arbitrarily close to w, the same for
// every facet, so the facets called "front" are exactly those of a genuine direction and
// never an inconsistent mixture. A non-zero n never gets the sign 0.

#include <cmath>

#include <cdist/pose.hpp>

#include "two_sum.hpp"

namespace cdist::detail {

namespace sign_details {

// Exact sign of n·w (−1, 0, +1). Both vectors are scaled by 2^500 first (exact), so that the
// error term of each product is representable unless the product is below 2^-2074.
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("fp-contract=off")))
#endif
inline int exactDotSign(const Vec3& n, const Vec3& w) {
  constexpr double kScale = 0x1p500;
  double terms[6];
  for (int i = 0; i < 3; ++i) {
    const double x = n[i] * kScale, y = w[i] * kScale;
    const double p = x * y;
    terms[2 * i] = p;
    terms[2 * i + 1] = std::fma(x, y, -p);  // x·y − p, exact
  }
  // Grow-Expansion: h[0..m) is a non-overlapping expansion of the terms seen so far, in
  // increasing magnitude (zeros allowed); its sign is that of its largest non-zero component.
  double h[6];
  int m = 0;
  for (double q : terms) {
    for (int i = 0; i < m; ++i) {
      double s, e;
      twoSum(q, h[i], s, e);
      h[i] = e;
      q = s;
    }
    h[m++] = q;
  }
  for (int i = m - 1; i >= 0; --i)
    if (h[i] != 0.0) return h[i] > 0.0 ? 1 : -1;
  return 0;
}

}  // namespace sign_details

/// True if n·w > 0 after the symbolic perturbation described above. `tolerance` must bound
/// the rounding error of the plain dot product: use dotTolerance.
inline bool facesDirection(const Vec3& n, const Vec3& w, double tolerance) {
  const double d = n.x() * w.x() + n.y() * w.y() + n.z() * w.z();
  if (d > tolerance) return true;
  if (d < -tolerance) return false;
  const int s = sign_details::exactDotSign(n, w);
  if (s != 0) return s > 0;
  if (n.x() != 0.0) return n.x() > 0.0;
  if (n.y() != 0.0) return n.y() > 0.0;
  return n.z() > 0.0;
}

/// A bound on the rounding error of n·w (fused or not) for every n with Σ|n_i| ≤ n_l1_max:
/// three products and two sums err ≤ 3u·Σ|n_i w_i| ≤ 3.4e-16·Σ|n_i|·max|w_i|, times 3 for safety.
inline double dotTolerance(const Vec3& w, double n_l1_max) { return 1e-15 * n_l1_max * w.cwiseAbs().maxCoeff(); }

}  // namespace cdist::detail
