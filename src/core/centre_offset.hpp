#pragma once
// Internal: how far the model's centre moves between two placements, b = q1(c) − q0(c) =
// (t1 − t0) + (R1 − R0) c, accurate to about one rounding of b itself.
//
// For a model far from the origin (c large in its own frame, or placements with large
// translations) the two terms are large and cancel; in plain double b carried an absolute
// error of about 1e-16 (|t0| + |t1| + 2|c|), up to 1e-10 for a unit model 1e6 away — above
// the 1e-12 × size that every DISP method promises. Those placements take the compensated
// sum (every product and difference split into its rounded value and its exact error, the
// errors summed apart); near the origin the plain sum is within the promise and costs less.
#include <cmath>

#include <cdist/pose.hpp>

#include "two_sum.hpp"

namespace cdist::detail {

/// b = (t1 − t0) + dR·c, with dR = R1 − R0 as computed by the caller (its entries' rounding
/// errors are recomputed here), for a model of the given size (its bounding box's largest side).
inline Vec3 centreOffset(const Pose& q0, const Pose& q1, const Mat3& dR, const Vec3& c, double size) {
  const Vec3 plain = q1.translation() - q0.translation() + dR * c;
  // The plain sum's error bound, 1e-16 × this, stays below 1e-14 × size: use it. (So does an
  // overflow, which the caller reports.)
  const double scale = q0.translation().cwiseAbs().sum() + q1.translation().cwiseAbs().sum() + 2 * c.cwiseAbs().sum();
  if (!(scale > 100.0 * size) || !plain.allFinite() || !std::isfinite(scale)) return plain;
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    double sum, err;
    twoSum(q1.translation()[i], -q0.translation()[i], sum, err);
    for (int j = 0; j < 3; ++j) {
      double m, m_err, s, s_err;
      twoSum(q1.linear()(i, j), -q0.linear()(i, j), m, m_err);  // m = dR(i, j)
      const double p = m * c[j];
      const double p_err = std::fma(m, c[j], -p);  // exact: m·c_j = p + p_err
      twoSum(sum, p, s, s_err);
      sum = s;
      err += s_err + p_err + m_err * c[j];
    }
    b[i] = sum + err;
  }
  return b;
}

}  // namespace cdist::detail
