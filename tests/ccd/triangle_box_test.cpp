// The exact triangle–box distance of the mesh–box path (ccd/src/triangle_box.hpp) against a
// reference built from other code: FCL's exact triangle–triangle distance (PQP) to the box's 12
// boundary triangles, and 0 when a corner of the triangle is inside the box. Random, touching,
// crossing and degenerate triangles (a segment, a point), thin and flat boxes.
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "test_helpers.hpp"
#include "triangle_box.hpp"

namespace cdist::ccd {
namespace {

double reference(const std::array<Vec3, 3>& t, const Vec3& h) {
  for (const Vec3& p : t)
    if ((p.cwiseAbs() - h).maxCoeff() <= 0) return 0.0;
  const Mesh box = testing::boxMesh(2 * h);
  double best = 1e300;
  for (const auto& f : box.triangles) {
    Vec3 p, q;
    best = std::min(best, fcl::detail::TriangleDistance<double>::triDistance(
                              t[0], t[1], t[2], box.vertices[f[0]], box.vertices[f[1]], box.vertices[f[2]], p, q));
  }
  return best;
}

void expectMatches(const std::array<Vec3, 3>& t, const Vec3& h, int& touching) {
  Vec3 on_t, on_b;
  const double d = std::sqrt(detail::triangleBoxDistance(t[0], t[1], t[2], h, on_t, on_b));
  const double ref = reference(t, h);
  const double scale = 1 + h.norm() + t[0].norm();
  ASSERT_NEAR(d, ref, 1e-12 * scale) << t[0].transpose() << " | " << t[1].transpose() << " | " << t[2].transpose();
  // The witness pair is a real pair at that distance: a point of the box and (for d > 0) of the triangle.
  EXPECT_LE((on_b.cwiseAbs() - h).maxCoeff(), 1e-12 * scale);
  if (d > 0) {
    EXPECT_NEAR((on_t - on_b).norm(), d, 1e-12 * scale);
  }
  EXPECT_EQ(detail::triangleOverlapsBox(t[0], t[1], t[2], h), d == 0);
  touching += d == 0;
}

TEST(TriangleBox, MatchesTriangleTriangleReference) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int touching = 0;
  for (const Vec3& h : {Vec3(0.5, 0.3, 0.2), Vec3(1.0, 1.0, 1.0), Vec3(2.0, 0.05, 0.5), Vec3(0.4, 0.4, 0.0)}) {
    for (int k = 0; k < 3000; ++k) {
      const Vec3 c(n(rng), n(rng), n(rng));
      const double size = 0.05 + 1.5 * u(rng);
      std::array<Vec3, 3> t = {c + size * Vec3(n(rng), n(rng), n(rng)), c + size * Vec3(n(rng), n(rng), n(rng)),
                               c + size * Vec3(n(rng), n(rng), n(rng))};
      if (k % 7 == 0) t[2] = 0.5 * (t[0] + t[1]);  // a segment
      if (k % 11 == 0) t[1] = t[2] = t[0];          // a point
      expectMatches(t, h, touching);
    }
  }
  EXPECT_GT(touching, 1000);
}

TEST(TriangleBox, CrossingWithoutCornersInsideAndParallelFaces) {
  const Vec3 h(0.5, 0.5, 0.5);
  int touching = 0;
  // A large triangle cutting through the box: no corner inside, yet they overlap.
  expectMatches({Vec3(-3, -3, 0.1), Vec3(3, -3, 0.1), Vec3(0, 4, 0.1)}, h, touching);
  // A triangle spearing the box along x, its corners far outside.
  expectMatches({Vec3(-2, 0.1, 0.1), Vec3(2, 0.1, 0.1), Vec3(2, 0.12, 0.1)}, h, touching);
  EXPECT_EQ(touching, 2);
  // Parallel to a face at 0.25 (face–face closest pair), and edge–edge across a corner.
  expectMatches({Vec3(-0.2, -0.2, 0.75), Vec3(0.2, -0.2, 0.75), Vec3(0, 0.3, 0.75)}, h, touching);
  expectMatches({Vec3(0.7, 0.7, -2), Vec3(0.7, 0.7, 2), Vec3(3, 3, 0)}, h, touching);
  // Touching a face exactly, and a corner exactly.
  expectMatches({Vec3(-0.2, -0.2, 0.5), Vec3(0.2, -0.2, 0.5), Vec3(0, 0.3, 0.9)}, h, touching);
  expectMatches({Vec3(0.5, 0.5, 0.5), Vec3(1, 2, 3), Vec3(2, 1, 3)}, h, touching);
  EXPECT_EQ(touching, 4);
}

// A box corner closest to the inside of a large triangle (the case that only the two corners
// extreme along the triangle's normal are measured for), with normals that have zero
// components (several corners tied) as well as general ones.
TEST(TriangleBox, CornerClosestToTheInsideOfALargeTriangle) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int touching = 0;
  const Vec3 h(0.5, 0.3, 0.2);
  for (int k = 0; k < 4000; ++k) {
    Vec3 normal(n(rng), n(rng), n(rng));
    if (k % 3 == 0) normal[k % 2] = 0.0;         // one component 0: two or four corners tied
    if (k % 9 == 0) normal = Vec3::Unit(k % 3);  // axis-aligned: a face parallel to the triangle
    normal.normalize();
    const Vec3 e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    // The plane a little beyond the box's support along the normal, the triangle's centre on
    // the box's side, so that its inside lies over the box.
    const double offset = h.dot(normal.cwiseAbs()) + 0.5 * u(rng) * u(rng);
    const Vec3 centre = offset * normal + 0.3 * (n(rng) * e1 + n(rng) * e2);
    const double size = 2.0 + 4.0 * u(rng), turn = 6.3 * u(rng);
    std::array<Vec3, 3> t;
    for (int i = 0; i < 3; ++i) {
      const double angle = turn + 2.0944 * i;
      t[i] = centre + size * (std::cos(angle) * e1 + std::sin(angle) * e2);
    }
    if (k % 2) std::swap(t[1], t[2]);  // either winding: the normal towards or away from the box
    expectMatches(t, h, touching);
  }
}

}  // namespace
}  // namespace cdist::ccd
