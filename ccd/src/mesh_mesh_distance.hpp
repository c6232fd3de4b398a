#pragma once
// The exact distance of two triangle meshes: FCL's OBBRSS traversal (its pruning by RSS
// distances) with cdist's own triangle–triangle distance at the leaves.
//
// FCL's TriangleDistance skips its vertex–face tests when a triangle's |cross|² is below 1e-15
// (edges under about 2e-4 in the mesh's units), and then answers from edge pairs alone: up to
// 3× too long for 4.5 % of random pairs of size 1e-4 (found by an audit). A model in metres
// with sub-millimetre triangles would have its distances overstated — a proof of "free" that
// is not one. The distance of two triangles is the smallest distance of an edge of one to the
// other (0 if they meet), six closed forms of closest_points.hpp with no size threshold; it
// serves every pair with a triangle of |cross|² below 1e-13 (a hundredfold margin over FCL's
// threshold, for the rounding of its transformed copy), FCL's faster one the others.
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/detail/traversal/collision_node.h>
#include <fcl/narrowphase/detail/traversal/distance/mesh_distance_traversal_node.h>

#include <cmath>

#include "body_impl.hpp"
#include "closest_points.hpp"

namespace cdist::ccd::detail {

/// The distance of triangles x and y (one frame) and their closest points p on x, q on y, by
/// closed forms (no size threshold).
inline double exactTriangleDistance(const Vec3 (&x)[3], const Vec3 (&y)[3], Vec3& p, Vec3& q) {
  double best = 1e300;
  Vec3 on_edge = x[0], on_triangle = y[0];
  p = x[0], q = y[0];
  for (int i = 0; i < 3; ++i) {
    const double dx = segmentTriangle(x[i], x[(i + 1) % 3], y[0], y[1], y[2], on_edge, on_triangle);
    if (dx < best) best = dx, p = on_edge, q = on_triangle;
    const double dy = segmentTriangle(y[i], y[(i + 1) % 3], x[0], x[1], x[2], on_edge, on_triangle);
    if (dy < best) best = dy, p = on_triangle, q = on_edge;
  }
  return std::sqrt(best);
}

/// Whether FCL's triangle distance runs all its tests on these two triangles (see the file
/// comment): both |cross|² well above its 1e-15.
inline bool fclIsExact(const Vec3 (&x)[3], const Vec3 (&y)[3]) {
  constexpr double kSafe = 1e-13;
  return (x[1] - x[0]).cross(x[2] - x[0]).squaredNorm() > kSafe && (y[1] - y[0]).cross(y[2] - y[0]).squaredNorm() > kSafe;
}

/// The distance of triangles x and y (one frame) and their closest points p on x, q on y:
/// FCL's where it is exact, else exactTriangleDistance.
inline double triangleDistance(const Vec3 (&x)[3], const Vec3 (&y)[3], Vec3& p, Vec3& q) {
  if (fclIsExact(x, y)) return fcl::detail::TriangleDistance<double>::triDistance(x[0], x[1], x[2], y[0], y[1], y[2], p, q);
  return exactTriangleDistance(x, y, p, q);
}

/// FCL's mesh–mesh distance node for OBBRSS trees with exact leaves (see the file comment).
class ExactMeshDistanceNode : public fcl::detail::MeshDistanceTraversalNodeOBBRSS<double> {
 public:
  void preprocess() override { leafPair(0, 0); }
  void leafTesting(int b1, int b2) const override {
    if (enable_statistics) num_leaf_tests++;
    leafPair(model1->getBV(b1).primitiveId(), model2->getBV(b2).primitiveId());
  }

 private:
  // The exact distance of triangle t1 of model 1 and t2 of model 2 (in model 1's frame, as
  // FCL's node computes), entered into the result.
  void leafPair(int t1, int t2) const {
    const fcl::Triangle& i1 = tri_indices1[t1];
    const fcl::Triangle& i2 = tri_indices2[t2];
    const Vec3 x[3] = {vertices1[i1[0]], vertices1[i1[1]], vertices1[i1[2]]};
    const Vec3 y[3] = {tf * vertices2[i2[0]], tf * vertices2[i2[1]], tf * vertices2[i2[2]]};
    Vec3 p, q;
    const double d = triangleDistance(x, y, p, q);
    // Both points in model 1's frame: postprocess moves them to world coordinates with model
    // 1's pose (FCL's convention for oriented nodes).
    if (request.enable_nearest_points) result->update(d, model1, model2, t1, t2, p, q);
    else result->update(d, model1, model2, t1, t2);
  }
};

}  // namespace cdist::ccd::detail
