// Distances of placed bodies (CcdChecker::separation, ccd/src/distance.cpp). For every pair
// of shapes and random poses: lower ≤ upper, the lower bound never exceeds an independent
// reference (brute force over all triangles with exact closest points, or FCL's own distance
// for solid primitives, or the minimum over dense surface samples), the computed distance
// matches the reference, and the witness points are that far apart. Also: a mesh inside a
// solid box is in contact; a sphere inside a closed mesh is not (meshes are surfaces).
#include <cdist/ccd/ccd.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

#include "body_impl.hpp"
#include "closest_points.hpp"
#include "distance.hpp"
#include "hull_gap.hpp"
#include "mesh_mesh_distance.hpp"
#include "mesh_traversal.hpp"
#include "support/mesh_paths.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::randomPose;


Mesh knot() { return loadMesh(cdist::testing::projectMesh("torus_knot.ply")); }

void checkPair(const Body& a, const Body& b, int trials, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const CcdChecker checker(a, b);
  int separated = 0;
  for (int i = 0; i < trials; ++i) {
    const Pose qa = randomPose(rng, spread), qb = randomPose(rng, spread);
    const Separation s = checker.separation(qa, qb);
    double reference;
    const bool round_b = b.kind() == ShapeKind::Sphere || b.kind() == ShapeKind::Capsule;
    if (a.kind() == ShapeKind::Mesh && round_b) reference = testing::bruteMeshRound(a, qa, b, qb);
    else reference = testing::fclReferenceDistance(a, qa, b, qb);
    ASSERT_LE(s.lower, s.upper);
    EXPECT_LE(s.lower, reference + 1e-12) << i;
    EXPECT_NEAR(s.upper, reference, 1e-7 * (1 + reference)) << i;
    if (s.upper > 0) {
      ++separated;
      EXPECT_NEAR((s.point_a - s.point_b).norm(), s.upper, 1e-7 * (1 + s.upper)) << i;
      EXPECT_GE(s.lower, s.upper - 1e-5 * (1 + s.upper)) << i;  // the lower bound is tight
      // The witnesses are points of the bodies (world frame); the mesh–cylinder path used to
      // give GJK's points in the cylinder's own frame.
      EXPECT_LE(detail::pointToBody(a.impl(), qa, s.point_a), 1e-7 * (1 + s.upper)) << i;
      EXPECT_LE(detail::pointToBody(b.impl(), qb, s.point_b), 1e-7 * (1 + s.upper)) << i;
    }
  }
  EXPECT_GT(separated, trials / 4);  // the poses exercise separated pairs
}

TEST(Distance, MeshSphereByOwnTraversal) { checkPair(Body::mesh(knot()), Body::sphere(0.4), 30, 2.0, 21); }
TEST(Distance, MeshCapsuleByOwnTraversal) { checkPair(Body::mesh(knot()), Body::capsule(0.3, 2.5), 30, 2.0, 22); }
TEST(Distance, MeshBoxByOwnTraversal) { checkPair(Body::mesh(knot()), Body::box(Vec3(1, 2, 0.5)), 50, 2.5, 23); }
TEST(Distance, MeshCylinderByOwnTraversal) { checkPair(Body::mesh(knot()), Body::cylinder(0.5, 1.5), 60, 2.5, 24); }
TEST(Distance, MeshMesh) {
  std::mt19937_64 rng(5);
  checkPair(Body::mesh(knot()), Body::mesh(testing::jaggedOctahedron(rng, 1.0)), 50, 2.5, 25);
}
// A DistanceHint (the previous call's closest triangles) changes the work, not the answer:
// along a continuous motion (as the loop uses it), with hints left over from elsewhere
// (stale or out of range), and when the hinted triangles touch.
void checkHintKeepsAnswers(const Body& a, const Body& b, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const detail::PairDistance distance(a, b);
  ASSERT_TRUE(distance.path() != detail::DistancePath::ShapeShapeFcl);
  int hinted = 0, touching = 0;
  for (int path = 0; path < 12; ++path) {
    const Motion ma = testing::randomMotion(rng, 6.0, path), mb = testing::randomMotion(rng, 3.0, path + 1);
    detail::DistanceHint hint;
    if (path % 3 == 1) hint = {int(rng() % 100000), int(rng() % 7)};  // whatever a stale hint holds
    for (int k = 0; k <= 40; ++k) {
      const Pose qa = ma.poseAt(k / 40.0), qb = mb.poseAt(k / 40.0);
      const Separation cold = distance(qa, qb, false);
      const bool had_hint = hint.triangle_a >= 0 || hint.triangle_b >= 0;
      const Separation warm = distance(qa, qb, false, &hint);
      hinted += had_hint;
      touching += cold.upper == 0;
      ASSERT_NEAR(warm.upper, cold.upper, 1e-12 * (1 + cold.upper)) << "path " << path << " step " << k;
      ASSERT_NEAR(warm.lower, cold.lower, 1e-12 * (1 + cold.upper));
      if (warm.upper > 0) {
        ASSERT_NEAR((warm.point_a - warm.point_b).norm(), warm.upper, 1e-9 * (1 + warm.upper));
      }
      // The answer's triangles (of each mesh: a primitive has none), for the next call.
      const bool triangles_a = a.kind() == ShapeKind::Mesh;
      const bool triangles_b = b.kind() == ShapeKind::Mesh;
      ASSERT_TRUE(!triangles_a || hint.triangle_a >= 0);
      ASSERT_TRUE(!triangles_b || hint.triangle_b >= 0);
    }
  }
  EXPECT_GT(hinted, 400);
  EXPECT_GT(touching, 0);  // some steps overlap: the hinted pair may touch
}
TEST(Distance, HintOfClosestTrianglesKeepsMeshMeshAnswers) {
  std::mt19937_64 rng(31);
  checkHintKeepsAnswers(Body::mesh(knot()), Body::mesh(testing::jaggedOctahedron(rng, 1.0)), 32);
}
TEST(Distance, HintOfClosestTrianglesKeepsMeshBoxAnswers) {
  checkHintKeepsAnswers(Body::mesh(knot()), Body::box(Vec3(1, 2, 0.5)), 33);
}
TEST(Distance, HintOfClosestTriangleKeepsMeshRoundAnswers) {
  checkHintKeepsAnswers(Body::mesh(knot()), Body::capsule(0.3, 2.0), 34);
  checkHintKeepsAnswers(Body::sphere(0.5), Body::mesh(knot()), 35);  // the mesh as body B
}
TEST(Distance, HintOfClosestTriangleKeepsMeshCylinderAnswers) {
  checkHintKeepsAnswers(Body::mesh(knot()), Body::cylinder(0.3, 2.0), 36);
  checkHintKeepsAnswers(Body::cylinder(0.5, 0.4), Body::mesh(knot()), 37);  // the mesh as body B
}
// The mesh–cylinder traversal against FCL's own mesh–shape distance (every triangle GJK'd),
// including a flat cylinder (a disc) and poses where they intersect.
// Far apart, FCL's GJK distance between the cylinder and a triangle was up to 7e-6 of itself
// too long (an audit: 0.07 at 1e4), far beyond the 1e-7 margin the lower bound was allowed: the
// lower bound is now the support gap along GJK's direction. No vertex of the mesh may be nearer
// to the cylinder than it (the nearest vertex's distance is a real distance, at least the true one).
TEST(Distance, MeshCylinderLowerBoundHoldsFarApart) {
  const Body mesh = Body::mesh(knot()), cylinder = Body::cylinder(0.3, 1.2);
  for (const auto& checker : {CcdChecker(mesh, cylinder), CcdChecker(cylinder, mesh)}) {
    const bool mesh_first = checker.a().kind() == ShapeKind::Mesh;
    std::mt19937_64 rng(7);
    for (double apart : {1e2, 1e3, 1e4, 1e5}) {
      for (int trial = 0; trial < 20; ++trial) {
        const Pose qm = Pose(Eigen::Translation3d(testing::randomVec(rng).normalized() * apart)) *
                        Pose(Eigen::Quaterniond::UnitRandom());
        const Pose qc(Eigen::Quaterniond::UnitRandom());
        const Separation s = mesh_first ? checker.separation(qm, qc) : checker.separation(qc, qm);
        double nearest_vertex = 1e300;
        for (const Vec3& v : mesh.triangleMesh().vertices)
          nearest_vertex = std::min(nearest_vertex, detail::pointToBody(cylinder.impl(), qc, qm * v));
        EXPECT_LE(s.lower, nearest_vertex) << apart << " " << trial;
        EXPECT_GE(s.lower, nearest_vertex - 1e-6 * apart) << apart << " " << trial;  // and tight
      }
    }
  }
}

// Two triangles of size 1e-4 or 1e-6 (a model in metres with sub-millimetre triangles), as
// one-triangle meshes, a few sizes apart: their distance equals that of the same scene scaled
// up to size 1 (where FCL's triangle distance is accurate) divided by the scale. FCL's own
// triangle distance skips its vertex–face tests below |cross|² = 1e-15 and was too long for
// about 4.5 % of such pairs, by up to 3×.
TEST(Distance, MeshMeshDistanceIsExactForTinyTriangles) {
  std::mt19937_64 rng(23);
  int cases = 0;
  for (double size : {1e-4, 1e-6}) {
    for (int k = 0; k < 300; ++k) {
      Mesh ta, tb;
      for (int i = 0; i < 3; ++i) ta.vertices.push_back(testing::randomVec(rng, size));
      for (int i = 0; i < 3; ++i) tb.vertices.push_back(testing::randomVec(rng, size) + testing::randomVec(rng, 2 * size));
      ta.triangles = {{0, 1, 2}};
      tb.triangles = {{0, 1, 2}};
      const double up = 1.0 / size;
      const CcdChecker tiny(Body::mesh(ta), Body::mesh(tb)), scaled(Body::mesh(ta, up), Body::mesh(tb, up));
      const Pose qa = testing::randomPose(rng, size), qb = testing::randomPose(rng, size);
      Pose qa_up = qa, qb_up = qb;
      qa_up.translation() *= up, qb_up.translation() *= up;
      const double reference = testing::fclReferenceDistance(scaled.a(), qa_up, scaled.b(), qb_up) * size;
      const Separation s = tiny.separation(qa, qb);
      EXPECT_NEAR(s.upper, reference, 1e-9 * size) << "size " << size << " case " << k;
      EXPECT_LE(s.lower, reference + 1e-12 * size);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 600);
}

// cdist's closed-form triangle distance against FCL's at unit size, where FCL's is accurate
// for random pairs (their edges are seldom nearly parallel): 2,000 pairs, apart and crossing;
// the closest points are on the triangles and as far apart as the distance.
TEST(Distance, ExactTriangleDistanceAgreesWithFclAtUnitSize) {
  std::mt19937_64 rng(29);
  int crossing = 0;
  for (int k = 0; k < 2000; ++k) {
    Vec3 x[3], y[3];
    for (Vec3& v : x) v = testing::randomVec(rng);
    const Vec3 shift = testing::randomVec(rng, k % 2 ? 0.2 : 2.0);
    for (Vec3& v : y) v = testing::randomVec(rng) + shift;
    Vec3 p, q, fp, fq;
    const double d = detail::triangleDistance(x, y, p, q);
    const double f = fcl::detail::TriangleDistance<double>::triDistance(x[0], x[1], x[2], y[0], y[1], y[2], fp, fq);
    EXPECT_NEAR(d, f, 1e-12) << k;
    EXPECT_NEAR((p - q).norm(), d, 1e-12) << k;
    EXPECT_LT((detail::closestOnTriangle(p, x[0], x[1], x[2]) - p).norm(), 1e-12) << k;
    EXPECT_LT((detail::closestOnTriangle(q, y[0], y[1], y[2]) - q).norm(), 1e-12) << k;
    crossing += d < 1e-12;
  }
  EXPECT_GT(crossing, 100);
}

// Two cube meshes of side 5e4 meeting ridge to ridge, their ridges 3e-8 rad apart (an audit's
// scene): FCL's PQP leaf lost about 3e-9 of the coordinates on the nearly parallel edges and
// measured 1.3e-4 where the cubes are 1e-5 apart, so a query sliding them 6e-5 into each other
// was "free". The distance is exact to the margin, and the loop finds the contact.
TEST(Distance, NearlyParallelRidgesOfLargeCubesAreMeasuredExactly) {
  const double side = 5e4, h = side / std::sqrt(2.0);
  const Body cube = Body::mesh(testing::boxMesh(Vec3(side, side, side)));
  const CcdChecker checker(cube, cube);
  const Pose qa(Eigen::AngleAxisd(testing::kPi / 4, Vec3::UnitX()));
  const Eigen::Matrix3d turned = Eigen::AngleAxisd(3e-8, Vec3::UnitZ()).toRotationMatrix() * qa.linear();
  for (double gap : {1e-6, 1e-5, 3e-5, 1e-4, 3e-4}) {
    Pose qb = Pose::Identity();
    qb.linear() = turned;
    qb.translation() = Vec3(0.3 * side, 0, 2 * h + gap);
    const Separation s = checker.separation(qa, qb);
    // The true distance: the ridges' gap along z less what the tilt 3e-8 lowers B's ridge by
    // over the overlap (below 1e-11 here), to the pose's rounding.
    const double margin = checker.distanceMargin(qa, qb);
    EXPECT_LE(s.lower, gap + margin) << gap;
    EXPECT_GE(s.upper, gap - 2 * margin) << gap;
    EXPECT_LE(s.upper, gap + 2 * margin) << gap;
  }
  // B comes down 7e-5 from 1e-5 above: the ridges touch at τ = 1/7.
  Pose start = Pose::Identity();
  start.linear() = turned;
  start.translation() = Vec3(0.3 * side, 0, 2 * h + 1e-5);
  const CcdResult r = checker.query(Motion::stationary(qa),
                                    Motion::linearAngular(start, start.translation(), Vec3(0, 0, -7e-5), Vec3::Zero()));
  EXPECT_TRUE(r.collides);
  EXPECT_LE(r.toc, 1.0 / 7 + 1e-9);
}

// A cylinder standing, tilted or turned at random, 1.5e-4 … 1e-3 over bumpy ground: GJK
// converges slowly face to face, and its direction alone left a certified lower bound of 0 for
// such a triangle (the loop then stopped, unresolved, 2.7e-4 above the ground). The support gaps
// along the triangle's normal keep the bound within a tenth of the distance.
TEST(Distance, MeshCylinderLowerBoundIsTightWithAFlatEndOverTheGround) {
  const Body ground = Body::mesh(testing::bumpyGround(16, 2.5, 0.06)), cylinder = Body::cylinder(0.15, 0.3);
  const CcdChecker checker(cylinder, ground), swapped(ground, cylinder);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases = 0;
  for (int k = 0; k < 400; ++k) {
    const double tilt = k % 2 ? 0.0 : 0.3 * u(rng), gap = 1.5e-4 * std::pow(10.0, 0.8 * (0.5 + 0.5 * u(rng)));
    const Eigen::Quaterniond turn = k % 4 == 3 ? Eigen::Quaterniond::UnitRandom()
                                               : Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Vec3(u(rng), u(rng), 0).normalized()));
    Pose start = Pose(Eigen::Translation3d(0.8 * u(rng), 0.8 * u(rng), 0.5)) * Pose(turn);
    start = testing::placedAbove(cylinder, ground, start, gap);
    const double truth = testing::fclReferenceDistance(cylinder, start, ground, Pose::Identity());
    for (const Separation& s : {checker.separation(start, Pose::Identity()), swapped.separation(Pose::Identity(), start)}) {
      EXPECT_LE(s.lower, truth + 1e-12) << k;
      EXPECT_GE(s.lower, 0.9 * truth) << k << " gap " << gap << " tilt " << tilt;
    }
    ++cases;
  }
  EXPECT_EQ(cases, 400);
  // The pose at which the loop stopped: a cylinder over the same ground, 2.7e-4 from it.
  const Pose stopped = Pose(Eigen::Translation3d(0.25907784381483046, 0.51863843409127641, 0.17855940907339685)) *
                       Pose(Eigen::Quaterniond(0.55294298800329578, -0.76533726019163406, 0.030914713075614397,
                                               0.32795916010351445).normalized());
  const double truth = testing::fclReferenceDistance(cylinder, stopped, ground, Pose::Identity());
  EXPECT_GT(truth, 2e-4);
  for (const Separation& s : {checker.separation(stopped, Pose::Identity()), swapped.separation(Pose::Identity(), stopped)}) {
    EXPECT_LE(s.lower, truth + 1e-12);
    EXPECT_GE(s.lower, 0.9 * truth);
  }
}

// A flat square of ground whose vertices lie 1e5 from the mesh's own origin (a map tile in
// world coordinates), and a tilted cylinder 1e-6 … 1e-3 above it. GJK's tolerance was
// relative to the scene's extent (1e-4 here): GJK stopped as "inside" on every such pair, and
// FCL's shapeTriangleDistance then reports nothing, which the traversal took as distance 0,
// a false contact. Each triangle is now measured about the cylinder's centre with a
// tolerance relative to the pair, and GJK's points are kept whatever its status. The
// distance is known in closed form: the cylinder's lowest point over the plane.
TEST(Distance, ACylinderOverGroundFarFromTheMeshOriginIsNotInContact) {
  const double far = 1e5, radius = 0.15, half = 0.3;
  Mesh tile;
  for (const auto& [x, y] : {std::pair{-2.0, -2.0}, {2.0, -2.0}, {2.0, 2.0}, {-2.0, 2.0}})
    tile.vertices.emplace_back(far + x, y, 0.0);
  tile.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Body ground = Body::mesh(tile), cylinder = Body::cylinder(radius, 2 * half);
  const CcdChecker checker(cylinder, ground), swapped(ground, cylinder);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double gap = std::pow(10.0, -6.0 + 1.5 * (1.0 + u(rng)));
    const double tilt = k % 3 == 0 ? 0.0 : k % 3 == 1 ? 1e-7 * u(rng) : 1.5 * u(rng);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(tilt, Vec3(u(rng), u(rng), 0).normalized()).toRotationMatrix();
    const Vec3 axis = turn.col(2);
    const double lowest = std::abs(axis.z()) * half + radius * std::hypot(axis.x(), axis.y());
    Pose at = Pose::Identity();
    at.linear() = turn;
    at.translation() = Vec3(far + 0.5 * u(rng), 0.5 * u(rng), lowest + gap);
    for (const Separation& s : {checker.separation(at, Pose::Identity()), swapped.separation(Pose::Identity(), at)}) {
      EXPECT_LE(s.lower, gap * (1 + 1e-6) + 1e-10) << k;
      EXPECT_GE(s.upper, gap * (1 - 1e-6) - 1e-10) << k << " gap " << gap << " tilt " << tilt;
      EXPECT_LE(s.upper, 2 * gap + 1e-9) << k;
    }
  }
}

// GJK given a single iteration gives up on nearly every triangle: the traversal must then
// neither claim a contact where the shapes are apart (FCL's shapeTriangleDistance reports
// nothing then, and the traversal took distance 0), nor a lower bound above the distance, nor
// an upper one below it.
TEST(Distance, MeshCylinderBoundsHoldWhereGjkGivesUp) {
  const Body ground = Body::mesh(testing::bumpyGround(16, 2.5, 0.06)), cylinder = Body::cylinder(0.15, 0.3);
  const BvhModel& bvh = *ground.impl().triangles;
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int apart = 0;
  for (int k = 0; k < 200; ++k) {
    Pose start = Pose(Eigen::Translation3d(0.8 * u(rng), 0.8 * u(rng), 0.5)) * Pose(Eigen::Quaterniond::UnitRandom());
    start = testing::placedAbove(cylinder, ground, start, std::pow(10.0, -4.0 + 2.0 * (0.5 + 0.5 * u(rng))));
    const double truth = testing::fclReferenceDistance(cylinder, start, ground, Pose::Identity());
    detail::CylinderQuery query{&bvh, static_cast<const fcl::Cylinder<double>*>(cylinder.fclGeometry().get()),
                                start, start * Vec3(0, 0, -0.15), start * Vec3(0, 0, 0.15), 0.15, 1e-9, 1};
    detail::search(query, bvh);
    EXPECT_LE(query.lower, truth + 1e-12) << k;
    EXPECT_GE(query.best, truth * (1 - 1e-9)) << k;
    if (query.lower > 0) ++apart;
  }
  EXPECT_GT(apart, 100);
}

// Boxes stacked face to face, 0 … 1e-6 apart, far from the origin and turned: FCL's GJK may
// find them overlapping where its collision tests do not, which left no certified distance
// (upper = ∞). The pair then takes its hulls' GJK (a cylinder's prism), whose bounds are exact
// support values: a finite upper bound, and a lower one below it.
TEST(Distance, TouchingConvexPrimitivesAlwaysGetACertifiedDistance) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const std::pair<Body, Body> pairs[] = {{Body::box(Vec3(1, 1, 1)), Body::box(Vec3(2, 0.5, 1))},
                                         {Body::box(Vec3(1, 1, 1)), Body::capsule(0.25, 1.0)},
                                         {Body::sphere(0.5), Body::box(Vec3(1, 1, 1))},
                                         {Body::box(Vec3(1, 1, 1)), Body::cylinder(0.3, 0.5)}};
  int cases = 0;
  for (const auto& [a, b] : pairs) {
    const CcdChecker checker(a, b);
    const Vec3 size = b.parameters();  // B's extent along z: half a box side, a capsule's or cylinder's half length (+ r)
    const double reach_b = b.kind() == ShapeKind::Box ? 0.5 * size.z()
                                                      : 0.5 * size.y() + (b.kind() == ShapeKind::Capsule ? size.x() : 0.0);
    // (A cylinder's prism may put the upper bound's points up to 0.12 % of its radius out.)
    const double excess = b.kind() == ShapeKind::Cylinder ? 1.3e-3 * 0.3 : 0.0;
    for (double offset : {0.0, 1e4, 1e6}) {
      for (int trial = 0; trial < 40; ++trial) {
        const double gap = trial % 4 == 0 ? 0.0 : 1e-6 * u01(rng);
        const Pose g = Pose(Eigen::Translation3d(testing::randomVec(rng).normalized() * offset)) *
                       Pose(Eigen::Quaterniond::UnitRandom());
        const Pose qa = g, qb = g * testing::at(0.1 * u01(rng), 0.1 * u01(rng), 0.5 + reach_b + gap);
        const Separation s = checker.separation(qa, qb);
        const double margin = checker.distanceMargin(qa, qb);
        ASSERT_TRUE(std::isfinite(s.upper)) << offset << " " << trial << " gap " << gap;
        EXPECT_LE(s.lower, gap + margin) << offset << " " << trial;
        // (FCL's collision test takes primitives within its GJK tolerance, 1e-6, for touching.)
        EXPECT_GE(s.upper, gap - 1e-6 - margin) << offset << " " << trial;
        EXPECT_LE(s.upper, gap + 1e-6 + excess + margin) << offset << " " << trial;
        // The placement is face to face: 1e-3 further apart, that is the distance.
        const Separation apart = checker.separation(qa, qb * testing::at(0, 0, 1e-3));
        EXPECT_NEAR(apart.upper, gap + 1e-3, 1e-6 + excess) << offset << " " << trial;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 4 * 3 * 40);
}

TEST(Distance, MeshCylinderAgreesWithFclMeshShapeDistance) {
  for (const Body& cylinder : {Body::cylinder(0.5, 1.5), Body::cylinder(0.8, 0.0), Body::cylinder(0.05, 4.0)}) {
    const Body mesh = Body::mesh(knot());
    const detail::PairDistance distance(mesh, cylinder);
    ASSERT_EQ(distance.path(), detail::DistancePath::MeshCylinder);
    std::mt19937_64 rng(41);
    int intersecting = 0;
    for (int i = 0; i < 60; ++i) {
      const Pose qa = randomPose(rng, 1.5), qb = randomPose(rng, 1.5);
      const double reference = testing::fclReferenceDistance(mesh, qa, cylinder, qb);
      const Separation s = distance(qa, qb, false);
      EXPECT_NEAR(s.upper, reference, 1e-7 * (1 + reference)) << i;
      EXPECT_LE(s.lower, reference + 1e-12) << i;
      intersecting += reference == 0;
    }
    EXPECT_GT(intersecting, 0);
  }
}
TEST(Distance, PrimitivePairs) {
  const std::vector<Body> shapes = {Body::box(Vec3(1, 0.3, 2)), Body::sphere(0.5), Body::capsule(0.2, 1.0),
                                    Body::cylinder(0.4, 0.9)};
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j) checkPair(shapes[i], shapes[j], 80, 1.5, 100 + 10 * i + j);
}

TEST(Distance, RoundBodyFirstWorksAsWell) {
  // The mesh as body B (the checker swaps internally).
  std::mt19937_64 rng(26);
  const Body mesh = Body::mesh(knot()), capsule = Body::capsule(0.3, 2.0);
  const CcdChecker forward(mesh, capsule), backward(capsule, mesh);
  for (int i = 0; i < 50; ++i) {
    const Pose qa = randomPose(rng, 2.0), qb = randomPose(rng, 2.0);
    const Separation f = forward.separation(qa, qb), b = backward.separation(qb, qa);
    EXPECT_NEAR(f.upper, b.upper, 1e-12);
    EXPECT_LT((f.point_a - b.point_b).norm(), 1e-9);
  }
}

// The segment–rectangle distance of the capsule and cylinder traversals' node bounds against
// the rectangle as two triangles: random segments, segments crossing the rectangle's plane,
// lying in it, parallel to it, and points; flat and line-like rectangles.
TEST(ClosestPoints, SegmentRectangleEqualsItsTwoTriangles) {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double l0 = k % 13 == 0 ? 0.0 : 2 * u(rng), l1 = k % 17 == 0 ? 0.0 : 2 * u(rng);
    Vec3 p(2 * n(rng), 2 * n(rng), n(rng)), q(2 * n(rng), 2 * n(rng), n(rng));
    if (k % 5 == 0) p.z() = q.z() = 0.0;         // in the plane
    if (k % 7 == 0) q.z() = p.z();               // parallel to it
    if (k % 11 == 0) q = p;                      // a point
    if (k % 3 == 0) p.z() = std::abs(p.z()), q.z() = -std::abs(q.z());  // crossing it
    const Vec3 c0(0, 0, 0), c1(l0, 0, 0), c2(l0, l1, 0), c3(0, l1, 0);
    Vec3 cs, ct;
    const double two_triangles =
        std::min(detail::segmentTriangle(p, q, c0, c1, c2, cs, ct), detail::segmentTriangle(p, q, c0, c2, c3, cs, ct));
    ASSERT_NEAR(detail::segmentRectangle(p, q, l0, l1), two_triangles, 1e-12 * (1 + two_triangles))
        << k << ": " << p.transpose() << " | " << q.transpose() << " | " << l0 << " " << l1;
  }
}

// Slivers: triangles whose height is 1e-3 … 1e-16 of their longest edge (the last ones
// collinear to rounding, as STL exports and T-junction repairs leave them), each in the plane
// z = 0, turned and moved by a random pose. Reference: the same point in the triangle's own
// plane, long double: the distance in z and, in the plane, 0 inside or the nearest edge.
// Ericson's regions were off by up to the whole triangle from sin 1e-13 on (a sphere on an
// edge of such a triangle was "free").
TEST(ClosestPoints, SliversAreMeasuredToRoundingOfTheirSize) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  using Ld = long double;
  auto segment2 = [](Ld px, Ld py, Ld ux, Ld uy, Ld vx, Ld vy) {
    const Ld ex = vx - ux, ey = vy - uy, len = ex * ex + ey * ey;
    const Ld s = len > 0 ? std::clamp(((px - ux) * ex + (py - uy) * ey) / len, Ld(0), Ld(1)) : Ld(0);
    const Ld dx = px - ux - s * ex, dy = py - uy - s * ey;
    return dx * dx + dy * dy;
  };
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double height = std::pow(10.0, -3.0 - 13.0 * (0.5 + 0.5 * u(rng))), foot = 0.5 + 0.5 * u(rng);
    const Vec3 flat[3] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(foot, height, 0)};
    const Vec3 p_flat(0.5 + 0.7 * u(rng), 1e-3 * u(rng), std::pow(10.0, -4.0 * (0.5 + 0.5 * u(rng))) * u(rng));
    Pose pose = randomPose(rng, 3.0);
    Vec3 t[3];
    for (int i = 0; i < 3; ++i) t[i] = pose * flat[i];
    const Vec3 p = pose * p_flat;
    // The reference of the placed points (placing rounds them; their own plane is kept).
    Vec3 back[3];
    for (int i = 0; i < 3; ++i) back[i] = pose.inverse(Eigen::Isometry) * t[i];
    const Vec3 pb = pose.inverse(Eigen::Isometry) * p;
    const Ld px = pb.x(), py = pb.y(), pz = pb.z();
    const Ld x0 = back[0].x(), y0 = back[0].y(), x1 = back[1].x(), y1 = back[1].y(), x2 = back[2].x(), y2 = back[2].y();
    auto side = [&](Ld ax, Ld ay, Ld bx, Ld by) { return (bx - ax) * (py - ay) - (by - ay) * (px - ax); };
    const Ld s0 = side(x0, y0, x1, y1), s1 = side(x1, y1, x2, y2), s2 = side(x2, y2, x0, y0);
    const bool inside = (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
    const Ld in_plane = inside ? Ld(0)
                               : std::min({segment2(px, py, x0, y0, x1, y1), segment2(px, py, x1, y1, x2, y2),
                                           segment2(px, py, x2, y2, x0, y0)});
    const double reference = static_cast<double>(std::sqrt(in_plane + pz * pz));
    const double measured = (p - detail::closestOnTriangle(p, t[0], t[1], t[2])).norm();
    // Placing and bringing back round the corners by ~1e-16 of the pose's offset (3).
    EXPECT_NEAR(measured, reference, 1e-14) << k << " height " << height;
    worst = std::max(worst, std::abs(measured - reference));
  }
  std::printf("largest difference %.3g\n", worst);
}

// The auditor's two cases: a sphere whose centre lies on an edge of a collinear-to-rounding
// triangle, and a box crossed by such a triangle (its computed normal is rounding, so the
// triangle's plane through one corner is not where its other corners are). Both touch.
TEST(Distance, ASliverThroughTheBodyTouchesIt) {
  {
    const Vec3 a(0.1, 0.2, 0.3), b(0.7, -0.4, 1.1), c = a + 0.2 * (b - a);
    Mesh sliver;
    sliver.vertices = {a, b, c};
    sliver.triangles = {{0, 1, 2}};
    const CcdChecker checker(Body::mesh(sliver), Body::sphere(0.05));
    const Pose on_edge(Eigen::Translation3d(a + 0.65 * (b - a)));
    EXPECT_EQ(checker.separation(Pose::Identity(), on_edge).upper, 0.0);
    EXPECT_EQ(checker.query(Motion::stationary(Pose::Identity()), Motion::stationary(on_edge)).status,
              CcdStatus::InitialContact);
  }
  {
    const Vec3 a(-0.006, -0.9, 0.195), b(-0.018, 0.9, 0.186), c = a + 0.537 * (b - a);
    Mesh mesh;
    mesh.vertices = {a, b, c, Vec3(0.21, -0.05, -0.2), Vec3(0.21, 0.05, -0.2), Vec3(0.21, 0.0, -0.1)};
    mesh.triangles = {{0, 1, 2}, {3, 4, 5}};  // the second triangle 0.01 from the box
    const CcdChecker checker(Body::mesh(mesh), Body::box(Vec3(0.4, 0.3, 0.5)));
    EXPECT_EQ(checker.separation(Pose::Identity(), Pose::Identity()).upper, 0.0);
    EXPECT_EQ(checker.query(Motion::stationary(Pose::Identity()), Motion::stationary(Pose::Identity())).status,
              CcdStatus::InitialContact);
    // Warm from a query whose closest triangle was the other one.
    CcdWarmStart warm;
    checker.query(Motion::stationary(Pose::Identity()), Motion::stationary(Pose(Eigen::Translation3d(0, 0, -0.1))),
                  CcdOptions(), warm);
    EXPECT_EQ(checker.query(Motion::stationary(Pose::Identity()), Motion::stationary(Pose::Identity()), CcdOptions(), warm)
                  .status,
              CcdStatus::InitialContact);
  }
}

TEST(Distance, MeshInsideASolidBoxTouchesIt) {
  std::mt19937_64 rng(27);
  const CcdChecker checker(Body::mesh(testing::jaggedOctahedron(rng, 0.2)), Body::box(Vec3(3, 3, 3)));
  const Separation s = checker.separation(Pose::Identity(), Pose::Identity());
  EXPECT_EQ(s.upper, 0.0);
  EXPECT_EQ(s.lower, 0.0);
}

// A vertex that no triangle uses is still a point of the body: inside the box, it touches it,
// although every triangle is far from the box.
TEST(Distance, ALooseMeshVertexInsideASolidBoxTouchesIt) {
  Mesh m = testing::boxMesh(Vec3(1, 1, 1));
  for (Vec3& v : m.vertices) v += Vec3(5, 0, 0);
  m.vertices.push_back(Vec3(0.1, 0.2, -0.1));  // used by no triangle
  const CcdChecker checker(Body::mesh(m), Body::box(Vec3(1, 1, 1)));
  EXPECT_EQ(checker.separation(Pose::Identity(), Pose::Identity()).upper, 0.0);
  Pose moved = Pose::Identity();
  moved.translation() = Vec3(0, 3, 0);  // the vertex out of the box: the triangles' distance
  EXPECT_NEAR(checker.separation(Pose::Identity(), moved).upper, std::sqrt(20.0), 1e-12);
}

TEST(Distance, SphereInsideAClosedMeshIsNotTouchingItsSurface) {
  const CcdChecker checker(Body::mesh(testing::boxMesh(Vec3(4, 4, 4))), Body::sphere(0.5));
  const Separation s = checker.separation(Pose::Identity(), Pose::Identity());
  EXPECT_NEAR(s.upper, 1.5, 1e-12);
}

// The margin's two parts (distance.cpp, docs/ccd.md): 1e-10 of the pair's own extent (the
// frame its exact distance computes in) and 1e-13 of the world coordinates' (placing points).
TEST(Distance, MarginHasAPairPartAndAWorldPart) {
  const CcdChecker checker(Body::box(Vec3(1, 1, 1)), Body::sphere(1));
  const double sizes = std::sqrt(0.75) + 1.0;  // the bounding radii (centres at the origins)
  const double near = checker.distanceMargin(Pose::Identity(), Pose::Identity());
  EXPECT_NEAR(near, 1e-10 * sizes + 1e-13 * sizes, 1e-22);
  // Both moved by 1e6: only the world part grows, by 1e-13 × 2e6.
  const Pose far = testing::at(1e6, 0, 0);
  EXPECT_NEAR(checker.distanceMargin(far, far) - near, 2e-7, 1e-15);
  // 1e3 apart: the pair part grows by 1e-10 × 1e3, the world part by 1e-13 × 1e3.
  EXPECT_NEAR(checker.distanceMargin(Pose::Identity(), testing::at(1e3, 0, 0)) - near, 1e-7 + 1e-10, 1e-18);
}

// The same pair, the same relative pose, placed up to 1e8 from the origin (and turned): the
// distance is the one computed at the origin within the two margins, and the certified lower
// bounds (exact level and hull slab) stay below it — every path computes in the pair's own
// frame, so only the world part of the margin grows. (The 1e8 scene's own coordinates are
// rounded to ulp(1e8) = 1.5e-8, which is what the world part covers.)
TEST(Distance, FarFromTheOriginTheSameDistanceAsAtTheOrigin) {
  const Mesh octa = [] {
    std::mt19937_64 rng(5);
    return testing::jaggedOctahedron(rng, 1.0);
  }();
  const Body mesh = Body::mesh(knot()), other_mesh = Body::mesh(octa);
  const std::vector<std::pair<Body, Body>> pairs = {
      {mesh, other_mesh},         {mesh, Body::box(Vec3(1, 2, 0.5))}, {mesh, Body::sphere(0.4)},
      {mesh, Body::capsule(0.3, 2.5)}, {mesh, Body::cylinder(0.5, 1.5)}, {Body::box(Vec3(1, 2, 0.5)), Body::box(Vec3(2, 1, 1))},
      {Body::capsule(0.3, 1.0), Body::cylinder(0.5, 1.5)}, {Body::sphere(0.5), Body::box(Vec3(1, 1, 1))}};
  std::mt19937_64 rng(2026'12'24);
  double worst_share = 0.0;  // largest |far − near| as a share of the far margin
  int checked = 0;
  for (const auto& [a, b] : pairs) {
    const CcdChecker checker(a, b);
    const Body::Impl &ia = a.impl(), &ib = b.impl();
    for (int trial = 0; trial < 12; ++trial) {
      const Pose qa = randomPose(rng, 2.0), qb = randomPose(rng, 2.0);
      const Separation near = checker.separation(qa, qb);
      const double near_margin = checker.distanceMargin(qa, qb);
      for (double offset : {1e3, 1e5, 1e7, 1e8}) {
        const Pose g = Pose(Eigen::Translation3d(testing::randomVec(rng).normalized() * offset)) *
                       Pose(Eigen::Quaterniond::UnitRandom());
        const Pose fa = g * qa, fb = g * qb;
        const Separation far = checker.separation(fa, fb);
        const double margin = checker.distanceMargin(fa, fb);
        const std::string what = std::to_string(int(a.kind())) + "-" + std::to_string(int(b.kind())) + " trial " +
                                 std::to_string(trial) + " offset " + std::to_string(offset);
        EXPECT_LE(std::abs(far.upper - near.upper), margin + near_margin) << what;
        EXPECT_LE(far.lower, near.upper + near_margin) << what;
        std::uint32_t ha = 0, hb = 0;
        const detail::HullGap hull = detail::hullGap(ia.hull_points, fa, ib.hull_points, fb, fa * ia.bounding_center - fb * ib.bounding_center, ha, hb);
        EXPECT_LE(hull.lower - ia.inflation - ib.inflation - margin, near.upper + near_margin) << what;
        worst_share = std::max(worst_share, std::abs(far.upper - near.upper) / margin);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 8 * 12 * 4);
  RecordProperty("worst_share_of_margin", std::to_string(worst_share));
  std::printf("largest |far - near| distance: %.3g of the far margin\n", worst_share);
}

}  // namespace
}  // namespace cdist::ccd

namespace cdist::ccd {
namespace {

// The hull lower bound (second cascade level): never above the true distance; equal to it
// (within GJK's 0.1 % stop) for convex bodies; its vertex pair is a real upper bound.
TEST(HullGap, CertifiedAndTightForConvexBodies) {
  std::mt19937_64 rng(61);
  const Body knot_body = Body::mesh(knot());
  const std::vector<Body> bodies = {knot_body, Body::box(Vec3(1, 0.2, 2)), Body::sphere(0.4), Body::capsule(0.3, 1.2),
                                    Body::cylinder(0.4, 1.0)};
  for (int i = 0; i < 400; ++i) {
    const Body& a = bodies[i % bodies.size()];
    const Body& b = bodies[(i / bodies.size()) % bodies.size()];
    const Pose qa = randomPose(rng, 3.0), qb = randomPose(rng, 3.0);
    const auto& ia = a.impl();
    const auto& ib = b.impl();
    std::uint32_t hint_a = 0, hint_b = 0;
    const detail::HullGap g = detail::hullGap(ia.hull_points, qa, ib.hull_points, qb,
                                              qa * a.boundingCenter() - qb * b.boundingCenter(), hint_a, hint_b);
    const double lower = g.lower - ia.inflation - ib.inflation;
    const double truth = testing::fclReferenceDistance(a, qa, b, qb);
    EXPECT_LE(lower, truth + 1e-9) << i;
    if (ia.convex && ib.convex && truth > 1e-3) {
      EXPECT_GE(lower, truth * (1 - 2e-3) - 1e-9) << i;
    }
    if (a.kind() != ShapeKind::Cylinder && b.kind() != ShapeKind::Cylinder) {
      EXPECT_GE(g.vertex_pair - ia.inflation - ib.inflation, truth - 1e-9) << i;
    }
  }
}

}  // namespace
}  // namespace cdist::ccd

namespace cdist::ccd {
namespace {

// Point-to-body distance (used to judge the hull bound): equals FCL's distance from a tiny
// sphere at the point, for every shape.
TEST(PointToBody, MatchesFcl) {
  std::mt19937_64 rng(71);
  const std::vector<Body> bodies = {Body::mesh(knot()), Body::box(Vec3(1, 0.2, 2)), Body::sphere(0.4),
                                    Body::capsule(0.3, 1.2), Body::cylinder(0.4, 1.0)};
  const Body dot = Body::sphere(1e-12);
  for (int i = 0; i < 300; ++i) {
    const Body& body = bodies[i % bodies.size()];
    const Pose q = randomPose(rng, 1.0);
    Pose p = Pose::Identity();
    p.translation() = testing::randomVec(rng, 2.0);
    const double d = detail::pointToBody(body.impl(), q, p.translation());
    EXPECT_NEAR(d, testing::fclReferenceDistance(body, q, dot, p), 1e-7) << i << " " << toString(body.kind());
  }
}

}  // namespace
}  // namespace cdist::ccd

namespace cdist::ccd {
namespace {

// Hill climbing along hull edges finds the same maximum of n·p as scanning every hull vertex
// (the hull bound's certificate rests on it), from any start, on project and real models.
TEST(HullGap, ClimbingEqualsScanning) {
  std::vector<Mesh> meshes = {knot()};
  for (const char* name : {"dragon_res3.ply", "bunny00.off", "armadillo.off"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (!path.empty()) meshes.push_back(loadMesh(path));
  }
  std::mt19937_64 rng(81);
  for (const Mesh& mesh : meshes) {
    const detail::SupportPoints points(computeConvexHull(mesh.vertices));  // as Body builds it
    ASSERT_FALSE(points.offsets.empty()) << "large hulls are climbed";
    std::uint32_t hint = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 n = testing::randomVec(rng);
      if (i % 3 == 0) hint = static_cast<std::uint32_t>(rng() % points.x.size());  // cold starts too
      const std::uint32_t climbed = points.support(n, hint), scanned = points.scan(n);
      EXPECT_NEAR(n.dot(points.point(climbed)), n.dot(points.point(scanned)), 1e-12 * (1 + n.norm())) << i;
    }
  }
}

TEST(Distance, NonFinitePosesAreRefusedBeforeFcl) {
  // FCL's sphere–box test asserted (aborted the process) on a NaN translation, and box–box
  // answered NaN: an integrator's NaN must come back as a typed error.
  const double kNaN = std::numeric_limits<double>::quiet_NaN(), kInf = std::numeric_limits<double>::infinity();
  for (const CcdChecker& checker : {CcdChecker(Body::sphere(0.5), Body::box(Vec3(1, 1, 1))),
                                    CcdChecker(Body::box(Vec3(1, 1, 1)), Body::box(Vec3(1, 2, 1))),
                                    CcdChecker(Body::mesh(knot()), Body::capsule(0.3, 1.0))}) {
    for (double bad : {kNaN, kInf}) {
      Pose q = Pose::Identity();
      q.translation().x() = bad;
      Pose r = Pose::Identity();
      r.linear()(1, 2) = bad;
      for (const Pose& p : {q, r}) {
        EXPECT_THROW(checker.separation(p, Pose::Identity()), Error);
        EXPECT_THROW(checker.separation(Pose::Identity(), p), Error);
        EXPECT_THROW(checker.distanceMargin(p, Pose::Identity()), Error);
      }
    }
  }
}

// Sizes beyond 1e150 are refused, as mesh coordinates are: two spheres of radius 1e300,
// 2e300 apart, were in contact (squared distances overflow).
TEST(Distance, PrimitiveSizesBeyond1e150AreRefused) {
  EXPECT_THROW(Body::sphere(1e300), Error);
  EXPECT_THROW(Body::box(Vec3(1, 1e151, 1)), Error);
  EXPECT_THROW(Body::capsule(1, 1e200), Error);
  EXPECT_THROW(Body::cylinder(1e160, 1), Error);
  EXPECT_NO_THROW(Body::sphere(1e150));
}

// FCL's collision test calls shapes within its GJK tolerance "colliding": a capsule or a
// cylinder 9e-8 above a box 200 wide was at distance 0 (upper = lower = 0), and the loop
// reported contact at δ = 6e-8 (found by an audit, 2026-12-25). Contact now needs a point of
// both bodies, or the certified hull bounds.
TEST(Distance, FclsTouchingVerdictIsNotADistanceOfZero) {
  const double r = 0.1;
  for (const Body& shape : {Body::capsule(r, 1.0), Body::cylinder(r, 1.0)}) {
    SCOPED_TRACE(toString(shape.kind()));
    const CcdChecker checker(shape, Body::box(Vec3(200, 200, 1)));
    const Pose box = makePose(Vec3(0, 0, -0.5), 1, 0, 0, 0);
    for (double gap : {5e-8, 9e-8, 3e-7}) {
      // Lying along x, its lowest points `gap` above the box's top face (z = 0).
      const Pose lying = makePose(Vec3(0.1, 0.2, r + gap), std::cos(M_PI / 4), 0, std::sin(M_PI / 4), 0);
      const Separation s = checker.separation(lying, box);
      EXPECT_GE(s.upper, gap * (1 - 1e-6)) << gap;
      EXPECT_LE(s.lower, gap) << gap;
      EXPECT_GE(s.lower, gap - 2 * checker.distanceMargin(lying, box)) << gap;  // tight
      CcdOptions options;
      options.tolerance = 6e-8;
      for (const Motion& motion : {Motion::stationary(lying),
                                   Motion::linearAngular(lying, lying.translation(), Vec3(1, 0, 0), Vec3::Zero())}) {
        const CcdResult result = checker.query(motion, Motion::stationary(box), options);
        // (Free also for the cylinder, whose hull, its circumscribed prism, reaches into the
        // box: the box's face normal certifies the gap.)
        if (gap > options.tolerance) EXPECT_EQ(result.status, CcdStatus::Free) << gap << ": " << toString(result.status);
        else EXPECT_EQ(result.status, CcdStatus::InitialContact) << gap;
      }
    }
  }
}

TEST(PointToBody, ClosestPrimitivePointIsAtThatDistanceAndOnTheBody) {
  std::mt19937_64 rng(41);
  for (const Body& body : {Body::box(Vec3(1, 0.3, 2)), Body::box(Vec3(0, 1, 0)), Body::sphere(0.5), Body::sphere(0),
                           Body::capsule(0.2, 1.0), Body::capsule(0.2, 0), Body::cylinder(0.4, 0.9), Body::cylinder(0.4, 0)}) {
    SCOPED_TRACE(toString(body.kind()));
    for (int i = 0; i < 300; ++i) {
      const Pose q = randomPose(rng, 1.0);
      const Vec3 x = q * (testing::randomVec(rng) * (i % 3 == 0 ? 0.3 : 1.5));
      const Vec3 c = detail::closestPrimitivePoint(body.impl(), q, x);
      EXPECT_NEAR((c - x).norm(), detail::pointToBody(body.impl(), q, x), 1e-12);
      EXPECT_LE(detail::pointToBody(body.impl(), q, c), 1e-12);
    }
  }
}

// FCL's tree builder reports running out of memory by a return code; the half-built tree then
// answered queries (a mesh of 1e7 triangles under a memory limit crashed `cdist ccd` or came
// out free: an audit, 2026-12-25). Body::mesh now throws std::bad_alloc (or a typed error).
TEST(Body, RunningOutOfMemoryIsAnErrorNotAHalfBuiltTree) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "an address-space limit does not work under a sanitizer";
#else
  Mesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh.triangles.assign(2000000, {0u, 1u, 2u});
  long size_kb = 0;
  {
    std::FILE* status = std::fopen("/proc/self/status", "r");
    ASSERT_NE(status, nullptr);
    char line[256];
    while (std::fgets(line, sizeof line, status))
      if (std::strncmp(line, "VmSize:", 7) == 0) size_kb = std::atol(line + 7);
    std::fclose(status);
  }
  ASSERT_GT(size_kb, 0);
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &saved), 0);
  rlimit low = saved;
  low.rlim_cur = static_cast<rlim_t>(size_kb + 200000) * 1024;  // 200 MB more: not enough for the tree
  ASSERT_EQ(setrlimit(RLIMIT_AS, &low), 0);
  bool refused = false;
  try {
    const Body body = Body::mesh(mesh);
  } catch (const std::bad_alloc&) {
    refused = true;
  } catch (const Error&) {
    refused = true;
  }
  setrlimit(RLIMIT_AS, &saved);
  EXPECT_TRUE(refused);
#endif
}

// marginBound (what the robot query's obstacle pass rules pairs out with) is never below the
// margin itself, near the origin and far from it, for off-centre bodies of every size.
TEST(Distance, MarginBoundIsAtLeastTheMargin) {
  std::mt19937_64 rng(41);
  Mesh off_centre = knot();
  for (Vec3& v : off_centre.vertices) v += Vec3(3, -2, 1);
  const Body bodies[] = {Body::mesh(off_centre), Body::box(Vec3(1, 2, 0.5)), Body::sphere(1e-3),
                         Body::capsule(0.3, 2.5)};
  for (const Body& a : bodies) {
    for (const Body& b : bodies) {
      const detail::PairDistance pair(a, b);
      for (double scale : {1e-3, 1.0, 1e6}) {
        for (int i = 0; i < 50; ++i) {
          const Pose qa = randomPose(rng, scale), qb = randomPose(rng, scale);
          EXPECT_LE(pair.margin(qa, qb), detail::PairDistance::marginBound(detail::PairDistance::reach(a, qa), detail::PairDistance::reach(b, qb)));
        }
      }
    }
  }
}

// Boxes and cylinders are built from their known hulls (RigidModel::fromConvexPolytope) unless
// flat or nearly so (then Qhull's path, which keeps thin ones solid): either way the DISP model
// is the shape's corners, with the same η as a scan over them.
TEST(Body, BoxesAndCylindersHaveTheirCornersAsHull) {
  std::mt19937_64 rng(41);
  const std::vector<std::pair<Body, std::size_t>> shapes = {
      {Body::box(Vec3(1, 2, 3)), 8},      {Body::box(Vec3(1, 1, 1e-7)), 8},   {Body::box(Vec3(1, 1, 1e-9)), 8},
      {Body::box(Vec3(0, 1, 2)), 4},      {Body::cylinder(0.5, 2), 128},      {Body::cylinder(1, 1e-9), 128},
      {Body::cylinder(1e-9, 1), 128},     {Body::cylinder(1, 0), 64},         {Body::cylinder(0, 1), 2}};
  for (const auto& [body, corners] : shapes) {
    const RigidModel& model = body.dispModel();
    EXPECT_EQ(model.hull().vertices.size(), corners) << toString(body.kind()) << " " << body.parameters().transpose();
    for (int i = 0; i < 200; ++i) {
      const Vec3 a = testing::randomVec(rng, 2.0), w = testing::randomVec(rng).normalized();
      double eta = 0;
      for (const Vec3& p : model.vertices()) eta = std::max(eta, ((p - a) - w * w.dot(p - a)).norm());
      ASSERT_NEAR(body.maxDistanceToLine(a, w), eta, 1e-12 * std::max(1.0, eta)) << body.parameters().transpose();
    }
  }
}


}  // namespace
}  // namespace cdist::ccd
