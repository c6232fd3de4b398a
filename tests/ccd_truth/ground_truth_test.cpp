// The ground truth must itself be right: these tests check it on cases whose first contact
// time is known in closed form — spheres and boxes in translation, a sphere on a multi-turn
// circular path, a fast sphere crossing a thin slab, a near miss, initial overlap — and check
// the motion code against its definition (endpoints of screw_to, a screw's angle and pitch).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <fcl/narrowphase/distance.h>

#include "ground_truth.hpp"
#include "support/mesh_paths.hpp"

namespace cdist::truth {
namespace {

Pose at(const Vec3& t) {
  Pose p = Pose::Identity();
  p.translate(t);
  return p;
}

TruthScene scene(TruthBody a, TruthBody b) {
  TruthScene s;
  s.a = std::move(a);
  s.b = std::move(b);
  return s;
}

// `width`: the bracket closes to 1e-9 where FCL's distance is closed-form; where FCL runs GJK
// (box–box, cylinders) the distance error ε = 1e-9 stops certification a little earlier.
void expectBracket(const TruthResult& r, double toc, double width = 2e-9) {
  ASSERT_TRUE(r.collides);
  EXPECT_FALSE(r.exhausted);
  EXPECT_LE(r.toc_lo, toc + 1e-12);
  EXPECT_GE(r.toc_hi, toc - 1e-9);  // FCL's contact test is exact to rounding here
  EXPECT_LE(r.toc_hi - r.toc_lo, width);
}

TEST(GroundTruth, TwoSpheresTranslating) {
  TruthBody a = sphereBody(1.0), b = sphereBody(1.0);
  a.pose = at(Vec3(-5, 0, 0));
  a.motion = linearAngularMotion(Vec3(-5, 0, 0), Vec3(10, 0, 0), Vec3(0, 3, 1));  // spin is irrelevant
  expectBracket(groundTruth(scene(a, b)), 0.3);
}

TEST(GroundTruth, BothSpheresMoving) {
  TruthBody a = sphereBody(0.5), b = sphereBody(0.25);
  a.pose = at(Vec3(-4, 1, 0));
  a.motion = linearAngularMotion(Vec3(-4, 1, 0), Vec3(4, 0, 0), Vec3::Zero());
  b.pose = at(Vec3(4, 1, 0));
  b.motion = linearAngularMotion(Vec3(4, 1, 0), Vec3(-4, 0, 0), Vec3::Zero());
  // gap 8 − 0.75 closes at speed 8
  expectBracket(groundTruth(scene(a, b)), (8.0 - 0.75) / 8.0);
}

TEST(GroundTruth, SphereOntoBoxFace) {
  TruthBody a = sphereBody(0.5), b = boxBody(Vec3(2, 2, 2));
  a.pose = at(Vec3(0.3, -0.2, 5));
  a.motion = linearAngularMotion(Vec3(0.3, -0.2, 5), Vec3(0, 0, -10), Vec3::Zero());
  expectBracket(groundTruth(scene(a, b)), 0.35);
}

// Boxes are solids: a sphere, a capsule or a smaller box that starts inside a box without
// touching its faces is in contact at τ = 0 (the box's faces alone are 12 triangles).
TEST(GroundTruth, BodyStartingInsideABoxTouchesIt) {
  const TruthBody box = boxBody(Vec3(4, 4, 4));
  for (TruthBody inner : {sphereBody(0.5), capsuleBody(0.3, 1.0), boxBody(Vec3(1, 1, 1))}) {
    inner.pose = at(Vec3(0.4, -0.3, 0.2));
    inner.motion = linearAngularMotion(Vec3(0.4, -0.3, 0.2), Vec3(0.1, 0, 0), Vec3::Zero());
    for (bool box_first : {true, false}) {
      const TruthResult r = box_first ? groundTruth(scene(box, inner)) : groundTruth(scene(inner, box));
      EXPECT_TRUE(r.collides) << inner.kind;
      EXPECT_EQ(r.toc_hi, 0.0) << inner.kind;
    }
    inner.pose = at(Vec3(0.4, -0.3, 4.0));  // outside, moving away
    inner.motion = linearAngularMotion(Vec3(0.4, -0.3, 4.0), Vec3(0, 0, 1), Vec3::Zero());
    EXPECT_FALSE(groundTruth(scene(box, inner)).collides) << inner.kind;
  }
}

TEST(GroundTruth, SphereOnMultiTurnCircle) {
  // Centre at radius 3 about the z axis, turning 20π; an obstacle sphere at angle α on the
  // same circle. Contact when the chord 2·3·sin(Δ/2) equals the sum of radii 1.
  const double theta = 20 * M_PI, alpha = 1.5 * M_PI;
  TruthBody a = sphereBody(0.5), b = sphereBody(0.5);
  a.pose = at(Vec3(3, 0, 0));
  a.motion = screwMotion(Vec3::Zero(), Vec3::UnitZ(), theta, 0.0);
  b.pose = at(Vec3(3 * std::cos(alpha), 3 * std::sin(alpha), 0));
  expectBracket(groundTruth(scene(a, b)), (alpha - 2 * std::asin(1.0 / 6.0)) / theta);
}

TEST(GroundTruth, NegativeAngleTurnsTheOtherWay) {
  const double alpha = 0.5 * M_PI;
  TruthBody a = sphereBody(0.5), b = sphereBody(0.5);
  a.pose = at(Vec3(3, 0, 0));
  a.motion = screwMotion(Vec3::Zero(), Vec3::UnitZ(), -2 * M_PI, 0.0);
  b.pose = at(Vec3(3 * std::cos(alpha), 3 * std::sin(alpha), 0));
  // turning clockwise, the obstacle at +90° is met after 270°
  expectBracket(groundTruth(scene(a, b)), (1.5 * M_PI - 2 * std::asin(1.0 / 6.0)) / (2 * M_PI));
}

TEST(GroundTruth, FastSphereThroughThinSlab) {
  TruthBody a = sphereBody(0.05), b = boxBody(Vec3(4, 4, 0.01));
  a.pose = at(Vec3(0, 0, 50));
  a.motion = linearAngularMotion(Vec3(0, 0, 50), Vec3(0, 0, -100), Vec3::Zero());
  // both end poses are clear of the slab; contact when z = 0.055
  expectBracket(groundTruth(scene(a, b)), (50 - 0.055) / 100);
}

TEST(GroundTruth, NearMissIsFree) {
  TruthBody a = sphereBody(1.0), b = sphereBody(1.0);
  a.pose = at(Vec3(-5, 2.001, 0));
  a.motion = linearAngularMotion(Vec3(-5, 2.001, 0), Vec3(10, 0, 0), Vec3::Zero());
  const TruthResult r = groundTruth(scene(a, b));
  EXPECT_FALSE(r.collides);
  EXPECT_FALSE(r.grazing);
  EXPECT_DOUBLE_EQ(r.toc_lo, 1.0);
  EXPECT_NEAR(r.min_distance, 1e-3, 1e-6);
  EXPECT_GT(r.min_distance_lower, 0.0);
  EXPECT_LE(r.min_distance_lower, 1e-3);
}

TEST(GroundTruth, InitialOverlap) {
  TruthBody a = boxBody(Vec3(1, 1, 1)), b = boxBody(Vec3(1, 1, 1));
  a.pose = at(Vec3(0.5, 0, 0));
  const TruthResult r = groundTruth(scene(a, b));
  EXPECT_TRUE(r.collides);
  EXPECT_EQ(r.toc_hi, 0.0);
}

TEST(GroundTruth, RotatingBoxCornerHitsWall) {
  // A 2×2 box (thin in z) spinning about its centre; its corner reaches radius √2. A wall at
  // x ≥ 1.2: the first contact is when a corner's x = cos(π/4 − φ)·√2 reaches 1.2.
  TruthBody a = boxBody(Vec3(2, 2, 0.1)), b = boxBody(Vec3(1, 10, 10));
  b.pose = at(Vec3(1.7, 0, 0));
  a.motion = screwMotion(Vec3::Zero(), Vec3::UnitZ(), M_PI / 2, 0.0);
  const double phi = M_PI / 4 - std::acos(1.2 / std::sqrt(2.0));
  // corner (1, −1) turns toward +x: x = √2 cos(−π/4 + φ) reaches 1.2 at φ = π/4 − acos(1.2/√2)
  expectBracket(groundTruth(scene(a, b)), phi / (M_PI / 2));
}

TEST(GroundTruth, BoxDistanceIsExactAtRotatedPoses) {
  // A unit cube turned by φ about z reaches x = (|cos φ| + |sin φ|)/2; a wall box face at x = w.
  TruthBody a = boxBody(Vec3(1, 1, 1)), b = boxBody(Vec3(1, 6, 6));
  b.pose = at(Vec3(2.5, 0.2, -0.1));
  for (double phi = 0.0; phi < 3.2; phi += 0.1) {
    a.pose = Pose(Eigen::AngleAxisd(phi, Vec3::UnitZ()));
    bool contact = true;
    const double d = separationAt(scene(a, b), 0.0, &contact);
    EXPECT_FALSE(contact);
    EXPECT_NEAR(d, 2.0 - 0.5 * (std::abs(std::cos(phi)) + std::abs(std::sin(phi))), 1e-12) << phi;
  }
}

// libccd's GJK distance answers −1 ("intersecting") for a capsule 0.0138 from the bunny (a
// pose of ccd_bench's 4π spins, found when the truth reported a collision that FCL's other
// solver, both collision tests and the exact segment–triangle distance deny). The truth must
// not take that for contact: the scene is free, the separation there the other solver's.
TEST(GroundTruth, OneSolversFalseContactIsOverruled) {
  const std::string path = testing::findRealMesh("bunny_lowres.ply");
  if (path.empty()) GTEST_SKIP() << testing::missingMeshMessage("bunny_lowres.ply");
  TruthBody bunny = meshBody(path, 1.0);
  {  // scaled to bounding radius 1 about its box centre, as ccd_bench does
    const auto* m = static_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(bunny.geometry.get());
    Eigen::AlignedBox3d box;
    for (int i = 0; i < m->num_vertices; ++i) box.extend(m->vertices[i]);
    double r0 = 0.0;
    for (int i = 0; i < m->num_vertices; ++i) r0 = std::max(r0, (m->vertices[i] - box.center()).norm());
    bunny = meshBody(path, 1.0 / r0);
  }
  auto pose = [](const Vec3& t, double w, double x, double y, double z) {
    Pose p = at(t);
    p.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
    return p;
  };
  TruthBody capsule = capsuleBody(0.12, 1.6);
  capsule.pose = pose(Vec3::Zero(), 0.24117404978259799, 0.89002704185186177, -0.38224040087343752, -0.05982656954898069);
  capsule.motion = screwMotion(Vec3(-0.28536613165239699, -0.07633351359887422, 0.070456327765302765),
                               Vec3(0.046776081880147445, 0.96729314389400767, -0.2493109944218028), -12.084153694290848, 0.0);
  bunny.pose = pose(Vec3(-1.9695045832875877, -1.2342292524111307, -0.87997921450704275), -0.48154057175691239,
                    0.1609965751659532, 0.78820527461980727, 0.34775167231571141);
  const TruthScene s = scene(capsule, bunny);
  const double tau = 0.42789005830268678;  // where libccd said −1
  fcl::DistanceRequestd request;
  request.distance_tolerance = 1e-13;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd indep;
  fcl::distance(s.a.geometry.get(), s.a.poseAt(tau), s.b.geometry.get(), s.b.poseAt(tau), request, indep);
  EXPECT_NEAR(indep.min_distance, 0.0138436, 1e-6);
  bool contact = true;
  EXPECT_NEAR(separationAt(s, tau, &contact), indep.min_distance, 1e-12);
  EXPECT_FALSE(contact);
  const TruthResult r = groundTruth(s);
  EXPECT_FALSE(r.collides);
  EXPECT_GT(r.min_distance, 0.01);
}

TEST(GroundTruth, MeshCubeMatchesBox) {
  const std::string path = ::testing::TempDir() + "truth_cube_" + std::to_string(::getpid()) + ".obj";
  {
    std::ofstream f(path);
    f << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  }
  TruthBody a = meshBody(path, 0.5), b = meshBody(path);  // cubes of side 1 and 2
  a.pose = at(Vec3(4, 0.1, 0.2));
  a.motion = linearAngularMotion(Vec3(4, 0.1, 0.2), Vec3(-4, 0, 0), Vec3::Zero());
  expectBracket(groundTruth(scene(a, b)), (4 - 1.5) / 4.0);
  std::remove(path.c_str());
}

TEST(TruthMotion, ScrewToReachesEndPose) {
  Pose start = Pose::Identity(), end = Pose::Identity();
  start.translate(Vec3(1, 2, 3));
  start.rotate(Eigen::AngleAxisd(0.4, Vec3(1, 0, 1).normalized()));
  end.translate(Vec3(-2, 0.5, 1));
  end.rotate(Eigen::AngleAxisd(2.9, Vec3(0, 1, 1).normalized()));
  const TruthMotion m = screwToMotion(start, end);
  EXPECT_LE(std::abs(m.angle), M_PI);
  EXPECT_TRUE((m.worldMotion(0) * start).isApprox(start, 1e-12));
  EXPECT_TRUE((m.worldMotion(1) * start).matrix().isApprox(end.matrix(), 1e-12));
  // a screw: the rotation angle grows linearly and the axis is fixed
  const Eigen::AngleAxisd half((m.worldMotion(0.5).linear()));
  EXPECT_NEAR(half.angle(), 0.5 * m.angle, 1e-12);
}

TEST(TruthMotion, SpeedBoundHoldsOnSamples) {
  const TruthMotion m = screwMotion(Vec3(1, 0, 0), Vec3(0, 1, 1), 7.0, 2.0);
  const Vec3 c(0.5, 2, -1);
  const double rad = 0.75, s = m.speedBound(c, rad);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = c + rad * Vec3(std::sin(i), std::cos(3 * i), std::sin(7 * i)).normalized();
    const double t0 = i / 1000.0, t1 = t0 + 1e-3;
    EXPECT_LE((m.worldMotion(t1) * p - m.worldMotion(t0) * p).norm(), s * 1e-3 * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace cdist::truth
