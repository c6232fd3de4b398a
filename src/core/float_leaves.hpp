#pragma once
// Internal: points in blocks of eight single-precision values, and the exact scan for the
// one farthest from a line over a list of such blocks — the seeds and the last stage of the
// SSV search (ssv_tree.hpp).
//
// The points are stored divided by a power of two 2^k ≥ their largest norm, so that float
// neither overflows nor underflows whatever the model's units and a query scales its line by
// an exact multiplication. For the line through a along the unit ω, with a ⊥ ω (the line's
// point closest to the origin, in those units),
//     dist²(y) = ‖a‖² + D(y),   D(y) = ‖y‖² − (ω·y)² − 2 a·y,
// which stays accurate when the line is far away. Every float value of D is within
//     E = 64 · 2^-24 · (1 + ‖a‖)
// of its exact value: inputs rounded to float (relative 2^-24) and a few float operations on
// terms of size ≤ 1 + 2‖a‖ (the analysis gives about 30 · 2^-24 of that). The scan keeps,
// per lane, the best float D and the runner-up; then the points whose float D is within 2E of
// the best float value — among them the true maximum — are evaluated in double precision,
// which decides. Lines farther than kFarLine model sizes must take a double scan instead.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <cdist/pose.hpp>

#include "candidate.hpp"
#include "simd_lanes.hpp"

namespace cdist::detail {

/// Eight points (padded with copies of the last: a copy never changes a maximum).
struct alignas(32) FloatLeaf {
  static constexpr int kSize = 8;
  float x[kSize], y[kSize], z[kSize], n[kSize];  // n = ‖y‖² of the float point
};

/// ‖a‖ (in scaled units) beyond which a float scan could lose the maximum.
inline constexpr double kFarLine = 1e6;

/// 2^-k with 2^k > the largest norm of the points (1 for none or all at the origin).
template <class Points>
double floatScale(const Points& points) {
  double extent = 0;
  for (const auto& p : points) extent = std::max(extent, p.norm());
  int exponent = 0;
  if (extent > 0) std::frexp(extent, &exponent);  // extent < 2^exponent
  return std::ldexp(1.0, -exponent);
}

/// The leaf of the points ids[0 .. count) (1 ≤ count ≤ 8), scaled by `scale`.
template <class Points, class Id>
FloatLeaf makeFloatLeaf(const Points& points, const Id* ids, std::size_t count, double scale) {
  FloatLeaf l;
  for (int k = 0; k < FloatLeaf::kSize; ++k) {
    const auto& p = points[ids[std::min<std::size_t>(std::size_t(k), count - 1)]];
    l.x[k] = float(p.x() * scale), l.y[k] = float(p.y() * scale), l.z[k] = float(p.z() * scale);
    l.n[k] = float(double(l.x[k]) * l.x[k] + double(l.y[k]) * l.y[k] + double(l.z[k]) * l.z[k]);
  }
  return l;
}

/// A line in the float search's units, broadcast to eight lanes.
struct FloatLine {
  Float8 ax, ay, az, wx, wy, wz;
  double a2;  // ‖a‖², a in scaled units
  double E;   // bound on the float error of D (above)
  /// `as`: the line's point closest to the origin times the points' scale; `w`: unit.
  FloatLine(const Vec3& as, const Vec3& w) : a2(as.squaredNorm()), E(64.0 * 0x1p-24 * (1.0 + std::sqrt(a2))) {
    ax = Float8{} + float(as.x()), ay = Float8{} + float(as.y()), az = Float8{} + float(as.z());
    wx = Float8{} + float(w.x()), wy = Float8{} + float(w.y()), wz = Float8{} + float(w.z());
  }
  /// D of the eight points of a leaf (an output parameter, not a vector return value, which
  /// would change the ABI between the SIMD clones).
  __attribute__((always_inline)) void D(const FloatLeaf& leaf, Float8& d) const {
    const Float8 x = CDIST_CONST_LANES_AT(Float8, leaf.x), y = CDIST_CONST_LANES_AT(Float8, leaf.y),
                 z = CDIST_CONST_LANES_AT(Float8, leaf.z);
    const Float8 along = wx * x + wy * y + wz * z;
    d = CDIST_CONST_LANES_AT(Float8, leaf.n) - along * along - 2.0f * (ax * x + ay * y + az * z);
  }
};

/// The lanes of a four-lane mask as bits.
inline unsigned laneBits(const Mask4f& m) {
#if defined(__SSE__)
  return unsigned(__builtin_ia32_movmskps(reinterpret_cast<Float4>(m)));
#else
  return unsigned(m[0] & 1) | unsigned(m[1] & 2) | unsigned(m[2] & 4) | unsigned(m[3] & 8);
#endif
}

/// The lanes of an eight-lane mask as bits, from its two halves.
inline unsigned laneBits8(const Mask8f& m) {
  const Mask4f lo = {m[0], m[1], m[2], m[3]}, hi = {m[4], m[5], m[6], m[7]};
  return laneBits(lo) | laneBits(hi) << 4;
}

/// The farthest point from `line` over the leaves leafAt(0 .. count), starting from `best`
/// (a point already evaluated in double, or Candidate{}). `consider(l, k)` evaluates lane k
/// of leaf l in double precision and keeps it in `best` if farther. Inline into the caller,
/// so that it is compiled for the caller's SIMD clone.
template <class LeafAt, class Consider>
__attribute__((always_inline)) inline void scanFloatLeaves(std::size_t count, const LeafAt& leafAt, const FloatLine& line,
                                                           const Consider& consider) {
  // Per lane: the best float value, the leaf it came from, and the second best (to know
  // whether the best alone can decide).
  const Float8 lowest = Float8{} - std::numeric_limits<float>::infinity();
  Float8 top = lowest, second = lowest, top_leaf = Float8{}, leaf_number = Float8{};
  for (std::size_t l = 0; l < count; ++l, leaf_number += 1.0f) {
    Float8 d;
    line.D(leafAt(l), d);
    const Mask8f better = d > top;
    second = better ? top : (d > second ? d : second);
    top = better ? d : top;
    top_leaf = better ? leaf_number : top_leaf;  // leaf_number = l in every lane
  }
  float best_float = top[0];
  for (int k = 1; k < FloatLeaf::kSize; ++k) best_float = std::max(best_float, top[k]);

  // The maximum's float value is within 2E of the best float value: decide among those
  // points in double precision. Usually they are lane winners; when a lane's runner-up is
  // also that close (near ties, padding copies), every leaf is looked at again.
  const Float8 cut = (Float8{} + float(double(best_float) - 2.0 * line.E));
  if (laneBits8(second >= cut) == 0) {
    for (unsigned bits = laneBits8(top >= cut); bits != 0; bits &= bits - 1) {
      const auto k = std::size_t(__builtin_ctz(bits));
      consider(std::size_t(top_leaf[k]), k);
    }
  } else {
    for (std::size_t l = 0; l < count; ++l) {
      Float8 d;
      line.D(leafAt(l), d);
      for (unsigned bits = laneBits8(d >= cut); bits != 0; bits &= bits - 1) consider(l, std::size_t(__builtin_ctz(bits)));
    }
  }
}

}  // namespace cdist::detail
