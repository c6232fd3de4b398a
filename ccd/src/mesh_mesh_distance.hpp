#pragma once
// The exact distance of two triangle meshes: FCL's OBBRSS traversal (its pruning by RSS
// distances) with cdist's own triangle–triangle distance at the leaves.
//
// FCL's TriangleDistance skips its vertex–face tests when a triangle's |cross|² is below 1e-15
// (edges under about 2e-4 in the mesh's units), and then answers from edge pairs alone: up to
// 3× too long for 4.5 % of random pairs of size 1e-4 (found by an audit). A model in metres
// with sub-millimetre triangles would have its distances overstated — a proof of "free" that
// is not one. The distance of two triangles is the smallest distance of an edge of one to the
// other (0 if they meet), closed forms of closest_points.hpp with no size threshold. It serves
// every pair: PQP also loses about 3e-9 of the coordinates' size on nearly parallel edges (a
// second audit: two cubes of side 5e4 meeting ridge to ridge, 3e-8 rad apart, measured 1.3e-4
// apart when 1e-5 apart — a false "free"), far more than the distance margin allows.
#include <fcl/narrowphase/detail/traversal/collision_node.h>
#include <fcl/narrowphase/detail/traversal/distance/mesh_distance_traversal_node.h>

#include <cmath>

#include "body_impl.hpp"
#include "closest_points.hpp"

namespace cdist::ccd::detail {

/// The distance of triangles x and y (one frame) and their closest points p on x, q on y, by
/// closed forms (no size threshold): the smallest of the vertex–triangle distances (each
/// vertex of one to the other), the edge–edge distances (nine pairs), and 0 where an edge of
/// one crosses the other inside it — the same as the six edge–triangle distances of
/// closest_points.hpp, without measuring an edge pair twice.
inline double triangleDistance(const Vec3 (&x)[3], const Vec3 (&y)[3], Vec3& p, Vec3& q) {
  double best = 1e300;
  p = x[0], q = y[0];
  auto consider = [&](const Vec3& on_x, const Vec3& on_y) {
    const double d = (on_x - on_y).squaredNorm();
    if (d < best) best = d, p = on_x, q = on_y;
  };
  for (int i = 0; i < 3; ++i) {
    consider(x[i], closestOnTriangle(x[i], y[0], y[1], y[2]));
    consider(closestOnTriangle(y[i], x[0], x[1], x[2]), y[i]);
  }
  Vec3 u, v;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      segmentSegment(x[i], x[(i + 1) % 3], y[j], y[(j + 1) % 3], u, v);
      consider(u, v);
    }
  // An edge crossing the other triangle's plane: its crossing point (distance 0 if inside).
  auto crossings = [&](const Vec3 (&e)[3], const Vec3 (&t)[3], bool e_is_x) {
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    for (int i = 0; i < 3; ++i) {
      Vec3 c;
      if (!crossesPlane(e[i], e[(i + 1) % 3], t[0], n, c)) continue;
      const Vec3 on_t = closestOnTriangle(c, t[0], t[1], t[2]);
      if (e_is_x) consider(c, on_t);
      else consider(on_t, c);
    }
  };
  crossings(x, y, true);
  crossings(y, x, false);
  return std::sqrt(best);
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
