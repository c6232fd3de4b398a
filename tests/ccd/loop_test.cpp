// The conservative-advancement loop (CcdChecker::query). Scenes with a first contact known in
// closed form — spheres approaching (both moving), a bar rotating (up to 20π per interval)
// into a wall — must report a toc never later than the true one and within the tolerance's
// worth of time before it; initial contact, an exhausted budget, both bounds. A randomized
// property test over meshes and primitives checks every answer against dense sampling of
// FCL's distance: no sampled contact before toc, distance ≤ tolerance at toc, no sampled
// contact at all for "free". Batch results equal one-by-one results; moving the whole scene
// rigidly does not change the answer, also 10⁵ away from the origin (primitive pairs).
#include <cdist/ccd/ccd.hpp>
#include <cdist/error.hpp>

#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <string>

#include "body_impl.hpp"
#include "distance.hpp"
#include "support/mesh_paths.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::at;
using testing::kPi;


CcdOptions options(BoundKind bound, double tolerance = 1e-6, int iterations = 100000) {
  CcdOptions o;
  o.bound = bound;
  o.tolerance = tolerance;
  o.max_iterations = iterations;
  return o;
}

// The plain conservative-advancement loop (no swept-set certificate, no distance reuse, no
// relative-motion steps, no stop after one period): its turns depend on the bound alone, which is what the tests
// comparing the two bounds look at.
CcdOptions plain(BoundKind bound) {
  CcdOptions o = options(bound);
  o.swept_sets = false;
  o.reuse_distances = false;
  o.relative_motion = false;
  o.periodicity = false;
  return o;
}

const BoundKind kBounds[] = {BoundKind::Displacement, BoundKind::Trajectory};

TEST(Loop, TwoSpheresApproachingBothMoving) {
  // Gap(t) = 10 − 10 t − 1.5: first contact at t = 0.85; a gap of δ is δ/10 earlier.
  const CcdChecker checker(Body::sphere(1.0), Body::sphere(0.5));
  const Motion a = Motion::linearAngular(at(-5, 0, 0), Vec3(-5, 0, 0), Vec3(4, 0, 0), Vec3(0, 0, 3));
  const Motion b = Motion::screw(at(5, 0, 0), Vec3(5, 0, 0), Vec3(-1, 0, 0), 13.0, 6.0);
  for (BoundKind bound : kBounds) {
    const CcdResult r = checker.query(a, b, options(bound));
    EXPECT_EQ(r.status, CcdStatus::Contact);
    EXPECT_TRUE(r.collides);
    EXPECT_LE(r.toc, 0.85);
    EXPECT_GE(r.toc, 0.85 - 1e-6 / 10 - 1e-12);
    EXPECT_NEAR(r.normal.x(), 1.0, 1e-6);
    EXPECT_NEAR((r.point_a - Vec3(-0.6, 0, 0)).norm(), 0.0, 1e-5);  // A's centre is at −1.6
    EXPECT_LE(r.distance_calls, r.iterations);
    EXPECT_LE(r.hull_calls, r.iterations);
    // Two convex bodies: the contact is confirmed by GJK's iterate (a real pair within δ).
    EXPECT_EQ(r.distance_calls, 0);
    EXPECT_GE(r.hull_calls, 1);
  }
}

// A bar of half-sizes (L, h, h) turning by `angle` about z into a wall whose near face is at
// y = w: the corner (L, h) reaches y = L sin φ + h cos φ = w first, at φ* = asin(w/ρ) − atan(h/L).
struct BarScene {
  double L = 2.0, h = 0.1, w;
  double angle;
  CcdChecker checker{Body::box(Vec3(2 * L, 2 * h, 2 * h)), Body::box(Vec3(20, 1, 4))};
  BarScene(double w_in, double angle_in) : w(w_in), angle(angle_in) {}
  Motion bar() const { return Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), angle, 0.0); }
  Motion wall() const { return Motion::stationary(at(0, w + 0.5, 0)); }
  double trueToc() const {
    const double rho = std::hypot(L, h);
    return (std::asin(w / rho) - std::atan2(h, L)) / angle;
  }
};

TEST(Loop, RotatingBarHitsAWall) {
  for (double turns : {0.25, 1.0, 10.0}) {
    for (double w : {1.0, 1.9, 2.0}) {
      const BarScene scene(w, 2 * kPi * turns);
      const double truth = scene.trueToc();
      ASSERT_GT(truth, 0.0);
      ASSERT_LT(truth, 1.0);
      for (BoundKind bound : kBounds) {
        const CcdResult r = scene.checker.query(scene.bar(), scene.wall(), options(bound));
        ASSERT_EQ(r.status, CcdStatus::Contact) << turns << " " << w;
        EXPECT_LE(r.toc, truth) << turns << " " << w << " " << toString(bound);
        // The corner moves at speed ρ·angle: a gap of δ is at most δ/(ρ·angle·cos) earlier.
        EXPECT_GE(r.toc, truth - 1e-4 / scene.angle) << turns << " " << w << " " << toString(bound);
        const Pose qa = scene.bar().poseAt(r.toc), qb = scene.wall().poseAt(r.toc);
        EXPECT_LE(testing::fclReferenceDistance(scene.checker.a(), qa, scene.checker.b(), qb), 1e-6 * (1 + 1e-9));
      }
    }
  }
}

TEST(Loop, AnglesBeyondTheRangeOfASquaredNormStillHit) {
  // |ω|² overflows beyond ~1.3e154: with ω.norm() the bound took the spin for no rotation
  // and reported this contact free. Up to 1e300 the contact is found; at the top of the
  // floating range (|ω|·η overflows) the loop may give up, but never answers free.
  for (double angle : {1e20, 1e100, 1.6e154, 1e155, 1e200, 1e300}) {
    const BarScene scene(1.9, angle);
    const double truth = scene.trueToc();
    for (BoundKind bound : kBounds) {
      for (const CcdOptions& o : {options(bound), plain(bound)}) {
        const CcdResult r = scene.checker.query(scene.bar(), scene.wall(), o);
        ASSERT_EQ(r.status, CcdStatus::Contact) << angle << " " << toString(bound);
        EXPECT_LE(r.toc, truth) << angle << " " << toString(bound);
      }
    }
    // Linear-angular motions and a spinning obstacle take the same bounds.
    const Motion spin = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, angle));
    const CcdResult r = scene.checker.query(spin, scene.wall(), options(BoundKind::Displacement));
    ASSERT_EQ(r.status, CcdStatus::Contact) << angle;
    EXPECT_LE(r.toc, truth) << angle;
    const CcdChecker swapped(scene.checker.b(), scene.checker.a());
    const CcdResult s = swapped.query(scene.wall(), spin, options(BoundKind::Displacement));
    ASSERT_EQ(s.status, CcdStatus::Contact) << angle;
    EXPECT_LE(s.toc, truth) << angle;
  }
  const BarScene top(1.9, 1.7e308);
  for (BoundKind bound : kBounds)
    for (const CcdOptions& o : {options(bound), plain(bound)})
      EXPECT_NE(top.checker.query(top.bar(), top.wall(), o).status, CcdStatus::Free) << toString(bound);
}

// The audit's false free (2026-12-25): a flat square, nearly square-on to its motion along
// (1, 1, 1), moves into the bottom of an open box; ω = (w, w, w) with w the smallest
// subnormal. Its axis ω / |ω| was 0.87 long and the first step went through the bottom.
// A rotation that small turns nothing: the answer must be the one without it.
TEST(Loop, ASubnormalRotationIsNoRotation) {
  Mesh cup = testing::boxMesh(Vec3(2, 2, 2), Vec3(0, 0, 1));  // bottom at z = 0
  cup.triangles.erase(cup.triangles.begin() + 10, cup.triangles.end());  // no top face
  Mesh square;
  square.vertices = {Vec3(-0.3, -0.3, 0), Vec3(0.3, -0.3, 0), Vec3(0.3, 0.3, 0), Vec3(-0.3, 0.3, 0)};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Vec3 dir = Vec3(1, 1, 1).normalized();
  const Eigen::Quaterniond facing = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), -dir);
  const Pose start(facing * Eigen::AngleAxisd(0.02, Vec3::UnitX()));
  const Pose cup_pose = Pose(Eigen::Translation3d(0.5 * dir)) * Pose(facing);
  const CcdChecker checker(Body::mesh(square), Body::mesh(cup));
  const double w = 4.9406564584124654e-324;
  for (BoundKind bound : kBounds)
    for (const CcdOptions& o : {options(bound), plain(bound)}) {
      const CcdResult still = checker.query(Motion::linearAngular(start, Vec3::Zero(), dir, Vec3::Zero()),
                                            Motion::stationary(cup_pose), o);
      ASSERT_EQ(still.status, CcdStatus::Contact) << toString(bound);
      for (const Vec3& omega : {Vec3(w, w, w), Vec3(3 * w, -w, 2 * w)}) {
        const CcdResult r = checker.query(Motion::linearAngular(start, Vec3::Zero(), dir, omega), Motion::stationary(cup_pose), o);
        EXPECT_EQ(r.status, CcdStatus::Contact) << toString(bound) << " " << omega.transpose();
        EXPECT_LE(r.toc, still.toc + 1e-12) << toString(bound);
        // A screw of that angle: its axis is normalised first, then scaled by the angle.
        const CcdResult s = checker.query(Motion::screw(start, Vec3::Zero(), dir, 2 * w, 1.0), Motion::stationary(cup_pose), o);
        EXPECT_EQ(s.status, CcdStatus::Contact) << toString(bound);
      }
    }
}

TEST(Loop, FastSpinNearAWallIsProvenFree) {
  // The corner's circle has radius ρ = 2.0025; the wall is at 2.05: free for any spin.
  for (double turns : {1.0, 10.0}) {
    const BarScene scene(2.05, 2 * kPi * turns);
    const CcdResult lambda = scene.checker.query(scene.bar(), scene.wall(), plain(BoundKind::Displacement));
    const CcdResult mu = scene.checker.query(scene.bar(), scene.wall(), plain(BoundKind::Trajectory));
    EXPECT_EQ(lambda.status, CcdStatus::Free);
    EXPECT_EQ(mu.status, CcdStatus::Free);
    EXPECT_FALSE(lambda.collides);
    EXPECT_TRUE(std::isnan(lambda.toc));
    EXPECT_LE(lambda.distance_calls + lambda.hull_calls, mu.distance_calls + mu.hull_calls) << turns;
    // The closest approach seen: 2.05 − 2.0025 = 0.0475.
    EXPECT_NEAR((lambda.point_b - lambda.point_a).norm(), 0.0475, 0.01);
  }
}

TEST(Loop, DisplacementBoundSettlesAFarSpinInOneStep) {
  // Wall 4.4 away, more than the 2η = 4.005 that a spinning bar's point can ever move: λ
  // proves "free" from one distance, whatever the number of turns; μ grows with the angle.
  for (double turns : {2.0, 10.0}) {
    const BarScene scene(4.5, 2 * kPi * turns);
    const CcdResult lambda = scene.checker.query(scene.bar(), scene.wall(), plain(BoundKind::Displacement));
    const CcdResult mu = scene.checker.query(scene.bar(), scene.wall(), plain(BoundKind::Trajectory));
    EXPECT_EQ(lambda.status, CcdStatus::Free);
    EXPECT_EQ(mu.status, CcdStatus::Free);
    EXPECT_EQ(lambda.distance_calls + lambda.hull_calls, 1);
    EXPECT_GT(mu.distance_calls + mu.hull_calls, 3 * turns) << turns;
  }
}

TEST(Loop, SweptSetsSettleASpinNextToAWallInOneTurn) {
  // The near-wall spin above: the bar stays within ρ = 2.0025 of its axis, the wall is 2.05
  // away from it — one swept-set certificate proves it free, for any number of turns and
  // either bound, where the plain loop walks round the circle.
  for (double turns : {1.0, 10.0, 1000.0}) {
    const BarScene scene(2.05, 2 * kPi * turns);
    for (BoundKind bound : kBounds) {
      const CcdResult r = scene.checker.query(scene.bar(), scene.wall(), options(bound));
      EXPECT_EQ(r.status, CcdStatus::Free) << turns;
      EXPECT_EQ(r.iterations, 1) << turns;
      EXPECT_EQ(r.swept_checks, 1);
      EXPECT_EQ(r.distance_calls, 0);
      const CcdResult walked = scene.checker.query(scene.bar(), scene.wall(), plain(bound));
      EXPECT_EQ(walked.status, CcdStatus::Free);
      EXPECT_EQ(walked.swept_checks, 0);
      EXPECT_GT(walked.iterations, 10 * turns);
    }
  }
  // A wall just inside the circle (2.0 < ρ): the certificate cannot hold, the contact is found.
  const BarScene touching(2.0, 2 * kPi * 10);
  const CcdResult r = touching.checker.query(touching.bar(), touching.wall(), options(BoundKind::Displacement));
  EXPECT_EQ(r.status, CcdStatus::Contact);
  EXPECT_LE(r.toc, touching.trueToc());
}

// A thin cylinder starting 1e-5 inside a box (an audit's case): FCL's GJK found the overlap,
// its GST_INDEP collision test denied it, and the pair had no certified distance — the loop
// repeated the same turn until its budget was spent ("unresolved" after 10,000 turns). The
// other solver's collision test confirms the overlap: an initial contact, at once.
TEST(Loop, AThinCylinderJustInsideABoxIsAnInitialContact) {
  const CcdChecker checker(Body::cylinder(0.00080949970777921402, 0.079762384364999384),
                           Body::box(Vec3(0.0503191075845911, 0.018677090402899443, 0.037475190749710952)));
  const Pose qa = makePose(Vec3(0.39202634640100814, -0.15223873642394042, -0.2076178664709136), 0.569013694558406,
                           0.10297124768917543, -0.80942803720920498, 0.10220856194067698);
  const Pose qb = makePose(Vec3(0.34454828345584421, -0.15849474386141085, -0.19002856795601414), 0.93029470720943974,
                           -0.12816273337518094, 0.27648067733927656, -0.20416783921548448);
  EXPECT_EQ(checker.separation(qa, qb).upper, 0.0);
  const Motion a = Motion::screw(qa, Vec3(0.39295717943814268, -0.15288872423106106, -0.20518389260375741),
                                 Vec3(0.62603969858561226, 1.2199367523732205, -1.5531387448181355), -11.061909764726979,
                                 0.028414711254555941);
  for (double tolerance : {5.72e-3, 1e-4}) {
    CcdOptions o;
    o.tolerance = tolerance;
    const CcdResult r = checker.query(a, Motion::stationary(qb), o);
    EXPECT_EQ(r.status, CcdStatus::InitialContact) << tolerance;
    EXPECT_EQ(r.iterations, 1) << tolerance;
  }
}

TEST(Loop, FarApartIsSettledByTheBoundingBallsAlone) {
  const CcdChecker checker(Body::box(Vec3(1, 1, 1)), Body::capsule(0.5, 2));
  const Motion a = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitX(), 40 * kPi, 1.0);
  const CcdResult r = checker.query(a, Motion::stationary(at(10, 10, 0)));
  EXPECT_EQ(r.status, CcdStatus::Free);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.distance_calls, 0);
  EXPECT_EQ(r.hull_calls, 0);
}

TEST(Loop, InitialContactNormalPointsFromAToB) {
  // B overlaps A from the +x side: the normal must point along +x (for inflated shapes the
  // points moved out from the cores crossed, and the normal came out −x).
  const Body shapes_a[] = {Body::sphere(0.5), Body::sphere(0.5), Body::capsule(0.5, 1.0), Body::box(Vec3(1, 1, 1)),
                           Body::mesh(testing::boxMesh(Vec3(1, 1, 1)))};
  const Body shapes_b[] = {Body::sphere(0.5), Body::box(Vec3(1, 1, 1)), Body::box(Vec3(1, 1, 1)), Body::box(Vec3(1, 1, 1)),
                           Body::sphere(0.5)};
  for (int k = 0; k < 5; ++k) {
    const CcdChecker checker(shapes_a[k], shapes_b[k]);
    for (double overlap : {0.05, 0.1, 0.3}) {
      const Motion b = Motion::stationary(at(1.0 - overlap, 0.01, 0.02));
      const CcdResult r = checker.query(Motion::stationary(Pose::Identity()), b, options(BoundKind::Displacement));
      ASSERT_EQ(r.status, CcdStatus::InitialContact) << k << " " << overlap;
      EXPECT_GT(r.normal.x(), 0.9) << k << " " << overlap << ": normal " << r.normal.transpose();
      EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12) << k;
    }
  }
}

TEST(Loop, InitialContact) {
  const CcdChecker checker(Body::box(Vec3(1, 1, 1)), Body::box(Vec3(1, 1, 1)));
  const Motion moving = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(10, 0, 0), Vec3::Zero());
  for (double gap : {-0.5, 0.0, 5e-7}) {
    const CcdResult r = checker.query(moving, Motion::stationary(at(-1 - gap, 0, 0)), options(BoundKind::Displacement));
    EXPECT_EQ(r.status, CcdStatus::InitialContact) << gap;
    EXPECT_TRUE(r.collides);
    EXPECT_EQ(r.toc, 0.0);
  }
  // A mesh entirely inside a solid box at t = 0.
  std::mt19937_64 rng(3);
  const CcdChecker inside(Body::mesh(testing::jaggedOctahedron(rng, 0.1)), Body::box(Vec3(5, 5, 5)));
  EXPECT_EQ(inside.query(Motion(), Motion()).status, CcdStatus::InitialContact);
}

TEST(Loop, UnresolvedOnATinyBudget) {
  const CcdChecker checker(Body::sphere(1.0), Body::box(Vec3(1, 1, 1)));
  const Motion a = Motion::linearAngular(at(-5, 0, 0), Vec3(-5, 0, 0), Vec3(10, 0, 0), Vec3(0, 7, 0));
  const Motion b = Motion::stationary(at(0, 0, 0));
  const CcdResult full = checker.query(a, b, options(BoundKind::Displacement));
  ASSERT_EQ(full.status, CcdStatus::Contact);
  ASSERT_GT(full.iterations, 2);
  for (int budget : {1, 2}) {
    const CcdResult r = checker.query(a, b, options(BoundKind::Displacement, 1e-6, budget));
    EXPECT_EQ(r.status, CcdStatus::Unresolved);
    EXPECT_TRUE(r.collides);
    EXPECT_EQ(r.iterations, budget);
    EXPECT_GT(r.toc, 0.0);
    EXPECT_LE(r.toc, full.toc);  // the last safe time
  }
}

// CcdOptions::max_seconds: a spin near a wall that the plain loop takes hundreds of turns
// to prove free (ten spins) ends "unresolved" within the budget, at a time before which it is
// free; a bar that hits the wall is never reported later than the truth; the first turn always
// runs (an initial contact is found on any budget); an ample budget changes nothing.
TEST(Loop, TimeBudgetEndsUnresolvedNeverFreeNeverLate) {
  const BarScene near(2.05, 2 * kPi * 10);
  CcdOptions o = plain(BoundKind::Displacement);
  const CcdResult full = near.checker.query(near.bar(), near.wall(), o);
  ASSERT_EQ(full.status, CcdStatus::Free);
  ASSERT_GT(full.iterations, 300);
  o.max_seconds = 1e-5;
  const CcdResult cut = near.checker.query(near.bar(), near.wall(), o);
  EXPECT_EQ(cut.status, CcdStatus::Unresolved);
  EXPECT_TRUE(cut.collides);
  EXPECT_GE(cut.iterations, 1);
  EXPECT_LT(cut.iterations, full.iterations);
  EXPECT_GE(cut.toc, 0.0);
  EXPECT_LT(cut.toc, 1.0);
  o.max_seconds = 1e3;
  const CcdResult ample = near.checker.query(near.bar(), near.wall(), o);
  EXPECT_EQ(ample.status, full.status);
  EXPECT_EQ(ample.iterations, full.iterations);

  const BarScene hit(1.9, 2 * kPi * 10);
  for (double budget : {1e-300, 1e-6, 1e-4, 1e3}) {
    CcdOptions h = plain(BoundKind::Displacement);
    h.max_seconds = budget;
    const CcdResult r = hit.checker.query(hit.bar(), hit.wall(), h);
    ASSERT_NE(r.status, CcdStatus::Free) << budget;
    EXPECT_LE(r.toc, hit.trueToc()) << budget;
    EXPECT_GE(r.iterations, 1) << budget;
  }

  const CcdChecker boxes(Body::box(Vec3(1, 1, 1)), Body::box(Vec3(1, 1, 1)));
  CcdOptions tiny;
  tiny.max_seconds = 1e-300;
  const Motion moving = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(10, 0, 0), Vec3::Zero());
  EXPECT_EQ(boxes.query(moving, Motion::stationary(at(-1, 0, 0)), tiny).status, CcdStatus::InitialContact);
}

TEST(Loop, RejectsBadOptions) {
  const CcdChecker checker(Body::sphere(1.0), Body::sphere(1.0));
  EXPECT_THROW(checker.query(Motion(), Motion(), options(BoundKind::Displacement, 0.0)), Error);
  EXPECT_THROW(checker.query(Motion(), Motion(), options(BoundKind::Displacement, std::nan(""))), Error);
  EXPECT_THROW(checker.query(Motion(), Motion(), options(BoundKind::Displacement, 1e-4, 0)), Error);
  for (double seconds : {0.0, -1.0, std::nan("")}) {
    CcdOptions o;
    o.max_seconds = seconds;
    EXPECT_THROW(checker.query(Motion(), Motion(), o), Error) << seconds;
  }
  // A tolerance below the floating-point margin at these coordinates cannot be honoured; the
  // message gives the numbers readably and says which setting to change.
  try {
    checker.query(Motion::linearAngular(at(1e11, 0, 0), Vec3(1e11, 0, 0), Vec3(3, 0, 0), Vec3::Zero()),
                  Motion::stationary(at(1e11 + 3, 0, 0)), options(BoundKind::Displacement, 1e-3));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(what.find("CCD tolerance 0.001 is too small"), std::string::npos) << what;
    EXPECT_NE(what.find("--tolerance"), std::string::npos) << what;
    EXPECT_EQ(what.find("0.000"), std::string::npos) << what;  // not std::to_string's fixed six decimals
  }
}

// Checks a result against dense sampling of FCL's distance: no sampled contact before the
// reported toc (or at all, for "free"), and the bodies within the tolerance at the toc.
void expectCertified(const Body& a, const Motion& ma, const Body& b, const Motion& mb, const CcdResult& r,
                     double tolerance, const std::string& what) {
  const double end = r.collides ? r.toc : 1.0;
  for (int k = 0; k <= 300; ++k) {
    const double tau = end * k / 300.0;
    if (r.collides && tau >= r.toc) break;
    ASSERT_GT(testing::fclReferenceDistance(a, ma.poseAt(tau), b, mb.poseAt(tau)), 0.0)
        << "contact at " << tau << " before the reported " << toString(r.status) << " toc " << r.toc << ", " << what;
  }
  if (r.collides) {
    EXPECT_LE(testing::fclReferenceDistance(a, ma.poseAt(r.toc), b, mb.poseAt(r.toc)), tolerance * (1 + 1e-6)) << what;
  }
}

// Random scenes of meshes and primitives with multi-turn motions, checked against dense
// sampling of FCL's distance.
TEST(Loop, RandomScenesAgreeWithDenseSampling) {
  std::mt19937_64 rng(31);
  const Mesh knot = loadMesh(cdist::testing::projectMesh("torus_knot.ply"));
  const std::vector<Body> bodies = {Body::mesh(knot), Body::box(Vec3(0.5, 3.0, 0.3)), Body::capsule(0.2, 2.0),
                                    Body::mesh(testing::jaggedOctahedron(rng, 1.0)), Body::sphere(0.6),
                                    Body::cylinder(0.3, 1.5)};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int contacts = 0, frees = 0;
  const double tolerance = 1e-4;
  for (int trial = 0; trial < 48; ++trial) {
    const Body& a = bodies[trial % bodies.size()];
    const Body& b = bodies[(trial / 2 + 1) % bodies.size()];
    const CcdChecker checker(a, b);
    const double spin = (trial % 4 == 0 ? 20 : trial % 4 == 1 ? 4 : 1) * kPi;
    const Motion ma = Motion::screw(testing::randomPose(rng, 0.5), testing::randomVec(rng, 0.5),
                                    testing::randomVec(rng), spin * u(rng), 2 * u(rng));
    const Motion mb = Motion::linearAngular(testing::randomPose(rng) * at(4.5, 0, 0), testing::randomVec(rng),
                                            Vec3(-6 + u(rng), u(rng), u(rng)), testing::randomVec(rng));
    for (BoundKind bound : kBounds) {
      const CcdResult r = checker.query(ma, mb, options(bound, tolerance));
      ASSERT_NE(r.status, CcdStatus::Unresolved) << trial;
      expectCertified(a, ma, b, mb, r, tolerance, "trial " + std::to_string(trial) + " " + toString(bound));
      ++(r.collides ? contacts : frees);
    }
  }
  EXPECT_GT(contacts, 10);
  EXPECT_GT(frees, 10);
}

// A dynamics engine's steps: one motion cut into consecutive queries, each starting from the
// state the previous one ended with (CcdWarmStart). Every answer is certified as without it
// (the statuses may differ only on a near miss within the tolerance, where both are right);
// a state from another pair (indices beyond these hulls) is harmless.
TEST(Loop, WarmStartAcrossConsecutiveQueries) {
  std::mt19937_64 rng(43);
  const Mesh knot = loadMesh(cdist::testing::projectMesh("torus_knot.ply"));
  const Body mesh_a = Body::mesh(knot), mesh_b = Body::mesh(testing::jaggedOctahedron(rng, 1.0));
  const Body box_a = Body::box(Vec3(0.4, 2.0, 0.6)), box_b = Body::box(Vec3(1.0, 1.0, 1.0));
  const double tolerance = 1e-4;
  int steps = 0, collided = 0, warm_triangles = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const bool meshes = trial % 2 == 0;
    const Body& a = meshes ? mesh_a : box_a;
    const Body& b = meshes ? mesh_b : box_b;
    const CcdChecker checker(a, b);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // A slow pass close by: B drifts past A (the knot's radius is about 1.5) while both turn.
    const Motion ma = Motion::linearAngular(testing::randomPose(rng, 0.2), Vec3::Zero(), Vec3(0, 0.1 * u(rng), 0),
                                            Vec3(2 * u(rng), 2 * u(rng), 6 * u(rng)));
    const Motion mb = Motion::linearAngular(at(2.2 + 0.4 * u(rng), -3, 0.3 * u(rng)), Vec3(2.2, -3, 0), Vec3(0, 6, 0),
                                            Vec3(u(rng), 3 * u(rng), u(rng)));
    CcdWarmStart warm;
    if (trial == 1) warm = {1000000, 999999, 3, {7, 70000, 9, 0}, {800000, 1, 2, 0}, 123456, 654321};  // another pair's
    for (int k = 0; k < 40; ++k) {
      const Motion sa = ma.restricted(k / 40.0, (k + 1) / 40.0), sb = mb.restricted(k / 40.0, (k + 1) / 40.0);
      const CcdResult r = checker.query(sa, sb, options(BoundKind::Displacement, tolerance), warm);
      ASSERT_NE(r.status, CcdStatus::Unresolved);
      expectCertified(a, sa, b, sb, r, tolerance, "trial " + std::to_string(trial) + " step " + std::to_string(k));
      ++steps;
      collided += r.collides;
      warm_triangles += warm.triangle_a >= 0;
      if (r.status == CcdStatus::InitialContact) break;  // an engine would resolve it first
    }
  }
  EXPECT_GT(steps, 100);
  EXPECT_GT(collided, 0);
  EXPECT_GT(warm_triangles, 20);  // the mesh pairs carried their closest triangles over
}

TEST(Loop, BatchEqualsOneByOne) {
  std::mt19937_64 rng(41);
  const CcdChecker checker(Body::box(Vec3(0.3, 2.0, 0.3)), Body::sphere(0.5));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<CcdQuery> queries;
  for (int i = 0; i < 40; ++i)
    queries.push_back({testing::randomMotion(rng, 8 * kPi, i), Motion::stationary(at(1.5 * u01(rng), 0.5, 0))});
  std::vector<CcdResult> batch(queries.size());
  ccdBatch(checker, queries.data(), queries.size(), batch.data(), options(BoundKind::Displacement, 1e-5), 4);
  std::vector<const CcdChecker*> checkers(queries.size(), &checker);
  std::vector<CcdResult> multi(queries.size());
  ccdBatch(checkers.data(), queries.data(), queries.size(), multi.data(), options(BoundKind::Displacement, 1e-5));
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const CcdResult one = checker.query(queries[i].a, queries[i].b, options(BoundKind::Displacement, 1e-5));
    EXPECT_EQ(batch[i].status, one.status);
    EXPECT_EQ(multi[i].status, one.status);
    EXPECT_EQ(batch[i].distance_calls, one.distance_calls);
    if (one.collides) {
      EXPECT_EQ(batch[i].toc, one.toc);
    }
  }
}

// Primitive pairs far from the origin (a scene 10⁵ … 10⁷ away, as in a large world): FCL's GJK used
// to stop at a tolerance that grew with the coordinates and take a pair ~1e-4 apart for
// touching, reporting contact at a distance above the tolerance with the witness points at the
// origin. A round body spins about z next to a wall whose face passes its farthest point at
// a planned clearance: apart (3δ), grazing (1.01δ, 0.99δ) and overlapping (−0.01). At every
// offset: a contact's witnesses are points of the bodies within δ of each other, free answers
// only where the bodies never touch, and a hit is found no later than the first touch, with
// the gap there within δ (both in closed form).
TEST(Loop, PrimitivePairsFarFromTheOriginKeepTheirAnswers) {
  const double delta = 1e-4;
  struct Mover {
    Body body;
    double reach;  // largest distance of the body to its spin axis (z), lying along x
    double (*height)(double phi);  // its largest y after turning by phi (support along y)
  };
  const Mover movers[] = {
      {Body::cylinder(0.17, 0.3), std::hypot(0.15, 0.17),
       [](double phi) { return 0.15 * std::abs(std::sin(phi)) + 0.17 * std::abs(std::cos(phi)); }},
      {Body::capsule(0.05, 0.4), 0.25, [](double phi) { return 0.2 * std::abs(std::sin(phi)) + 0.05; }},
      {Body::box(Vec3(0.4, 0.2, 0.1)), std::hypot(0.2, 0.1),
       [](double phi) { return 0.2 * std::abs(std::sin(phi)) + 0.1 * std::abs(std::cos(phi)); }}};
  const Body walls[] = {Body::box(Vec3(6, 0.01, 6)), Body::cylinder(3.0, 0.02)};
  const Pose lying(Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitY()));  // the mover's own z along x
  const Pose facing(Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitX()));  // a disc wall's axis along y
  std::mt19937_64 rng(61);
  int contacts = 0;
  for (const Mover& m : movers) {
    for (int w = 0; w < 2; ++w) {
      const CcdChecker checker(m.body, walls[w]);
      const double half = w == 0 ? 0.005 : 0.01;  // the wall's half thickness along y
      for (double clearance : {3 * delta, 1.01 * delta, 0.99 * delta, -0.01}) {
        // The first contact of the overlapping case: the first turn at which the mover's height
        // reaches the wall's face (a fine scan, then bisection).
        double first_touch = 2.0;
        const double face = m.reach + clearance;
        for (double phi = 0; clearance < 0 && phi < 2 * kPi; phi += 1e-4) {
          if (m.height(phi + 1e-4) < face) continue;
          double lo = phi, hi = phi + 1e-4;
          for (int i = 0; i < 60; ++i) (m.height(0.5 * (lo + hi)) < face ? lo : hi) = 0.5 * (lo + hi);
          first_touch = hi / (2 * kPi);
          break;
        }
        for (double offset : {0.0, 1e4, 7.7e4, 1e5, 1e6, 1e7}) {
          const Pose g = Pose(Eigen::Translation3d(testing::randomVec(rng).normalized() * offset)) *
                         Pose(Eigen::Quaterniond::UnitRandom());  // (Eigen's global generator)
          const Pose start = g * (m.body.kind() == ShapeKind::Box ? Pose::Identity() : lying);
          const Motion spin = Motion::screw(start, g.translation(), g.linear() * Vec3::UnitZ(), 2 * kPi, 0.0);
          Pose wall_pose = Pose(Eigen::Translation3d(0, m.reach + clearance + half, 0));
          if (w == 1) wall_pose = wall_pose * facing;
          const Motion wall = Motion::stationary(g * wall_pose);
          const CcdResult r = checker.query(spin, wall, options(BoundKind::Displacement, delta));
          const std::string where = std::to_string(int(m.body.kind())) + "/" + std::to_string(w) + " clearance " +
                                    std::to_string(clearance) + " offset " + std::to_string(offset);
          ASSERT_NE(r.status, CcdStatus::Unresolved) << where;
          if (clearance > delta) {
            EXPECT_EQ(r.status, CcdStatus::Free) << where;
          }
          if (clearance < 0) {
            ASSERT_EQ(r.status, CcdStatus::Contact) << where;
          }
          if (r.status != CcdStatus::Contact) continue;
          ++contacts;
          const Pose qa = spin.poseAt(r.toc), qb = wall.poseAt(r.toc);
          const double margin = checker.distanceMargin(qa, qb);
          // (World points carry an ulp of the offset: 1.9e-9 at 1e7.)
          const double on_body = 1e-9 + 1e-15 * offset;
          EXPECT_LE(detail::pointToBody(m.body.impl(), qa, r.point_a), on_body) << where;
          EXPECT_LE(detail::pointToBody(walls[w].impl(), qb, r.point_b), on_body) << where;
          EXPECT_LE((r.point_a - r.point_b).norm(), delta + margin) << where;
          if (clearance < 0) {  // never later than the first touch; the gap at toc (closed form) within δ
            EXPECT_LE(r.toc, first_touch + 1e-12) << where;
            EXPECT_LE(face - m.height(2 * kPi * r.toc), delta + margin + 1e-12) << where;
          }
        }
      }
    }
  }
  EXPECT_GT(contacts, 24);
}

// Two bodies on the same motion (a gripper and its part) keep their distance: free in one
// turn however close (above δ), contact at τ = 0 when within δ — whichever way the motion is
// given, also about another centre on the same screw axis. A motion that differs in the last
// digit of its angle is nearly the same one: the relative-motion bound settles it as fast; the
// bodies' own bounds alone make the loop creep (this close, it may stop unresolved, but it
// never reports a contact).
TEST(Loop, BodiesOnTheSameMotionKeepTheirDistance) {
  const double delta = 1e-4;
  const CcdChecker checker(Body::box(Vec3(1, 1, 1)), Body::capsule(0.2, 1.0));
  const Vec3 axis_point(0.3, 0.1, 0), axis(0.2, 0.3, 1);
  for (double gap : {10.0, 1.01 * delta, 0.5 * delta}) {
    const Pose qa = Pose::Identity(), qb = at(0.5 + 0.2 + gap, 0, 0);  // capsule along z beside the box
    for (int kind = 0; kind < 3; ++kind) {
      // kind 2: B's screw is given about another point of the same axis.
      auto motion = [&](const Pose& start, double angle, bool is_b) {
        if (kind == 1) return Motion::linearAngular(start, axis_point, Vec3(1, -2, 0.5), Vec3(0, 0, angle));
        const Vec3 p = kind == 2 && is_b ? Vec3(axis_point + 2.5 * axis) : axis_point;
        return Motion::screw(start, p, axis, angle, 0.7);
      };
      const CcdOptions o = options(BoundKind::Displacement, delta);
      const CcdResult r = checker.query(motion(qa, 20 * kPi, false), motion(qb, 20 * kPi, true), o);
      const std::string where = "gap " + std::to_string(gap) + " kind " + std::to_string(kind);
      if (gap > delta) {
        EXPECT_EQ(r.status, CcdStatus::Free) << where;
        EXPECT_LE(r.iterations, 2) << where;
      } else {
        EXPECT_EQ(r.status, CcdStatus::InitialContact) << where;
        EXPECT_EQ(r.toc, 0.0) << where;
      }
      if (gap > delta) {
        const Motion near_b = motion(qb, std::nextafter(20 * kPi, 100.0), true);
        const CcdResult near = checker.query(motion(qa, 20 * kPi, false), near_b, o);
        EXPECT_EQ(near.status, CcdStatus::Free) << where;
        EXPECT_LE(near.iterations, 3) << where;
        CcdOptions own = options(BoundKind::Displacement, delta, 2000);
        own.relative_motion = false;
        const CcdResult creeping = checker.query(motion(qa, 20 * kPi, false), near_b, own);
        EXPECT_NE(creeping.status, CcdStatus::Contact) << where;
        if (gap < 1) {
          EXPECT_GT(creeping.iterations, 100) << where;
        }
      }
    }
  }
}

TEST(Loop, MovingTheWholeSceneRigidlyKeepsTheAnswer) {
  const BarScene scene(1.5, 4 * kPi);
  const CcdResult here = scene.checker.query(scene.bar(), scene.wall(), options(BoundKind::Displacement));
  std::mt19937_64 rng(51);
  for (int i = 0; i < 5; ++i) {
    const Pose g = testing::randomPose(rng, 30.0);
    // The same screw, carried by g: start g·q0, axis g·(axis).
    const Motion bar = Motion::screw(g, g.translation(), g.linear() * Vec3::UnitZ(), scene.angle, 0.0);
    const Motion wall = Motion::stationary(g * scene.wall().start());
    const CcdResult there = scene.checker.query(bar, wall, options(BoundKind::Displacement));
    EXPECT_EQ(there.status, here.status);
    EXPECT_NEAR(there.toc, here.toc, 1e-7);
  }
}

// A point set (a mesh without triangles: a scan) is its points. Reference: the least over the
// points of each one's exact distance to the other body — a box's clamp, a sphere's or
// capsule's core distance less the radius, a cylinder's radial and axial parts, every
// triangle of a mesh — with no tree, no FCL and no GJK. Static distances at random poses,
// then moving clouds against dense sampling of that reference (20,000 samples): no free
// answer where a sample penetrates, no time of contact after the first penetrating sample,
// and within δ (plus margin) at the reported time.
double pointToShape(const Body& shape, const Pose& q, const Vec3& world) {
  const Vec3 x = q.inverse(Eigen::Isometry) * world;
  const Vec3& s = shape.parameters();
  switch (shape.kind()) {
    case ShapeKind::Box: return (x.cwiseAbs() - 0.5 * s).cwiseMax(0.0).norm();
    case ShapeKind::Sphere: return std::max(0.0, x.norm() - s.x());
    case ShapeKind::Capsule: {
      const double z = std::clamp(x.z(), -0.5 * s.y(), 0.5 * s.y());
      return std::max(0.0, (x - Vec3(0, 0, z)).norm() - s.x());
    }
    case ShapeKind::Cylinder: {
      const double radial = std::max(0.0, std::hypot(x.x(), x.y()) - s.x()), axial = std::max(0.0, std::abs(x.z()) - 0.5 * s.y());
      return std::hypot(radial, axial);
    }
    case ShapeKind::Mesh: {
      const Mesh& m = shape.triangleMesh();
      double best = 1e300;
      for (const auto& t : m.triangles)
        best = std::min(best, (x - detail::closestOnTriangle(x, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]])).norm());
      return best;
    }
  }
  return 1e300;
}

double cloudDistance(const std::vector<Vec3>& cloud, const Pose& qa, const Body& other, const Pose& qb) {
  double best = 1e300;
  for (const Vec3& p : cloud) best = std::min(best, pointToShape(other, qb, qa * p));
  return best;
}

TEST(Loop, APointSetIsItsPoints) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 60; ++i) cloud.push_back(testing::randomVec(rng, 0.5));
  Mesh points;
  points.vertices = cloud;
  const Body scan = Body::mesh(points);
  const Body others[] = {Body::box(Vec3(0.6, 0.4, 0.5)), Body::sphere(0.3), Body::capsule(0.2, 0.6),
                         Body::cylinder(0.25, 0.5), Body::mesh(testing::boxMesh(Vec3(0.5, 0.7, 0.4)))};
  int contacts = 0, frees = 0;
  for (const Body& other : others) {
    const CcdChecker checker(scan, other);
    for (int k = 0; k < 40; ++k) {
      const Pose qa = testing::randomPose(rng, 1.0), qb = testing::randomPose(rng, 1.0);
      const double reference = cloudDistance(cloud, qa, other, qb);
      const Separation s = checker.separation(qa, qb);
      EXPECT_LE(s.lower, reference + 1e-12) << toString(other.kind()) << " " << k;
      // (GJK's tolerance for the cylinder: 1e-9 of the pair's extent.)
      EXPECT_NEAR(s.upper, reference, 1e-8 * (1 + reference)) << toString(other.kind()) << " " << k;
    }
    for (int k = 0; k < 12; ++k) {
      const Pose qb = testing::randomPose(rng, 0.3);
      // Odd k pass 1.1 to the side: near misses and frees.
      const Pose start = testing::at(2.0, k % 2 ? 1.1 : 0.0, 0) * testing::randomPose(rng, 0.3);
      const Motion a = Motion::linearAngular(start, start.translation(), Vec3(-3.0 - u01(rng), 0.4 * u01(rng), 0),
                                             testing::randomVec(rng, 6.0));
      const CcdResult r = checker.query(a, Motion::stationary(qb));
      double first = 2.0;
      for (int i = 0; i <= 20000 && first > 1; ++i)
        if (cloudDistance(cloud, a.poseAt(i / 20000.0), other, qb) <= 0) first = i / 20000.0;
      if (first <= 1) {
        ++contacts;
        EXPECT_TRUE(r.collides) << toString(other.kind()) << " " << k << ": penetrates at " << first;
        if (r.collides) {
          EXPECT_LE(r.toc, first) << toString(other.kind()) << " " << k;
        }
      }
      if (r.collides) {
        EXPECT_LE(cloudDistance(cloud, a.poseAt(r.toc), other, qb), 1.01e-4) << toString(other.kind()) << " " << k;
      } else {
        ++frees;
      }
    }
  }
  EXPECT_GT(contacts, 10);
  EXPECT_GT(frees, 5);
}

}  // namespace
}  // namespace cdist::ccd
