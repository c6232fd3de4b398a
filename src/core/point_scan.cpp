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

// The lanes at p, for a lane type V that is a template parameter (a macro, not a function: a
// function returning a 256-bit vector from the portable build would change the ABI).
#define CDIST_LOAD_LANES(V, p) (*reinterpret_cast<const typename Unaligned<V>::type*>(p))

// The best lane (the first lane on ties, as a sequential scan would keep).
template <class V>
Candidate reduceLanes(const V& value, const V& slot) {
  Candidate c;
  for (int k = 0; k < int(sizeof(V) / sizeof(double)); ++k)
    if (value[k] > c.value || (value[k] == c.value && slot[k] < c.index)) {
      c.value = value[k], c.index = static_cast<std::uint32_t>(slot[k]);
    }
  return c;
}

// Both scans keep a best value and its index per lane, without branches, and reduce the
// lanes at the end: the loop then runs at the speed of its arithmetic. V is Double4 where
// the processor has 256-bit vectors (AVX) and Double2 otherwise: GCC lowers a Double4
// comparison to scalar compares on SSE2, which made that loop three times slower than a plain
// scalar one (measured: 16.5 µs against 5.2 for 2,536 points; Double2 3.7 µs).
template <class V>
[[gnu::always_inline]] inline Candidate displacementScan(const std::vector<double>& xs, const std::vector<double>& ys,
                                                         const std::vector<double>& zs, const Mat3& M, const Vec3& b) {
  constexpr int kLanes = int(sizeof(V) / sizeof(double));
  const double m00 = M(0, 0), m01 = M(0, 1), m02 = M(0, 2), m10 = M(1, 0), m11 = M(1, 1), m12 = M(1, 2),
               m20 = M(2, 0), m21 = M(2, 1), m22 = M(2, 2);
  V best = V{} - 1.0, best_slot = V{}, slot;
  for (int k = 0; k < kLanes; ++k) slot[k] = k;
  for (std::size_t i = 0; i < xs.size(); i += kLanes, slot += double(kLanes)) {
    const V x = CDIST_LOAD_LANES(V, &xs[i]), y = CDIST_LOAD_LANES(V, &ys[i]), z = CDIST_LOAD_LANES(V, &zs[i]);
    const V u = m00 * x + m01 * y + m02 * z + b[0];
    const V v = m10 * x + m11 * y + m12 * z + b[1];
    const V w = m20 * x + m21 * y + m22 * z + b[2];
    const V d = u * u + v * v + w * w;
    const auto better = d > best;
    best = better ? d : best;
    best_slot = better ? slot : best_slot;
  }
  return reduceLanes(best, best_slot);
}

template <class V>
[[gnu::always_inline]] inline Candidate lineDistanceScan(const std::vector<double>& xs, const std::vector<double>& ys,
                                                         const std::vector<double>& zs, const Vec3& a, const Vec3& w) {
  constexpr int kLanes = int(sizeof(V) / sizeof(double));
  V best = V{} - 1.0, best_slot = V{}, slot;
  for (int k = 0; k < kLanes; ++k) slot[k] = k;
  for (std::size_t i = 0; i < xs.size(); i += kLanes, slot += double(kLanes)) {
    const V rx = CDIST_LOAD_LANES(V, &xs[i]) - a[0], ry = CDIST_LOAD_LANES(V, &ys[i]) - a[1],
            rz = CDIST_LOAD_LANES(V, &zs[i]) - a[2];
    const V along = rx * w[0] + ry * w[1] + rz * w[2];
    const V d = rx * rx + ry * ry + rz * rz - along * along;
    const auto better = d > best;
    best = better ? d : best;
    best_slot = better ? slot : best_slot;
  }
  return reduceLanes(best, best_slot);
}

#if defined(__AVX__)
using NativeLanes = Double4;
#else
using NativeLanes = Double2;
#endif

#if CDIST_X86_64_V3_DISPATCH
// The x86-64-v3 versions (AVX2, FMA) of a portable build, chosen at run time.
__attribute__((target("arch=x86-64-v3"))) Candidate displacementScanV3(const std::vector<double>& xs,
                                                                         const std::vector<double>& ys,
                                                                         const std::vector<double>& zs, const Mat3& M,
                                                                         const Vec3& b) {
  return displacementScan<Double4>(xs, ys, zs, M, b);
}
__attribute__((target("arch=x86-64-v3"))) Candidate lineDistanceScanV3(const std::vector<double>& xs,
                                                                         const std::vector<double>& ys,
                                                                         const std::vector<double>& zs, const Vec3& a,
                                                                         const Vec3& w) {
  return lineDistanceScan<Double4>(xs, ys, zs, a, w);
}
#endif

}  // namespace

Candidate PointArrays::maxDisplacementSq(const Mat3& M, const Vec3& b) const {
#if CDIST_X86_64_V3_DISPATCH
  if (hasX86_64_V3()) return displacementScanV3(x_, y_, z_, M, b);
#endif
  return displacementScan<NativeLanes>(x_, y_, z_, M, b);
}

Candidate PointArrays::maxDistanceToLineSq(const Vec3& a, const Vec3& w) const {
#if CDIST_X86_64_V3_DISPATCH
  if (hasX86_64_V3()) return lineDistanceScanV3(x_, y_, z_, a, w);
#endif
  return lineDistanceScan<NativeLanes>(x_, y_, z_, a, w);
}

}  // namespace cdist::detail
