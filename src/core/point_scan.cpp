#include "point_scan.hpp"

#include "simd_lanes.hpp"

namespace cdist::detail {

PointArrays::PointArrays(const std::vector<Vec3>& points) : count_(points.size()) {
  const std::size_t padded = (points.size() + 3) / 4 * 4;
  x_.resize(padded), y_.resize(padded), z_.resize(padded);
  for (std::size_t i = 0; i < padded; ++i) {
    const Vec3& p = points[std::min(i, points.size() - 1)];
    x_[i] = p.x(), y_[i] = p.y(), z_[i] = p.z();
  }
}

namespace {

// The best of four lanes (the first lane on ties, as a sequential scan would keep).
Candidate reduceLanes(const Double4& value, const Double4& slot) {
  Candidate c;
  for (int k = 0; k < 4; ++k)
    if (value[k] > c.value || (value[k] == c.value && slot[k] < c.index)) {
      c.value = value[k], c.index = static_cast<std::uint32_t>(slot[k]);
    }
  return c;
}

}  // namespace

// Both scans keep a best value and its index per lane, without branches, and reduce the
// four lanes at the end: the loop then runs at the speed of its arithmetic.
CDIST_SIMD_CLONES Candidate PointArrays::maxDisplacementSq(const Mat3& M, const Vec3& b) const {
  const double m00 = M(0, 0), m01 = M(0, 1), m02 = M(0, 2), m10 = M(1, 0), m11 = M(1, 1), m12 = M(1, 2),
               m20 = M(2, 0), m21 = M(2, 1), m22 = M(2, 2);
  Double4 best = Double4{} - 1.0, best_slot = Double4{};
  const Double4 lane = {0, 1, 2, 3};
  for (std::size_t i = 0; i < x_.size(); i += 4) {
    const Double4 x = CDIST_CONST_LANES_AT(Double4, &x_[i]), y = CDIST_CONST_LANES_AT(Double4, &y_[i]),
                  z = CDIST_CONST_LANES_AT(Double4, &z_[i]);
    const Double4 u = m00 * x + m01 * y + m02 * z + b[0];
    const Double4 v = m10 * x + m11 * y + m12 * z + b[1];
    const Double4 w = m20 * x + m21 * y + m22 * z + b[2];
    const Double4 d = u * u + v * v + w * w;
    const Mask4d better = d > best;
    best = better ? d : best;
    best_slot = better ? double(i) + lane : best_slot;
  }
  return reduceLanes(best, best_slot);
}

CDIST_SIMD_CLONES Candidate PointArrays::maxDistanceToLineSq(const Vec3& a, const Vec3& w) const {
  Double4 best = Double4{} - 1.0, best_slot = Double4{};
  const Double4 lane = {0, 1, 2, 3};
  for (std::size_t i = 0; i < x_.size(); i += 4) {
    const Double4 rx = CDIST_CONST_LANES_AT(Double4, &x_[i]) - a[0], ry = CDIST_CONST_LANES_AT(Double4, &y_[i]) - a[1],
                  rz = CDIST_CONST_LANES_AT(Double4, &z_[i]) - a[2];
    const Double4 along = rx * w[0] + ry * w[1] + rz * w[2];
    const Double4 d = rx * rx + ry * ry + rz * rz - along * along;
    const Mask4d better = d > best;
    best = better ? d : best;
    best_slot = better ? double(i) + lane : best_slot;
  }
  return reduceLanes(best, best_slot);
}

}  // namespace cdist::detail
