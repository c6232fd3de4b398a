#pragma once
// Internal: the plain-loop DISP methods — every point evaluated, four at a time — used by
// `brute` (every model vertex), `hull` (every hull vertex), `axis`, and as the fallback of
// the others for motions without a usable screw axis.

#include <vector>

#include <cdist/pose.hpp>

#include "candidate.hpp"

namespace cdist::detail {

/// Points as three coordinate arrays, padded to a multiple of four with copies of the last
/// point (a copy never changes a maximum).
class PointArrays {
 public:
  explicit PointArrays(const std::vector<Vec3>& points = {});
  std::size_t size() const { return count_; }  ///< the points given, without the padding
  Vec3 point(std::size_t i) const { return Vec3(x_[i], y_[i], z_[i]); }  ///< point i (< size())

  /// max ‖M p + b‖² over the points and where it is reached (ARCHITECTURE fact 3:
  /// with M = R1 − R0 and b = t1 − t0, the squared displacement of p).
  Candidate maxDisplacementSq(const Mat3& M, const Vec3& b) const;

  /// max squared distance of the points to the line through a along the unit vector w (Eq. 3).
  Candidate maxDistanceToLineSq(const Vec3& a, const Vec3& w) const;

 private:
  std::vector<double> x_, y_, z_;
  std::size_t count_ = 0;
};

}  // namespace cdist::detail
