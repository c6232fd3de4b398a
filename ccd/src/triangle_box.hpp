#pragma once
// The exact distance of a triangle to a solid box, in the box's frame (the box [−h, h]).
//
// Overlap is decided by the separating-axis test (Akenine-Möller, "Fast 3D triangle-box overlap
// testing", 2001: the three box normals, the triangle's normal and the nine cross products of
// their edges). Apart, two convex polytopes are closest at a vertex of one and a point of the
// other, or at two edges, so the distance is the least of: the triangle's corners to the box
// (a clamp), the box's corners to the triangle (only the two extreme along the triangle's
// normal can be closest to its interior), and the triangle's edges to the box's edges.
#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_points.hpp"

namespace cdist::ccd::detail {

/// What the triangle–box tests below need of the triangle (a, b, c) besides its corners: its
/// bounding box and its (unnormalised) normal (b − a) × (c − a). A caller that has already
/// computed them to prune (BoxQuery) hands them over.
struct TriangleExtent {
  Vec3 lo, hi, normal;
  static TriangleExtent of(const Vec3& a, const Vec3& b, const Vec3& c) {
    return {a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), (b - a).cross(c - a)};
  }
};

/// Whether the triangle (a, b, c) and the solid box [−h, h] share a point (touching counts).
inline bool triangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& h, const TriangleExtent& t) {
  // The box's face normals: the triangle's extent along each axis against [−h_i, h_i].
  for (int i = 0; i < 3; ++i)
    if (t.lo[i] > h[i] || t.hi[i] < -h[i]) return false;
  // An axis n separates when the triangle's projections all lie beyond the box's radius h·|n|.
  auto separates = [&](const Vec3& n) {
    const double r = h.dot(n.cwiseAbs());
    const double pa = n.dot(a), pb = n.dot(b), pc = n.dot(c);
    return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
  };
  const Vec3 e[3] = {b - a, c - b, a - c};
  if (separates(e[0].cross(e[1]))) return false;  // the triangle's normal (zero if degenerate: never separates)
  for (const Vec3& edge : e)
    for (int i = 0; i < 3; ++i)
      if (separates(Vec3::Unit(i).cross(edge))) return false;
  return true;
}
inline bool triangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& h) {
  return triangleOverlapsBox(a, b, c, h, TriangleExtent::of(a, b, c));
}

/// The squared distance of the triangle (a, b, c) to the solid box [−h, h], with a closest pair
/// (on_triangle, on_box); 0 when they overlap (a common point is then returned as both).
inline double triangleBoxDistance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& h,
                                  const TriangleExtent& triangle, Vec3& on_triangle, Vec3& on_box) {
  if (triangleOverlapsBox(a, b, c, h, triangle)) {
    // A common point: the triangle's point nearest the box centre clamped into the box is close
    // to one; an exact one is not needed (the distance is 0, the points serve as a witness).
    on_triangle = closestOnTriangle(Vec3::Zero(), a, b, c);
    on_box = on_triangle.cwiseMax(-h).cwiseMin(h);
    return 0.0;
  }
  double best = std::numeric_limits<double>::infinity();
  auto keep = [&](double d, const Vec3& t, const Vec3& x) {
    if (d < best) best = d, on_triangle = t, on_box = x;
  };
  const Vec3 v[3] = {a, b, c};
  for (const Vec3& p : v) {
    const Vec3 x = p.cwiseMax(-h).cwiseMin(h);
    keep((p - x).squaredNorm(), p, x);
  }
  Vec3 corners[8];
  for (int k = 0; k < 8; ++k) corners[k] = Vec3(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z());
  // A corner x closest to a point p inside the triangle: p − x is normal to the triangle, so x
  // is the box's extreme corner along n or −n (n the triangle's normal). Only those two are
  // measured; a corner's pairs with the triangle's edges and corners are among the edge pairs
  // and the clamps. (Where a component of n is 0, the corners tied with the one taken give
  // the same distance at an edge crossing or a clamp.)
  const Vec3& n = triangle.normal;
  const Vec3 extreme(n.x() >= 0 ? h.x() : -h.x(), n.y() >= 0 ? h.y() : -h.y(), n.z() >= 0 ? h.z() : -h.z());
  for (const Vec3& x : {extreme, Vec3(-extreme)}) {
    const Vec3 t = closestOnTriangle(x, a, b, c);
    keep((t - x).squaredNorm(), t, x);
  }
  // The box's 12 edges: corner pairs differing in one coordinate bit. An edge between the faces
  // F and G can be closest to the triangle only if the direction from it to the triangle lies
  // in the edge's normal cone, so the triangle must reach at least the plane of F and that of
  // G: an edge is skipped when the triangle lies behind either plane by more than rounding.
  // (A corner closest to the triangle keeps its three edges: no face at it has the triangle
  // behind it.)
  const Vec3 &lo = triangle.lo, &hi = triangle.hi;
  const double slack = 1e-12 * std::max({h.maxCoeff(), lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()});
  auto behind = [&](int axis, bool positive_face) {
    return positive_face ? hi[axis] < h[axis] - slack : lo[axis] > -h[axis] + slack;
  };
  for (int k = 0; k < 8; ++k)
    for (int along = 0; along < 3; ++along) {
      const int bit = 1 << along;
      if (k & bit) continue;
      const int f = (along + 1) % 3, g = (along + 2) % 3;
      if (behind(f, (k >> f) & 1) || behind(g, (k >> g) & 1)) continue;
      for (int i = 0; i < 3; ++i) {
        Vec3 t, x;
        const double d = segmentSegment(v[i], v[(i + 1) % 3], corners[k], corners[k | bit], t, x);
        keep(d, t, x);
      }
    }
  return best;
}
inline double triangleBoxDistance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& h, Vec3& on_triangle,
                                  Vec3& on_box) {
  return triangleBoxDistance(a, b, c, h, TriangleExtent::of(a, b, c), on_triangle, on_box);
}

}  // namespace cdist::ccd::detail
