#pragma once
// Internal: the swept-sphere-volume tree of §4.4 over the convex-hull vertices, answering
// "which vertex is farthest from this line?" — η of Eq. 3, the quantity that DISP needs
// (DISP² = 4 sin²(θ/2) η² + d², maximised at the vertex farthest from the screw axis).
//
// An 8-ary tree of point-swept spheres (centre c, radius ρ). For the line through a along
// the unit vector ω, with a chosen ⊥ ω, write the squared distance of y as
//     dist²(y) = ‖a‖² + D(y),   D(y) = ‖y‖² − (ω·y)² − 2 a·y,
// which stays accurate when the line is far away (small rotations put the screw axis far
// from the model): D is of the order ‖a‖·size, not ‖a‖². A sphere cannot beat the best
// distance r found so far iff dist(c) + ρ ≤ r, i.e.
//     D(c) ≤ D_best − 2ρ r + ρ²,
// a test with no square root. A query first evaluates a few seed vertices (the model's
// extreme vertices along 13 axis pairs, a k-DOP) to start from a near-optimal r, then sweeps
// the tree level by level keeping, without branches, only the children that pass, and
// scans the surviving leaves. Every node's children are all inner nodes or all leaves, so
// the sweep knows per node where the survivors go.
//
// The search runs in single precision, twice as many values per instruction, with every
// test widened by a bound E on the float error of D (see errorBound in the .cpp): it keeps
// every leaf that could hold the maximum, and the points whose float D is within 2E of the
// best are then evaluated again in double precision, which decides. The answer is the
// exact double-precision maximum; lines so far away that float could lose it (‖a‖ beyond
// 10^6 model sizes) take a plain double-precision scan instead.

#include <cstdint>
#include <vector>

#include <cdist/pose.hpp>

#include "candidate.hpp"
#include "float_leaves.hpp"

namespace cdist::detail {

class SsvTree {
 public:
  SsvTree() = default;
  /// Builds the tree over the points (fewer than 2^31).
  explicit SsvTree(const std::vector<Vec3>& points);

  /// The point farthest from the line through `a` along the unit vector `w`: returns its
  /// squared distance (evaluated directly, not from D) and its index into the constructor's
  /// points. Exact: the same maximum as a scan over all points (up to rounding).
  Candidate farthestFromLine(const Vec3& a, const Vec3& w) const;

  /// The point farthest from `p`.
  Candidate farthestFromPoint(const Vec3& p) const;

  std::size_t nodeCount() const { return nodes_.size(); }

 private:
  static constexpr int kFanout = 8;    // children per node, one 8-float vector
  static constexpr int kLeafSize = FloatLeaf::kSize;  // points per leaf (padded with copies)
  static constexpr std::size_t kStackSlots = 2048;  // work-list entries a query keeps on its stack (8 KB)
  static constexpr std::size_t kScanAtMost = 32;    // point sets up to this size are scanned in double

  struct alignas(32) Node {
    float cx[kFanout], cy[kFanout], cz[kFanout], cc[kFanout], r[kFanout];  // children's spheres; cc = ‖c‖²
    std::int32_t child[kFanout];  // node index, or leaf index if leaf_children
    std::int32_t leaf_children;              // 1: the children are leaves
  };

  std::int32_t build(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end,
                     const std::vector<Vec3>& pts);
  std::int32_t makeLeaf(const std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end,
                        const std::vector<Vec3>& pts);
  void addSeeds(const std::vector<Vec3>& scaled);
  Candidate search(const Vec3& a, const Vec3& w, bool is_line) const;
  Candidate scanAll(const Vec3& a, const Vec3& w) const;
  Candidate sweep(const Vec3& a, const Vec3& w, const Vec3& as, std::int32_t* frontier,
                  std::int32_t* next, std::int32_t* leaves) const;
  double exactDistanceSq(std::uint32_t index, const Vec3& a, const Vec3& w) const {
    const Vec3 r = points_[index] - a;
    return (r - w * w.dot(r)).squaredNorm();
  }

  std::vector<Node> nodes_;
  std::vector<FloatLeaf> leaf_points_;    // float copies of the scaled points, kLeafSize per leaf
  std::vector<std::uint32_t> original_;   // leaf slot → constructor index
  std::vector<FloatLeaf> seeds_;          // float copies of the seed points
  std::vector<std::uint32_t> seed_ids_;   // seed → constructor index
  std::vector<Vec3> points_;              // constructor points (the double-precision values)
  std::int32_t root_ = -1;                // < 0: the root itself is the leaf ~root_
  double inv_scale_ = 1;                  // 2^-k ≤ 1 / largest ‖point‖: the float data are points · inv_scale_
};

}  // namespace cdist::detail
