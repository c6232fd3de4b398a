#include "triangle_slabs.hpp"

#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include <algorithm>
#include <vector>

namespace cdist::ccd::detail {

namespace {

struct NodePair {
  int a, b;
  double distance;  // RSS distance of the two nodes: no triangle pair under them is nearer
};

}  // namespace

TriangleSlabStep triangleSlabStep(const BvhModel& a, const Pose& qa, const BvhModel& b, const Pose& qb,
                                  const TriangleSlabQuery& query) {
  TriangleSlabStep result;
  result.step = query.floor;
  // B's coordinates in A's frame, where FCL's own mesh–mesh distance computes (the margin
  // covers that frame's rounding).
  const Pose b_in_a = qa.inverse(Eigen::Isometry) * qb;
  const Eigen::Matrix3d rotation = b_in_a.linear();
  const Vec3 translation = b_in_a.translation();
  double target = query.target;
  // Node pairs at least this far apart stay δ/2 apart over [t, t + target].
  auto reachOf = [&](double step) {
    return (*query.bound_a)(query.kind, step) + (*query.bound_b)(query.kind, step) + 0.5 * query.delta + query.margin;
  };
  double reach = reachOf(target);
  // A lower bound of the distance of the triangles under two nodes: their OBBs' bounding
  // spheres first (a few flops), the RSS distance only where those do not already prune.
  auto nodeDistance = [&](int na, int nb) {
    ++result.node_pairs;
    const auto& ba = a.getBV(na).bv;
    const auto& bb = b.getBV(nb).bv;
    const double spheres = (rotation * bb.obb.To + translation - ba.obb.To).norm() - ba.obb.extent.norm() - bb.obb.extent.norm();
    if (spheres >= reach) return spheres;
    return std::max(spheres, fcl::distance(rotation, translation, ba.rss, bb.rss));
  };

  // The step that the slab of one triangle pair along the unit d (A's frame; either sign,
  // whichever separates) allows, up to the target; 0 when that slab does not keep δ/2.
  auto stepAlong = [&](const Vec3 (&x)[3], const Vec3 (&y)[3], Vec3 d) {
    const double ax[3] = {d.dot(x[0]), d.dot(x[1]), d.dot(x[2])};
    const double by[3] = {d.dot(y[0]), d.dot(y[1]), d.dot(y[2])};
    const double up = std::min({ax[0], ax[1], ax[2]}) - std::max({by[0], by[1], by[2]});     // A above B along d
    const double down = std::min({by[0], by[1], by[2]}) - std::max({ax[0], ax[1], ax[2]});   // along −d
    if (down > up) d = -d;
    const double budget = std::max(up, down) - query.margin - 0.5 * query.delta;
    if (!(budget > 0)) return 0.0;
    MotionBound pa, pb;
    slabBounds(*query.slab_a, *query.slab_b, qa.linear() * d, pa, pb);
    // Most pairs keep their slab over the whole target once it has shrunk: one evaluation
    // of the bounds then settles them, without the root search.
    if (pa(query.kind, target) + pb(query.kind, target) <= budget) return target;
    return maxStep(pa, pb, query.kind, budget, target);
  };
  // Measures one triangle pair and shrinks the target to its best slab's step; false to give
  // up. The slab's direction: the closest points' (always separating), then, if that one
  // limits the step, either triangle's normal (a triangle gliding over a large one: the
  // closest points may join two edges on a slant that the motion closes, while the large
  // triangle's plane does not come nearer at all).
  auto leaf = [&](int ta, int tb) {
    ++result.leaf_pairs;
    const fcl::Triangle& ia = a.tri_indices[ta];
    const fcl::Triangle& ib = b.tri_indices[tb];
    const Vec3 x[3] = {a.vertices[ia[0]], a.vertices[ia[1]], a.vertices[ia[2]]};
    const Vec3 y[3] = {b_in_a * b.vertices[ib[0]], b_in_a * b.vertices[ib[1]], b_in_a * b.vertices[ib[2]]};
    Vec3 p, q;
    fcl::detail::TriangleDistance<double>::triDistance(x[0], x[1], x[2], y[0], y[1], y[2], p, q);
    const Vec3 d = p - q;  // from B's triangle towards A's
    const double length = d.norm();
    if (!(length > 0)) return false;
    double step = stepAlong(x, y, d / length);
    for (const Vec3* t : {x, y}) {
      if (step >= target) break;
      const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
      const double n_length = n.norm();
      if (n_length > 0) step = std::max(step, stepAlong(x, y, n / n_length));
    }
    if (step < target) {
      if (!(step > query.floor)) return false;
      target = step;
      reach = reachOf(target);
    }
    return true;
  };

  // Whether the slab along the normal of the thinner of two nodes' rectangles (RSS: a
  // rectangle ⊕ a ball) keeps every triangle pair under them δ/2 apart over the target: the
  // ground's nodes under a body gliding along it, whose triangles the isotropic reach would
  // all have to visit.
  auto nodeSlabHolds = [&](const fcl::RSS<double>& ra, const fcl::RSS<double>& rb) {
    // The interval of n·x over an RSS (its corner To, sides l along its first two axes).
    auto extent = [](const Vec3& n, const Vec3& corner, const Vec3& u, const Vec3& v, const double* l, double r,
                     double& lo, double& hi) {
      const double c = n.dot(corner), du = l[0] * n.dot(u), dv = l[1] * n.dot(v);
      lo = c + std::min(0.0, du) + std::min(0.0, dv) - r;
      hi = c + std::max(0.0, du) + std::max(0.0, dv) + r;
    };
    const Vec3 corner_b = rotation * rb.To + translation;
    const Vec3 u_b = rotation * rb.axis.col(0), v_b = rotation * rb.axis.col(1);
    const Vec3 n = ra.r <= rb.r ? Vec3(ra.axis.col(2)) : Vec3(rotation * rb.axis.col(2));
    double alo, ahi, blo, bhi;
    extent(n, ra.To, ra.axis.col(0), ra.axis.col(1), ra.l, ra.r, alo, ahi);
    extent(n, corner_b, u_b, v_b, rb.l, rb.r, blo, bhi);
    const double up = alo - bhi, down = blo - ahi;
    const double budget = std::max(up, down) - query.margin - 0.5 * query.delta;
    if (!(budget > 0)) return false;
    MotionBound pa, pb;
    slabBounds(*query.slab_a, *query.slab_b, qa.linear() * (down > up ? Vec3(-n) : n), pa, pb);
    return pa(query.kind, target) + pb(query.kind, target) <= budget;
  };

  // Depth first, the nearer child pair first: the pairs that limit the step are met early,
  // and the shorter target they set prunes more of the rest.
  thread_local std::vector<NodePair> stack;
  stack.clear();
  stack.push_back({0, 0, nodeDistance(0, 0)});
  while (!stack.empty()) {
    const NodePair pair = stack.back();
    stack.pop_back();
    if (pair.distance >= reach) continue;
    const auto& na = a.getBV(pair.a);
    const auto& nb = b.getBV(pair.b);
    if (na.isLeaf() && nb.isLeaf()) {
      if (result.leaf_pairs >= query.max_leaf_pairs) {
        result.over_budget = true;
        return result;
      }
      if (!leaf(na.primitiveId(), nb.primitiveId())) return result;
      continue;
    }
    if (nodeSlabHolds(na.bv.rss, nb.bv.rss)) continue;
    // Split the larger node (a leaf cannot be split).
    const bool split_a = nb.isLeaf() || (!na.isLeaf() && na.bv.rss.size() > nb.bv.rss.size());
    NodePair first, second;
    if (split_a) {
      first = {na.leftChild(), pair.b, 0}, second = {na.rightChild(), pair.b, 0};
    } else {
      first = {pair.a, nb.leftChild(), 0}, second = {pair.a, nb.rightChild(), 0};
    }
    first.distance = nodeDistance(first.a, first.b);
    second.distance = nodeDistance(second.a, second.b);
    if (first.distance > second.distance) std::swap(first, second);
    if (second.distance < reach) stack.push_back(second);
    if (first.distance < reach) stack.push_back(first);
  }
  result.step = target;
  result.improved = target > query.floor;
  return result;
}

bool SlabSchedule::tryNow(const SlabMotion& a, const SlabMotion& b, BoundKind kind, const Vec3& point_a,
                          const Vec3& point_b, double budget, double step, double remaining) {
  if (wait_ > 0) {
    --wait_;
    return false;
  }
  const Vec3 d = point_a - point_b;
  const double length = d.norm();
  if (!(length > 0)) return false;
  MotionBound pa, pb;
  slabBounds(a, b, d / length, pa, pb);
  return maxStep(pa, pb, kind, budget, remaining) >= kWorth * step;
}

double SlabSchedule::target(double step, double remaining) const {
  return std::min({remaining, ceiling_, std::max(kReach * step, (last_reached_target_ ? kReach : 2.0) * last_step_)});
}

void SlabSchedule::record(const TriangleSlabQuery& query, const TriangleSlabStep& outcome) {
  last_step_ = outcome.improved ? outcome.step : 0.0;
  last_reached_target_ = outcome.improved && outcome.step >= query.target;
  if (outcome.over_budget) ceiling_ = 0.5 * query.target;
  else if (outcome.step >= query.target && 4 * outcome.leaf_pairs < query.max_leaf_pairs)
    ceiling_ = std::max(ceiling_, 2 * query.target);
  if (outcome.step >= kWorth * query.floor) {
    backoff_ = 0;
  } else {
    backoff_ = std::min(64, std::max(1, 2 * backoff_));
    wait_ = backoff_;
  }
}

}  // namespace cdist::ccd::detail
