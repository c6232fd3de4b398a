// The convex cover of a non-convex mesh (ccd/src/convex_cover.hpp): its parts contain every
// triangle, its bound never exceeds the distance and is at least the hulls' bound, the search
// gives up when told to, degenerate meshes work; and the loops that step on it (rigid and
// robot) still agree with the ground truth.
#include <cdist/ccd/ccd.hpp>
#include <cdist/mesh.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "body_impl.hpp"
#include "convex_cover.hpp"
#include "ground_truth.hpp"
#include "support/mesh_paths.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;

Mesh knot() { return loadMesh(cdist::testing::projectMesh("torus_knot.ply")); }

// A torus of radii (major, minor) about z: non-convex, its hull a filled disc, so a rod through
// its hole overlaps the hull while the surfaces stay apart.
Mesh ring(double major, double minor, int around = 48, int tube = 16) {
  Mesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * kPi * i / around, v = 2 * kPi * j / tube;
      const double r = major + minor * std::cos(v);
      m.vertices.emplace_back(r * std::cos(u), r * std::sin(u), minor * std::sin(v));
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % around) * tube + (j % tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// A flat n × n grid of squares in the plane z = 0, each split into two triangles.
Mesh flatGrid(int n) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.vertices.emplace_back(i / double(n), j / double(n), 0.0);
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

const detail::ConvexCover& coverOf(const Body& body) { return body.impl().cover; }

TEST(ConvexCover, PartCountFollowsTheTriangleCount) {
  EXPECT_EQ(detail::coverPartsFor(0), 1);
  EXPECT_EQ(detail::coverPartsFor(63), 1);
  EXPECT_EQ(detail::coverPartsFor(64), 8);
  EXPECT_EQ(detail::coverPartsFor(1600), 8);
  EXPECT_EQ(detail::coverPartsFor(1601), 16);
  EXPECT_EQ(detail::coverPartsFor(10'000'000), detail::ConvexCover::kMaxParts);
  // Bodies: a non-convex mesh has its parts; convex bodies and closed convex meshes are one
  // part, their hull.
  EXPECT_EQ(coverOf(Body::mesh(knot())).partCount(), 32);
  EXPECT_EQ(coverOf(Body::mesh(ring(1.0, 0.2))).partCount(), 8);
  EXPECT_EQ(coverOf(Body::box(Vec3(1, 2, 3))).partCount(), 1);
  EXPECT_EQ(coverOf(Body::capsule(0.2, 1.0)).partCount(), 1);
  EXPECT_EQ(coverOf(Body::mesh(testing::boxMesh(Vec3(1, 2, 3)))).partCount(), 1);
}

// Every point of every triangle lies in the union of the parts: its distance to the cover is 0.
void expectCoversEveryTriangle(const Mesh& mesh) {
  const Body body = Body::mesh(mesh);
  const Body point = Body::sphere(0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double size = body.boundingRadius();
  for (const auto& t : mesh.triangles) {
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 p = mesh.vertices[t[0]] + a * (mesh.vertices[t[1]] - mesh.vertices[t[0]]) +
                   b * (mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const Pose at{Eigen::Translation3d(p)};
    const detail::CoverGap g = detail::coverGap(coverOf(body), Pose::Identity(), coverOf(point), at, -1.0);
    ASSERT_TRUE(g.complete);
    EXPECT_LE(g.lower, 1e-12 * size) << p.transpose();
  }
}

TEST(ConvexCover, PartsContainEveryTriangle) {
  expectCoversEveryTriangle(knot());
  expectCoversEveryTriangle(ring(1.0, 0.2));
  expectCoversEveryTriangle(flatGrid(12));  // flat parts (hulls of dimension 2)
}

// lower ≤ the bodies' distance (FCL's, tight), and ≥ the hulls' bound (the parts lie in the hull).
void expectLowerBound(const Body& a, const Body& b, double spread, int seed) {
  std::mt19937_64 rng(seed);
  const double inflation = a.inflation() + b.inflation();
  int positive = 0, overlapping_hulls = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose qa = testing::randomPose(rng, spread), qb = testing::randomPose(rng, spread);
    const double exact = testing::fclReferenceDistance(a, qa, b, qb);
    const detail::CoverGap g = detail::coverGap(coverOf(a), qa, coverOf(b), qb, -1.0);
    ASSERT_TRUE(g.complete);
    EXPECT_LE(g.lower - inflation, exact + 1e-9) << k;
    std::uint32_t ha = 0, hb = 0;
    const detail::HullGap hull =
        detail::hullGap(a.impl().hull_points, qa, b.impl().hull_points, qb, Vec3::UnitX(), ha, hb);
    EXPECT_GE(g.lower, hull.lower * (1 - 1e-3) - 1e-9) << k;
    // The closest vertex pair met is a pair of points of the cores (no cylinder here): the
    // bodies are at most that far apart less the inflation radii.
    EXPECT_GE(std::max(0.0, g.vertex_pair - inflation), exact - 1e-9) << k;
    if (hull.lower <= 0 && exact > 0.05) {
      ++overlapping_hulls;
      positive += g.lower - inflation > 0;
    }
  }
  // Where the hulls overlap but the bodies are apart, the cover usually still separates them
  // (what it is for).
  if (overlapping_hulls >= 10) {
    EXPECT_GT(positive, overlapping_hulls / 3) << positive << " of " << overlapping_hulls;
  }
}

TEST(ConvexCover, NeverExceedsTheDistance) {
  std::mt19937_64 rng(3);
  const Body knot_body = Body::mesh(knot());
  expectLowerBound(knot_body, Body::mesh(knot()), 2.5, 11);
  expectLowerBound(knot_body, Body::box(Vec3(1, 2, 0.5)), 2.5, 12);
  expectLowerBound(knot_body, Body::capsule(0.3, 2.0), 2.5, 13);
  expectLowerBound(knot_body, Body::sphere(0.4), 2.5, 14);
  expectLowerBound(Body::mesh(ring(1.0, 0.2)), Body::mesh(testing::jaggedOctahedron(rng, 0.3)), 0.8, 15);
  expectLowerBound(Body::mesh(flatGrid(12)), Body::mesh(ring(0.5, 0.1)), 0.6, 16);
}

TEST(ConvexCover, GivesUpBelowTheThreshold) {
  const Body a = Body::mesh(knot()), b = Body::mesh(ring(1.0, 0.2));
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Pose qa = testing::randomPose(rng, 2.0), qb = testing::randomPose(rng, 2.0);
    const double exact = testing::fclReferenceDistance(a, qa, b, qb);
    // Above the distance it must stop early; far below it, it completes.
    EXPECT_FALSE(detail::coverGap(coverOf(a), qa, coverOf(b), qb, exact + 1e-6).complete) << k;
    EXPECT_TRUE(detail::coverGap(coverOf(a), qa, coverOf(b), qb, -1.0).complete) << k;
  }
}

TEST(ConvexCover, DegenerateMeshes) {
  // Duplicate vertices (every triangle with its own copies) and zero-area triangles on a line.
  Mesh soup;
  const Mesh k = knot();
  for (const auto& t : k.triangles) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (std::uint32_t v : t) soup.vertices.push_back(k.vertices[v]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  Mesh line;
  for (int i = 0; i < 300; ++i) line.vertices.emplace_back(0.01 * i, 0.0, 0.0);
  for (std::uint32_t i = 0; i + 2 < 300; ++i) line.triangles.push_back({i, i + 1, i + 2});
  // Every triangle collapsed onto one point, far from the origin (parts of dimension 0).
  Mesh point;
  for (int i = 0; i < 200; ++i) point.vertices.emplace_back(1e6, -2e6, 3e6);
  for (std::uint32_t i = 0; i + 2 < 200; ++i) point.triangles.push_back({i, i + 1, i + 2});
  const Body soup_body = Body::mesh(soup), line_body = Body::mesh(line), point_body = Body::mesh(point);
  EXPECT_EQ(coverOf(soup_body).partCount(), 32);
  EXPECT_EQ(coverOf(line_body).partCount(), 8);
  expectLowerBound(soup_body, Body::box(Vec3(1, 2, 0.5)), 2.5, 17);
  expectLowerBound(line_body, Body::mesh(ring(0.5, 0.1)), 1.0, 18);
  const Pose far = Pose(Eigen::Translation3d(Vec3(1e6 + 0.5, -2e6, 3e6)));
  const detail::CoverGap g = detail::coverGap(coverOf(point_body), Pose::Identity(), coverOf(Body::sphere(0.1)), far, -1.0);
  ASSERT_TRUE(g.complete);
  EXPECT_NEAR(g.lower, 0.5, 1e-6);
  EXPECT_NEAR(g.vertex_pair, 0.5, 1e-6);
}

// The rigid loop against the ground truth on pairs whose hulls overlap while the surfaces are
// apart: the cover level must take part, and every answer must still be right.
struct Case {
  Body body;
  truth::TruthBody truth;
};

int checkRigidLoop(const Case& a, const Case& b, double spread, double speed, int count, int seed) {
  const CcdChecker checker(a.body, b.body);
  std::mt19937_64 rng(seed);
  int cover_calls = 0, hits = 0;
  for (int k = 0; k < count; ++k) {
    const Pose qa = testing::randomPose(rng, spread), qb = testing::randomPose(rng, 0.1);
    const Vec3 c = qa.translation() + testing::randomVec(rng, 0.2), v = testing::randomVec(rng, 0.3),
               w = testing::randomVec(rng, speed);
    truth::TruthScene ts;
    ts.a = a.truth, ts.a.pose = qa, ts.a.motion = truth::linearAngularMotion(c, v, w);
    ts.b = b.truth, ts.b.pose = qb, ts.b.motion = truth::staticMotion();
    bool contact0 = false;
    truth::separationAt(ts, 0.0, &contact0);
    if (contact0) continue;
    const truth::TruthResult tr = truth::groundTruth(ts);
    CcdOptions o;
    o.tolerance = 1e-4;
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      o.bound = kind;
      const CcdResult r = checker.query(Motion::linearAngular(qa, c, v, w), Motion::stationary(qb), o);
      cover_calls += r.cover_calls;
      EXPECT_NE(r.status, CcdStatus::Unresolved) << k;
      if (tr.collides) {
        EXPECT_TRUE(r.collides) << k;
        if (r.collides) {
          EXPECT_LE(r.toc, tr.toc_hi) << k;
        }
      } else {
        EXPECT_FALSE(r.collides) << k;
      }
      if (r.collides) {
        EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << k;
      }
    }
    hits += tr.collides;
  }
  EXPECT_GT(hits, 0);
  EXPECT_LT(hits, count);
  return cover_calls;
}

TEST(ConvexCoverLoop, KnotAgainstKnotAgreesWithTheGroundTruth) {
  const Mesh k = knot();
  const Case a{Body::mesh(k), truth::meshBody(k)}, b{Body::mesh(k), truth::meshBody(k)};
  EXPECT_GT(checkRigidLoop(a, b, 2.5, 2.0, 40, 21), 0);
}

TEST(ConvexCoverLoop, JaggedBodyThroughARingAgreesWithTheGroundTruth) {
  std::mt19937_64 rng(9);
  const Mesh r = ring(1.0, 0.2), j = testing::jaggedOctahedron(rng, 0.35);
  const Case a{Body::mesh(j), truth::meshBody(j)}, b{Body::mesh(r), truth::meshBody(r)};
  EXPECT_GT(checkRigidLoop(a, b, 0.4, 6.0, 60, 22), 0);
}

TEST(ConvexCoverLoop, CapsuleAndBoxAgainstAKnotAgreeWithTheGroundTruth) {
  const Mesh k = knot();
  const Case knot_case{Body::mesh(k), truth::meshBody(k)};
  EXPECT_GT(checkRigidLoop({Body::capsule(0.2, 2.0), truth::capsuleBody(0.2, 2.0)}, knot_case, 1.5, 4.0, 30, 23), 0);
  EXPECT_GT(checkRigidLoop({Body::box(Vec3(0.3, 0.3, 2.5)), truth::boxBody(Vec3(0.3, 0.3, 2.5))}, knot_case, 1.5, 4.0,
                           30, 24),
            0);
}

// A cylinder's cover vertices are corners of its circumscribed prism, not its points; the
// share test then measures the other body's vertex against the cylinder itself. Either order.
TEST(ConvexCoverLoop, CylinderAgainstAKnotAgreesWithTheGroundTruth) {
  const Mesh k = knot();
  const Case knot_case{Body::mesh(k), truth::meshBody(k)};
  const Case cylinder{Body::cylinder(0.2, 2.0), truth::cylinderBody(0.2, 2.0)};
  EXPECT_GT(checkRigidLoop(cylinder, knot_case, 1.5, 4.0, 24, 25), 0);
  EXPECT_GT(checkRigidLoop(knot_case, cylinder, 1.5, 4.0, 24, 26), 0);
}

}  // namespace
}  // namespace cdist::ccd
