#include "ssv_tree.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "lane_compaction.hpp"

namespace cdist::detail {
namespace {

// A small enclosing sphere: the better of the bounding-box centre and Ritter's sphere,
// with the exact radius about the chosen centre (any centre is valid; tighter culls more).
void enclose(const std::vector<Vec3>& pts, const std::uint32_t* ids, std::size_t n, Vec3& centre, double& radius) {
  Vec3 lo = pts[ids[0]], hi = lo;
  for (std::size_t i = 0; i < n; ++i) lo = lo.cwiseMin(pts[ids[i]]), hi = hi.cwiseMax(pts[ids[i]]);
  auto radiusAbout = [&](const Vec3& c) {
    double r = 0;
    for (std::size_t i = 0; i < n; ++i) r = std::max(r, (pts[ids[i]] - c).norm());
    return r;
  };
  auto farthest = [&](const Vec3& p) {
    std::size_t k = 0;
    double d = -1;
    for (std::size_t i = 0; i < n; ++i)
      if ((pts[ids[i]] - p).squaredNorm() > d) d = (pts[ids[i]] - p).squaredNorm(), k = i;
    return pts[ids[k]];
  };
  const Vec3 p = farthest(pts[ids[0]]);
  const Vec3 q = farthest(p);
  Vec3 c = 0.5 * (p + q);
  double r = 0.5 * (p - q).norm();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (pts[ids[i]] - c).norm();
    if (d > r) {
      const double grown = 0.5 * (r + d);
      c += (d - grown) / d * (pts[ids[i]] - c);
      r = grown;
    }
  }
  const Vec3 box_centre = 0.5 * (lo + hi);
  const double r_ritter = radiusAbout(c), r_box = radiusAbout(box_centre);
  centre = r_ritter < r_box ? c : box_centre;
  radius = std::min(r_ritter, r_box);
}

// Reorders ids[begin, end) along its principal axis so that the first `left` come first.
void splitAlongPrincipalAxis(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end, std::size_t left,
                             const std::vector<Vec3>& pts) {
  Vec3 mean = Vec3::Zero();
  for (auto i = begin; i < end; ++i) mean += pts[ids[i]];
  mean /= double(end - begin);
  Mat3 cov = Mat3::Zero();
  for (auto i = begin; i < end; ++i) cov += (pts[ids[i]] - mean) * (pts[ids[i]] - mean).transpose();
  const Vec3 axis = Eigen::SelfAdjointEigenSolver<Mat3>(cov).eigenvectors().col(2);
  std::nth_element(ids.begin() + begin, ids.begin() + begin + left, ids.begin() + end,
                   [&](auto a, auto b) { return pts[a].dot(axis) < pts[b].dot(axis); });
}

// Cuts ids[begin, end) into `groups` compact groups by recursive splits along principal
// axes, every group but the last of exactly `capacity` points, writing the group boundaries
// to bounds[0 ... groups].
void splitIntoGroups(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end, int groups,
                     std::size_t capacity, std::size_t* bounds, const std::vector<Vec3>& pts) {
  bounds[0] = begin, bounds[groups] = end;
  if (groups == 1) return;
  const int left_groups = groups / 2;
  const std::size_t left = capacity * std::size_t(left_groups);
  splitAlongPrincipalAxis(ids, begin, end, left, pts);
  splitIntoGroups(ids, begin, begin + left, left_groups, capacity, bounds, pts);
  splitIntoGroups(ids, begin + left, end, groups - left_groups, capacity, bounds + left_groups, pts);
}

// A float that is not smaller than x.
float roundUp(double x) {
  const float f = static_cast<float>(x);
  return double(f) >= x ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
}

}  // namespace

SsvTree::SsvTree(const std::vector<Vec3>& points) : points_(points) {
  if (points.empty()) return;
  // The float copies are of the points times a power of two (float_leaves.hpp).
  inv_scale_ = floatScale(points);
  std::vector<Vec3> scaled(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) scaled[i] = points[i] * inv_scale_;
  std::vector<std::uint32_t> ids(points.size());
  std::iota(ids.begin(), ids.end(), 0u);
  nodes_.reserve(points.size() / (kFanout * kLeafSize) * 2 + 4);
  root_ = ids.size() <= std::size_t(kLeafSize) ? ~makeLeaf(ids, 0, ids.size(), scaled) : build(ids, 0, ids.size(), scaled);
  addSeeds(scaled);
}

// Seeds: the extreme points along the 13 directions of a 26-DOP (both ways), distinct.
void SsvTree::addSeeds(const std::vector<Vec3>& scaled) {
  std::vector<std::uint32_t> seeds;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Vec3 d(i, j, k);
        std::uint32_t best = 0;
        for (std::uint32_t s = 1; s < scaled.size(); ++s)
          if (d.dot(scaled[s]) > d.dot(scaled[best])) best = s;
        if (std::find(seeds.begin(), seeds.end(), best) == seeds.end()) seeds.push_back(best);
      }
  for (std::size_t s = 0; s < seeds.size(); s += FloatLeaf::kSize)
    seeds_.push_back(makeFloatLeaf(scaled, seeds.data() + s, std::min<std::size_t>(FloatLeaf::kSize, seeds.size() - s), 1.0));
  while (seeds.size() % FloatLeaf::kSize != 0) seeds.push_back(seeds.back());  // the padding copies
  seed_ids_ = std::move(seeds);
}

std::int32_t SsvTree::makeLeaf(const std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end,
                               const std::vector<Vec3>& pts) {
  const auto leaf = static_cast<std::int32_t>(leaf_points_.size());
  leaf_points_.push_back(makeFloatLeaf(pts, ids.data() + begin, end - begin, 1.0));  // pts: already scaled
  for (int k = 0; k < kLeafSize; ++k) original_.push_back(ids[std::min(begin + k, end - 1)]);
  return leaf;
}

std::int32_t SsvTree::build(std::vector<std::uint32_t>& ids, std::size_t begin, std::size_t end,
                            const std::vector<Vec3>& pts) {
  const std::size_t count = end - begin;  // > kLeafSize
  const auto id = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  // The children are leaves (up to kFanout leaves' worth of points) or inner nodes, and
  // every group of points but the last fills its child completely: a subtree of height h
  // holds up to kLeafSize·kFanout^h points, so the leaves are full and the tree is as
  // shallow as possible. Groups come from splits along principal axes: compact, so that
  // dense clusters get small spheres. Unused child slots hold a sphere that never passes.
  Node node{};
  node.leaf_children = count <= std::size_t(kFanout * kLeafSize) ? 1 : 0;
  std::size_t capacity = kLeafSize;  // points per child
  while (count > capacity * kFanout) capacity *= kFanout;
  const int children = int((count + capacity - 1) / capacity);
  std::size_t bounds[kFanout + 1];
  splitIntoGroups(ids, begin, end, children, capacity, bounds, pts);
  for (int k = children; k < kFanout; ++k) {
    node.cx[k] = node.cy[k] = node.cz[k] = node.r[k] = 0;
    node.cc[k] = -std::numeric_limits<float>::infinity();  // D(c) = −∞: never beats anything
    node.child[k] = -1;
  }
  for (int k = 0; k < children; ++k) {
    const std::size_t b = bounds[k], e = bounds[k + 1];
    Vec3 c;
    double r;
    enclose(pts, ids.data() + b, e - b, c, r);
    // The sphere as stored: its centre rounded to float, its radius about that centre
    // rounded up, so that it still holds every point.
    const Vec3 cf(float(c.x()), float(c.y()), float(c.z()));
    double rf = 0;
    for (auto i = b; i < e; ++i) rf = std::max(rf, (pts[ids[i]] - cf).norm());
    node.cx[k] = float(cf.x()), node.cy[k] = float(cf.y()), node.cz[k] = float(cf.z());
    node.cc[k] = float(cf.squaredNorm()), node.r[k] = roundUp(rf);
    node.child[k] = node.leaf_children ? makeLeaf(ids, b, e, pts) : build(ids, b, e, pts);
  }
  nodes_[id] = node;
  return id;
}

Candidate SsvTree::farthestFromLine(const Vec3& a, const Vec3& w) const { return search(a, w, true); }
Candidate SsvTree::farthestFromPoint(const Vec3& p) const { return search(p, Vec3::Zero(), false); }


// The plain double-precision scan, for lines too far away for the float search and for small
// point sets.
Candidate SsvTree::scanAll(const Vec3& a, const Vec3& w) const {
  Candidate best;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d = exactDistanceSq(std::uint32_t(i), a, w);
    if (d > best.value) best.value = d, best.index = std::uint32_t(i);
  }
  return best;
}

// The seeds, the level-by-level sweep and the scan of the surviving leaves, all in float;
// then the double-precision decision among the points that float cannot separate.
CDIST_SIMD_CLONES Candidate SsvTree::sweep(const Vec3& a, const Vec3& w, const Vec3& as, std::int32_t* frontier,
                                           std::int32_t* next, std::int32_t* leaves) const {
  // In the float search everything is in units of the model's extent (as = a · inv_scale_),
  // and every float value of D below, and every culling threshold, is within E of its
  // exact value (float_leaves.hpp).
  const FloatLine line(as, w);
  const double E = line.E;

  // Seeds: the best float D and its seed, eight at a time (the slot of each lane's best
  // kept in a counter vector, not converted from the loop index).
  Float8 seed_d = Float8{} - std::numeric_limits<float>::infinity(), seed_slot = Float8{}, slot = {0, 1, 2, 3, 4, 5, 6, 7};
  for (std::size_t s = 0; s < seeds_.size(); ++s, slot += 8.0f) {
    Float8 d;
    line.D(seeds_[s], d);
    const Mask8f better = d > seed_d;
    seed_d = better ? d : seed_d;
    seed_slot = better ? slot : seed_slot;
  }
  int seed_lane = 0;
  for (int k = 1; k < 8; ++k)
    if (seed_d[k] > seed_d[seed_lane]) seed_lane = k;
  Candidate best;
  best.index = seed_ids_[std::size_t(seed_slot[seed_lane])];
  best.value = exactDistanceSq(best.index, a, w);

  std::size_t n_leaves = 0;
  if (root_ < 0) {
    leaves[n_leaves++] = ~root_;
  } else {
    // Points must beat r, the distance that the seed's D is known to reach (L ≤ its exact
    // D); the thresholds are lowered by 2E more for the float error of each side.
    const double L = double(seed_d[seed_lane]) - E;
    const double r = std::sqrt(std::max(0.0, line.a2 + L));
    const Float8 lowered8 = (Float8{} + float(L - 2.0 * E));
    const Float8 r8 = (Float8{} + float(r)), r_keep8 = (Float8{} + float(r * (1.0 - 1e-6)));
    std::size_t n_frontier = 1;
    frontier[0] = root_;
    while (n_frontier > 0) {
      std::size_t n_next = 0;
      for (std::size_t f = 0; f < n_frontier; ++f) {
        const Node& node = nodes_[std::size_t(frontier[f])];
        const Float8 cx = CDIST_CONST_LANES_AT(Float8, node.cx), cy = CDIST_CONST_LANES_AT(Float8, node.cy),
                     cz = CDIST_CONST_LANES_AT(Float8, node.cz), rho = CDIST_CONST_LANES_AT(Float8, node.r);
        const Float8 along = line.wx * cx + line.wy * cy + line.wz * cz;
        const Float8 dc = CDIST_CONST_LANES_AT(Float8, node.cc) - along * along - 2.0f * (line.ax * cx + line.ay * cy + line.az * cz);
        // Cannot beat r ⇔ dist(c) + ρ ≤ r ⇔ (ρ ≤ r and D(c) ≤ L − 2ρ r + ρ²).
        const unsigned bits = laneBits8((rho > r_keep8) | (dc > lowered8 - 2.0f * rho * r8 + rho * rho));
        static_assert(kFanout == 8, "a node's children are one eight-lane vector");
        const Int8 children = CDIST_CONST_LANES_AT(Int8, node.child);
        if (node.leaf_children)
          n_leaves += compactLanes(children, bits, leaves + n_leaves);
        else
          n_next += compactLanes(children, bits, next + n_next);
      }
      std::swap(frontier, next);
      n_frontier = n_next;
    }
  }

  // The surviving leaves, eight points at a time, and the decision in double precision.
  static_assert(kLeafSize == FloatLeaf::kSize, "a leaf is one vector of eight floats");
  scanFloatLeaves(
      n_leaves, [&](std::size_t l) -> const FloatLeaf& { return leaf_points_[std::size_t(leaves[l])]; }, line,
      [&](std::size_t l, std::size_t k) {
        const std::uint32_t index = original_[std::size_t(leaves[l]) * kLeafSize + k];
        const double d = exactDistanceSq(index, a, w);
        if (d > best.value) best.value = d, best.index = index;
      });
  return best;
}

Candidate SsvTree::search(const Vec3& a_in, const Vec3& w, bool is_line) const {
  if (points_.empty()) return Candidate{};
  // Use the point of the line closest to the origin: then dist² = ‖a‖² + D(y).
  const Vec3 a = is_line ? Vec3(a_in - w * w.dot(a_in)) : a_in;
  // Up to 32 points a double scan costs less than the float search's fixed part (seeds,
  // thresholds, the double decision): 28 against 75 ns for a box's 8 corners, the η of a URDF
  // box link. Its value is the same: the largest exactDistanceSq, which decides the search too.
  if (points_.size() <= kScanAtMost) return scanAll(a, w);
  const Vec3 as = a * inv_scale_;
  if (!(as.squaredNorm() < kFarLine * kFarLine)) return scanAll(a, w);
  // Work lists with room for every leaf and node, plus the eight slots that compactLanes
  // writes past the end: on the stack for trees of up to ~1,800 leaves (no thread-local
  // look-up per query), else in per-thread vectors.
  const std::size_t n_leaf_slots = leaf_points_.size() + kFanout, n_node_slots = nodes_.size() + kFanout;
  if (n_leaf_slots + 2 * n_node_slots <= kStackSlots) {
    std::int32_t slots[kStackSlots];
    return sweep(a, w, as, slots, slots + n_node_slots, slots + 2 * n_node_slots);
  }
  static thread_local std::vector<std::int32_t> frontier, next, leaves;
  if (leaves.size() < n_leaf_slots) leaves.resize(n_leaf_slots);
  if (frontier.size() < n_node_slots) frontier.resize(n_node_slots), next.resize(n_node_slots);
  return sweep(a, w, as, frontier.data(), next.data(), leaves.data());
}

}  // namespace cdist::detail
