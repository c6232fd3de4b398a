#include "triangle_slabs.hpp"

#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "closest_points.hpp"
#include "mesh_mesh_distance.hpp"
#include "primitive_support.hpp"
#include "triangle_box.hpp"

namespace cdist::ccd::detail {

namespace {

struct NodePair {
  int a, b;
  double distance;  // RSS distance of the two nodes: no triangle pair under them is nearer
};

// The interval [lo, hi] of n·x over an RSS (rectangle from its corner To along its first two
// axes, sides l, ⊕ a ball of radius r), given in the frame of n.
void rssInterval(const Vec3& n, const Vec3& corner, const Vec3& u, const Vec3& v, const double* l, double r,
                 double& lo, double& hi) {
  const double c = n.dot(corner), du = l[0] * n.dot(u), dv = l[1] * n.dot(v);
  lo = c + std::min(0.0, du) + std::min(0.0, dv) - r;
  hi = c + std::max(0.0, du) + std::max(0.0, dv) + r;
}

// The shrinking target of one search and the steps slabs allow towards it. Slabs are given in
// a local frame (the first mesh's), between the search's first body (that mesh) and second
// body, whichever of A and B they are.
class Target {
 public:
  Target(const TriangleSlabQuery& query, const Eigen::Matrix3d& local_to_world, bool first_is_a)
      : query_(query), to_world_(local_to_world), sign_(first_is_a ? 1.0 : -1.0), target_(query.target) {
    reach_ = reachOf(target_);
  }
  double target() const { return target_; }
  /// Node pairs at least this far apart stay δ/2 apart over [t, t + target].
  double reach() const { return reach_; }

  /// The step that a slab keeps: the first body's part at least `up` above the second's along
  /// the unit d (local), or, if `down` is larger, the second's that far above the first's.
  /// 0 when the larger gap does not keep δ/2.
  double step(double up, double down, const Vec3& d) const {
    const double budget = std::max(up, down) - query_.margin - 0.5 * query_.delta;
    if (!(budget > 0)) return 0.0;
    // slabBounds wants the direction from B to A.
    const Vec3 first_up = down > up ? Vec3(-d) : d;
    MotionBound pa, pb;
    slabBounds(*query_.slab_a, *query_.slab_b, sign_ * (to_world_ * first_up), pa, pb);
    // Most slabs hold over the whole target once it has shrunk: one evaluation of the bounds
    // then settles them, without the root search.
    if (pa(query_.kind, target_) + pb(query_.kind, target_) <= budget) return target_;
    return maxStep(pa, pb, query_.kind, budget, target_);
  }
  /// Whether a slab of these gaps holds over the whole target.
  bool holds(double up, double down, const Vec3& d) const { return step(up, down, d) >= target_; }
  /// Shrinks the target to a part's step; false (give up) when that is not above the floor.
  bool take(double step) {
    if (step >= target_) return true;
    if (!(step > query_.floor)) return false;
    target_ = step;
    reach_ = reachOf(target_);
    return true;
  }

 private:
  double reachOf(double step) const {
    return (*query_.bound_a)(query_.kind, step) + (*query_.bound_b)(query_.kind, step) + 0.5 * query_.delta +
           query_.margin;
  }
  const TriangleSlabQuery& query_;
  Eigen::Matrix3d to_world_;
  double sign_;
  double target_, reach_;
};

// The gaps of two triangles (corners x of the first body, y of the second, one frame) along d.
void triangleGaps(const Vec3 (&x)[3], const Vec3 (&y)[3], const Vec3& d, double& up, double& down) {
  const double ax[3] = {d.dot(x[0]), d.dot(x[1]), d.dot(x[2])};
  const double by[3] = {d.dot(y[0]), d.dot(y[1]), d.dot(y[2])};
  up = std::min({ax[0], ax[1], ax[2]}) - std::max({by[0], by[1], by[2]});
  down = std::min({by[0], by[1], by[2]}) - std::max({ax[0], ax[1], ax[2]});
}

Vec3 unitNormal(const Vec3 (&t)[3]) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3::Zero();
}

// Pushes a split's two parts (each with its lower bound `distance`) for a depth-first search,
// the nearer on top (popped first); a part not nearer than the reach is dropped.
template <class Part>
void pushNearerOnTop(std::vector<Part>& stack, Part first, Part second, double reach) {
  if (first.distance > second.distance) std::swap(first, second);
  if (second.distance < reach) stack.push_back(second);
  if (first.distance < reach) stack.push_back(first);
}

// A search that ran to its end: every part keeps the target.
void finish(TriangleSlabStep& result, const Target& target, const TriangleSlabQuery& query) {
  result.step = target.target();
  result.improved = result.step > query.floor;
}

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
  Target target(query, qa.linear(), true);
  // A lower bound of the distance of the triangles under two nodes: their OBBs' bounding
  // spheres first (a few flops), the RSS distance only where those do not already prune.
  auto nodeDistance = [&](int na, int nb) {
    ++result.node_pairs;
    const auto& ba = a.getBV(na).bv;
    const auto& bb = b.getBV(nb).bv;
    const double spheres = (rotation * bb.obb.To + translation - ba.obb.To).norm() - ba.obb.extent.norm() - bb.obb.extent.norm();
    if (spheres >= target.reach()) return spheres;
    return std::max(spheres, fcl::distance(rotation, translation, ba.rss, bb.rss));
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
    // Only the direction is needed (the gaps come from the corners), so FCL's faster triangle
    // distance serves, however it rounds; where it finds no direction, the closed forms.
    Vec3 p, q;
    fcl::detail::TriangleDistance<double>::triDistance(x[0], x[1], x[2], y[0], y[1], y[2], p, q);
    if (!((p - q).squaredNorm() > 0)) triangleDistance(x, y, p, q);
    const Vec3 d = p - q;  // from B's triangle towards A's
    const double length = d.norm();
    if (!(length > 0)) return false;
    double up, down, step = 0.0;
    for (const Vec3& n : {Vec3(d / length), unitNormal(x), unitNormal(y)}) {
      if (step >= target.target()) break;
      if (!(n.squaredNorm() > 0)) continue;
      triangleGaps(x, y, n, up, down);
      step = std::max(step, target.step(up, down, n));
    }
    return target.take(step);
  };
  // Whether the slab along the normal of the thinner of two nodes' rectangles keeps every
  // triangle pair under them δ/2 apart over the target: the ground's nodes under a body
  // gliding along it, whose triangles the isotropic reach would all have to visit.
  auto nodeSlabHolds = [&](const fcl::RSS<double>& ra, const fcl::RSS<double>& rb) {
    const Vec3 n = ra.r <= rb.r ? Vec3(ra.axis.col(2)) : Vec3(rotation * rb.axis.col(2));
    double alo, ahi, blo, bhi;
    rssInterval(n, ra.To, ra.axis.col(0), ra.axis.col(1), ra.l, ra.r, alo, ahi);
    rssInterval(n, rotation * rb.To + translation, rotation * rb.axis.col(0), rotation * rb.axis.col(1), rb.l, rb.r,
                blo, bhi);
    return target.holds(alo - bhi, blo - ahi, n);
  };

  // Depth first, the nearer child pair first: the pairs that limit the step are met early,
  // and the shorter target they set prunes more of the rest.
  thread_local std::vector<NodePair> stack;
  stack.clear();
  stack.push_back({0, 0, nodeDistance(0, 0)});
  while (!stack.empty()) {
    const NodePair pair = stack.back();
    stack.pop_back();
    if (pair.distance >= target.reach()) continue;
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
    pushNearerOnTop(stack, first, second, target.reach());
  }
  finish(result, target, query);
  return result;
}

TriangleSlabStep triangleShapeSlabStep(const BvhModel& mesh, const Pose& q_mesh, const Body::Impl& shape,
                                       const Pose& q_shape, bool mesh_is_a, const TriangleSlabQuery& query) {
  TriangleSlabStep result;
  result.step = query.floor;
  // The shape placed in the mesh's frame, where the mesh–primitive distances compute.
  const Pose shape_in_mesh = q_mesh.inverse(Eigen::Isometry) * q_shape;
  const Vec3 centre = shape_in_mesh * shape.bounding_center;
  const double radius = shape.bounding_radius;
  // The interval of n·x over the shape, from its closed-form support function.
  auto shapeInterval = [&](const Vec3& n, double& lo, double& hi) {
    lo = -primitiveSupport(shape, shape_in_mesh, -n);
    hi = primitiveSupport(shape, shape_in_mesh, n);
  };
  Target target(query, q_mesh.linear(), mesh_is_a);
  // The distance of a node's RSS to the shape's bounding ball: a lower bound for its triangles.
  auto nodeDistance = [&](int node) {
    ++result.node_pairs;
    const auto& rss = mesh.getBV(node).bv.rss;
    const Vec3 local = rss.axis.transpose() * (centre - rss.To);
    return std::sqrt(pointRectangle(local, rss.l[0], rss.l[1])) - rss.r - radius;
  };
  // The slab along a node's rectangle normal (the mesh first, the shape second).
  auto nodeSlabHolds = [&](const fcl::RSS<double>& rss) {
    const Vec3 n = rss.axis.col(2);
    double mlo, mhi, slo, shi;
    rssInterval(n, rss.To, rss.axis.col(0), rss.axis.col(1), rss.l, rss.r, mlo, mhi);
    shapeInterval(n, slo, shi);
    return target.holds(mlo - shi, slo - mhi, n);
  };
  // The direction from the shape's closest point to the triangle's (mesh frame): exact for a
  // box (in its own frame) and for a sphere or capsule (from its core); a cylinder's is its
  // capsule's. Zero where they touch.
  const Pose mesh_in_shape = shape_in_mesh.inverse(Eigen::Isometry);
  const Vec3 core_p = shape_in_mesh * Vec3(0, 0, -shape.half_length), core_q = shape_in_mesh * Vec3(0, 0, shape.half_length);
  auto closestDirection = [&](const Vec3 (&x)[3]) -> Vec3 {
    Vec3 on_shape = Vec3::Zero(), on_triangle = Vec3::Zero();
    if (shape.kind == ShapeKind::Box) {
      triangleBoxDistance(mesh_in_shape * x[0], mesh_in_shape * x[1], mesh_in_shape * x[2], shape.half_extents,
                          on_triangle, on_shape);
      return shape_in_mesh.linear() * (on_triangle - on_shape);
    }
    segmentTriangle(core_p, core_q, x[0], x[1], x[2], on_shape, on_triangle);
    return on_triangle - on_shape;
  };
  // One triangle against the shape: the slab along the closest points' direction, then, if
  // that one limits the step, along the triangle's normal (a shape gliding over a large
  // triangle whose closest points join on a slant).
  auto leaf = [&](int tri) {
    ++result.leaf_pairs;
    const fcl::Triangle& t = mesh.tri_indices[tri];
    const Vec3 x[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    auto stepAlong = [&](const Vec3& n) {
      const double a0 = n.dot(x[0]), a1 = n.dot(x[1]), a2 = n.dot(x[2]);
      double slo, shi;
      shapeInterval(n, slo, shi);
      return target.step(std::min({a0, a1, a2}) - shi, slo - std::max({a0, a1, a2}), n);
    };
    double step = 0.0;
    const Vec3 d = closestDirection(x);
    const double length = d.norm();
    if (length > 0) step = stepAlong(d / length);
    if (step < target.target()) {
      const Vec3 normal = unitNormal(x);
      if (normal.squaredNorm() > 0) step = std::max(step, stepAlong(normal));
    }
    return target.take(step);
  };

  struct Node {
    int index;
    double distance;
  };
  thread_local std::vector<Node> stack;
  stack.clear();
  stack.push_back({0, nodeDistance(0)});
  while (!stack.empty()) {
    const Node node = stack.back();
    stack.pop_back();
    if (node.distance >= target.reach()) continue;
    const auto& n = mesh.getBV(node.index);
    if (n.isLeaf()) {
      if (result.leaf_pairs >= query.max_leaf_pairs) {
        result.over_budget = true;
        return result;
      }
      if (!leaf(n.primitiveId())) return result;
      continue;
    }
    if (nodeSlabHolds(n.bv.rss)) continue;
    Node first{n.leftChild(), 0}, second{n.rightChild(), 0};
    first.distance = nodeDistance(first.index);
    second.distance = nodeDistance(second.index);
    pushNearerOnTop(stack, first, second, target.reach());
  }
  finish(result, target, query);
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
