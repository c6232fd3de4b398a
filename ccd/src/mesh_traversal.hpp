#pragma once
// Cheap exact distances of a mesh to a primitive: depth-first traversals of the mesh's OBBRSS
// tree (FCL's BVH, built with the Body) with closed-form bounds, for the paths of distance.hpp
// that do not go through FCL's own mesh–shape distance.
#include <fcl/geometry/shape/triangle_p.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "body_impl.hpp"
#include "closest_points.hpp"
#include "primitive_support.hpp"
#include "triangle_box.hpp"

namespace cdist::ccd::detail {

/// The corners of a triangle of the mesh BVH (mesh frame).
inline std::array<Vec3, 3> corners(const BvhModel& bvh, int tri) {
  const fcl::Triangle& t = bvh.tri_indices[tri];
  return {bvh.vertices[t[0]], bvh.vertices[t[1]], bvh.vertices[t[2]]};
}

/// Depth-first descent of the mesh BVH from `node`, nearer child first. `query` supplies
/// bound(node) (a lower bound of the distance to everything under the node), prunes(bound)
/// and leaf(triangle).
template <class Query>
void descend(Query& query, const BvhModel& bvh, int node, double node_bound) {
  if (query.prunes(node_bound)) return;
  const auto& n = bvh.getBV(node);
  if (n.isLeaf()) return query.leaf(n.primitiveId());
  const int l = n.leftChild(), r = n.rightChild();
  const double bl = query.bound(l), br = query.bound(r);
  if (bl <= br) descend(query, bvh, l, bl), descend(query, bvh, r, br);
  else descend(query, bvh, r, br), descend(query, bvh, l, bl);
}

/// Runs a query over the whole mesh BVH: the hinted triangle first when `hint` names one (its
/// distance prunes the descent from the start), then the descent from the root. `hint`
/// (optional, in/out) receives the triangle of the answer.
template <class Query>
void search(Query& query, const BvhModel& bvh, int* hint = nullptr) {
  if (hint && *hint >= 0 && *hint < bvh.num_tris) query.leaf(*hint);
  descend(query, bvh, 0, query.bound(0));
  if (hint) *hint = query.best_triangle;
}

// Lower bound of the distance of a point / segment (mesh frame) to an RSS node: the
// distance to its rectangle minus its radius.
inline double nodeLowerBound(const fcl::RSS<double>& rss, const Vec3& p, const Vec3& q, bool segment) {
  const Vec3 lp = rss.axis.transpose() * (p - rss.To);
  if (!segment) return std::sqrt(pointRectangle(lp, rss.l[0], rss.l[1])) - rss.r;
  const Vec3 lq = rss.axis.transpose() * (q - rss.To);
  return std::sqrt(segmentRectangle(lp, lq, rss.l[0], rss.l[1])) - rss.r;
}

// Depth-first traversal of the mesh BVH for the squared distance of a point (p) or a
// segment (p, q) to the triangles; nearer child first, pruned by the RSS bounds.
struct RoundQuery {
  const BvhModel* bvh;
  Vec3 p, q;
  bool segment;
  double best_sq = 1e300;
  Vec3 on_mesh = Vec3::Zero(), on_core = Vec3::Zero();
  int best_triangle = -1;

  void leaf(int tri) {
    const auto [a, b, c] = corners(*bvh, tri);
    Vec3 cs, ct;
    double d;
    if (segment) {
      d = segmentTriangle(p, q, a, b, c, cs, ct);
    } else {
      cs = p;
      ct = closestOnTriangle(p, a, b, c);
      d = (p - ct).squaredNorm();
    }
    if (d < best_sq) best_sq = d, on_mesh = ct, on_core = cs, best_triangle = tri;
  }

  double bound(int node) const { return nodeLowerBound(bvh->getBV(node).bv.rss, p, q, segment); }

  // Whether nothing under a node of this lower bound can beat the best found.
  bool prunes(double b) const { return b > 0 && b * b >= best_sq; }
};

// Depth-first traversal of the mesh BVH for the distance of a solid cylinder to the
// triangles (mesh frame). The capsule of the same axis segment and radius contains the
// cylinder, so its distances — to an RSS node, to a triangle (closed forms) — are lower bounds:
// they prune nodes and triangles, and only the triangles that survive get FCL's GJK on the
// cylinder itself. (FCL's own mesh–shape distance runs GJK on every triangle it reaches.)
struct CylinderQuery {
  const BvhModel* bvh;
  const fcl::Cylinder<double>* cylinder;
  Pose pose;    // cylinder frame → mesh frame
  Vec3 p, q;    // the axis segment's ends, mesh frame
  double radius;
  double relative_tolerance;         // GJK's stopping tolerance per unit of a leaf's extent
  unsigned int gjk_iterations = 128;  // FCL's default
  double best = 1e300;   // the smallest distance found: an upper bound (its points are on the shapes)
  double lower = 1e300;  // certified: no measured triangle is nearer (see leaf)
  Vec3 on_mesh = Vec3::Zero(), on_cylinder = Vec3::Zero();
  int best_triangle = -1;

  void leaf(int tri) {
    const auto [a, b, c] = corners(*bvh, tri);
    // Two lower bounds before GJK: the capsule's distance, and beyond an end cap the gap along
    // the axis (where the capsule's round cap is loose).
    const Vec3 axis = pose.linear().col(2), centre = pose.translation();
    const double za = axis.dot(a - centre), zb = axis.dot(b - centre), zc = axis.dot(c - centre);
    const double half = cylinder->lz / 2;
    const double axial = std::max({std::min({za, zb, zc}) - half, -half - std::max({za, zb, zc}), 0.0});
    if (axial >= best) return;
    Vec3 cs, ct;
    const double capsule = std::sqrt(segmentTriangle(p, q, a, b, c, cs, ct)) - radius;
    if (capsule >= best) return;
    Vec3 on_c, on_t;
    gjk(a - centre, b - centre, c - centre, on_c, on_t);
    on_c += centre, on_t += centre;
    const double d = (on_t - on_c).norm();
    // GJK stops at a tolerance, and far apart its distance was measured up to 7e-6 of itself
    // too long: a lower bound must not come from it. The support gap along GJK's direction
    // is one whatever GJK's accuracy (min over the triangle of n·x − max over the cylinder
    // of n·x), and so are the two bounds above. Where a flat end lies over the triangle GJK
    // converges slowly and its direction can be off by more than the gap: the support gaps
    // along the triangle's normal (either way) cover that case.
    const Vec3 normal = (b - a).cross(c - a);
    const double certified = std::max({axial, capsule, supportGap(on_t - on_c, a, b, c, axis, centre, half),
                                       supportGap(normal, a, b, c, axis, centre, half),
                                       supportGap(-normal, a, b, c, axis, centre, half)});
    lower = std::min(lower, certified);
    if (d < best) best = d, on_mesh = on_t, on_cylinder = on_c, best_triangle = tri;
  }

  // FCL's GJK on the cylinder and the triangle (la, lb, lc) given about the cylinder's centre;
  // the points of its last simplex on each shape (mesh frame, about the centre). Whether GJK
  // converged, found the shapes within its tolerance or ran out of iterations, they are
  // convex combinations of support points, so on the shapes: their distance is an upper bound
  // of the pair's. (FCL's shapeTriangleDistance keeps them only when GJK converged and reports
  // nothing otherwise.) The tolerance is relative to the pair's extent about the centre: in
  // the scene's extent (a map tile 1e5 from its mesh's origin) GJK took pairs 1e-4 apart as
  // touching.
  void gjk(const Vec3& la, const Vec3& lb, const Vec3& lc, Vec3& on_cylinder_out, Vec3& on_triangle_out) const {
    const fcl::TriangleP<double> triangle(la, lb, lc);
    fcl::detail::MinkowskiDiff<double> shapes;
    shapes.shapes[0] = cylinder, shapes.shapes[1] = &triangle;
    shapes.toshape1 = pose.linear();
    shapes.toshape0 = Pose(pose.linear().transpose());
    const double extent = std::max({la.norm(), lb.norm(), lc.norm(), cylinder->lz / 2 + radius, 1e-300});
    fcl::detail::GJK<double> solver(gjk_iterations, relative_tolerance * extent);
    solver.evaluate(shapes, -Vec3::UnitX());
    const auto& simplex = *solver.getSimplex();
    Vec3 w0 = Vec3::Zero(), w1 = Vec3::Zero();
    for (std::size_t i = 0; i < simplex.rank; ++i) {
      w0 += simplex.p[i] * shapes.support(simplex.c[i]->d, 0);
      w1 += simplex.p[i] * shapes.support(-simplex.c[i]->d, 1);
    }
    // GJK works in the cylinder's frame (its MinkowskiDiff's shape 0).
    on_cylinder_out = pose.linear() * w0, on_triangle_out = pose.linear() * w1;
  }

  // min over the triangle of n·x − max over the cylinder of n·x, n = dir / ‖dir‖ (0 for dir = 0).
  double supportGap(const Vec3& dir, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& axis,
                    const Vec3& centre, double half) const {
    const double len = dir.norm();
    if (!(len > 0)) return 0.0;
    const Vec3 n = dir / len;
    return std::min({n.dot(a), n.dot(b), n.dot(c)}) - cylinderSupport(centre, axis, half, radius, n);
  }

  double bound(int node) const { return nodeLowerBound(bvh->getBV(node).bv.rss, p, q, true) - radius; }

  // Whether nothing under a node of this lower bound can beat the best found.
  bool prunes(double b) const { return best <= 0 || b >= best; }
};

// Depth-first traversal of the mesh BVH for the distance of a solid box to the triangles.
// Nodes are pruned by FCL's RSS–RSS distance to an RSS holding the box (its two longest
// sides as the rectangle, half the shortest as the radius); triangles are measured exactly in
// the box's frame (triangle_box.hpp). Exact, like the triangle–triangle distances of FCL's
// BVH–BVH path it replaces, with one tree and closed forms instead of two trees.
struct BoxQuery {
  const BvhModel* bvh;
  Pose to_box;  // mesh frame → box frame
  Vec3 h;       // half extents
  fcl::RSS<double> box_rss;  // mesh frame
  double best_sq = 1e300;
  Vec3 on_mesh = Vec3::Zero(), on_box = Vec3::Zero();  // box frame
  int best_triangle = -1;

  BoxQuery(const BvhModel* mesh_bvh, const Pose& box_in_mesh, const Vec3& half_extents)
      : bvh(mesh_bvh), to_box(box_in_mesh.inverse(Eigen::Isometry)), h(half_extents) {
    int k = 0;  // the thinnest axis is the RSS's normal
    h.minCoeff(&k);
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Eigen::Matrix3d r = box_in_mesh.linear();
    box_rss.axis.col(0) = r.col(i);
    box_rss.axis.col(1) = r.col(j);
    box_rss.axis.col(2) = r.col(i).cross(r.col(j));
    box_rss.To = box_in_mesh.translation() - h[i] * r.col(i) - h[j] * r.col(j);
    box_rss.l[0] = 2 * h[i], box_rss.l[1] = 2 * h[j];
    box_rss.r = h[k];
  }

  void leaf(int tri) {
    const auto [ma, mb, mc] = corners(*bvh, tri);
    const Vec3 a = to_box * ma, b = to_box * mb, c = to_box * mc;
    // The triangle lies in its bounding box, whose distance to the box is a cheap lower bound.
    TriangleExtent triangle{a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), Vec3::Zero()};
    const Vec3 gap = (triangle.lo - h).cwiseMax(-h - triangle.hi).cwiseMax(0.0);
    if (gap.squaredNorm() >= best_sq) return;
    // So is the gap along the triangle's normal n (the triangle's extent along n, from all
    // three corners, against the box's support h·|n|): it prunes the triangles that face the
    // box from afar. (One corner's n·a is the whole extent only where n is exact; a sliver's
    // computed normal is rounding, and its corners spread along it.)
    const Vec3& n = triangle.normal = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    if (n2 > 0) {
      const double na = n.dot(a), nb = n.dot(b), nc = n.dot(c), support = h.dot(n.cwiseAbs());
      const double plane_gap = std::max(std::min({na, nb, nc}) - support, -support - std::max({na, nb, nc}));
      if (plane_gap > 0 && plane_gap * plane_gap >= best_sq * n2) return;
    }
    Vec3 on_t, on_x;
    const double d = triangleBoxDistance(a, b, c, h, triangle, on_t, on_x);
    if (d < best_sq) best_sq = d, on_mesh = on_t, on_box = on_x, best_triangle = tri;
  }

  // The node's bounding sphere (its OBB's centre and half-diagonal) against the box first, a
  // clamp in the box's frame: when that already prunes, FCL's RSS–RSS distance (a rectangle
  // pair, several times the cost) is not needed.
  double bound(int node) const {
    const auto& bv = bvh->getBV(node).bv;
    const Vec3 centre = to_box * bv.obb.To;
    const double sphere = (centre - centre.cwiseMax(-h).cwiseMin(h)).norm() - bv.obb.extent.norm();
    if (prunes(sphere)) return sphere;
    return std::max(sphere, bv.rss.distance(box_rss));
  }

  // Whether nothing under a node of this lower bound can beat the best found.
  bool prunes(double b) const { return best_sq <= 0 || (b > 0 && b * b >= best_sq); }
};

}  // namespace cdist::ccd::detail
