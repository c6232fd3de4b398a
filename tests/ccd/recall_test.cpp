// Distance reuse across turns (ccd/src/distance_recall.hpp, CcdOptions::reuse_distances).
// The recalled bounds never exceed what they bound: the distance, or the gap of the same
// slab, a turn or more later, on random multi-turn motions of both bodies. The loop that steps
// on them agrees with the ground truth on free and colliding spins — including a hit several
// turns in, after the first turns' distances were reused — and evaluates fewer distances than
// without reuse.
#include <cdist/ccd/ccd.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "distance_recall.hpp"
#include "ground_truth.hpp"
#include "test_helpers.hpp"
#include "truth_cases.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;

// min over A of d·x − max over B of d·x for the placed vertex sets.
double slabGap(const Mesh& a, const Pose& qa, const Mesh& b, const Pose& qb, const Vec3& d) {
  double low = INFINITY, high = -INFINITY;
  for (const Vec3& p : a.vertices) low = std::min(low, d.dot(qa * p));
  for (const Vec3& p : b.vertices) high = std::max(high, d.dot(qb * p));
  return low - high;
}

double vertexDistance(const Mesh& a, const Pose& qa, const Mesh& b, const Pose& qb) {
  double best = INFINITY;
  for (const Vec3& p : a.vertices)
    for (const Vec3& q : b.vertices) best = std::min(best, (qa * p - qb * q).norm());
  return best;
}

// Each body: a point set (its vertices; the recalled bounds are about points, so the vertex
// distance and the vertex slab are what they must bound) moving by a multi-turn screw or
// linear + angular motion; B sometimes static.
TEST(DistanceRecall, RecalledBoundsNeverExceedTheDistanceOrTheSlabGap) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Mesh ma = testing::jaggedOctahedron(rng, 1.0), mb = testing::boxMesh(Vec3(0.8, 2.0, 0.5));
    const Body a = Body::mesh(ma), b = Body::mesh(mb);
    const double turns = trial % 3 == 0 ? 10.0 : trial % 3 == 1 ? 2.0 : 0.8;
    const Motion motion_a = testing::randomMotion(rng, 2 * kPi * turns, trial % 2);
    const Motion motion_b = trial % 4 == 0 ? testing::randomMotion(rng, 2 * kPi * 3, trial % 2)
                                           : Motion::stationary(testing::randomPose(rng) * Pose(Eigen::Translation3d(3, 0, 0)));
    const detail::SlabMotion sa(motionBound(a, motion_a), motion_a), sb(motionBound(b, motion_b), motion_b);
    detail::DistanceRecall recall(sa, sb);
    if (!recall.usable()) continue;
    // Log the exact vertex distance and a slab along the line of centres at a few times.
    std::vector<double> times;
    for (int j = 0; j < 40; ++j) times.push_back(0.5 * u(rng));
    std::sort(times.begin(), times.end());
    for (double t : times) {
      const Pose qa = motion_a.poseAt(t), qb = motion_b.poseAt(t);
      const Vec3 d = (qa.translation() - qb.translation()).normalized();
      recall.record(t, vertexDistance(ma, qa, mb, qb), slabGap(ma, qa, mb, qb, d), d);
    }
    std::vector<double> later;  // the loop only recalls ahead of its log, at growing times
    for (int k = 0; k < 60; ++k) later.push_back(0.5 + 0.5 * u(rng));
    std::sort(later.begin(), later.end());
    for (double t : later) {
      detail::DistanceRecall::Recall plain, slab;
      recall.recall(t, plain, slab);
      const Pose qa = motion_a.poseAt(t), qb = motion_b.poseAt(t);
      if (plain.lower > -1.0) {
        EXPECT_LE(plain.lower, vertexDistance(ma, qa, mb, qb) + 1e-12) << trial << " " << t;
        ++checked;
      }
      if (slab.lower > -1.0) {
        EXPECT_LE(slab.lower, slabGap(ma, qa, mb, qb, slab.direction) + 1e-12) << trial << " " << t;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 200);
}

// The recall's chord (a polynomial after reducing the angle by multiples of π) is never below
// the chord 2 |sin(σ|ω|/2)| (evaluated in long double) and exceeds it by a hair: at and
// around every multiple of π up to 40 turns, at the polynomial's end (r = 1/2) and beyond.
TEST(DistanceRecall, ChordIsBoundedFromAboveTightly) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near_multiple = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    MotionBound m;
    m.eta = 1.0;
    m.omega = 1.0 + 250 * u(rng);
    const double half_turns = std::floor(80 * u(rng) * u(rng));
    const double offset = trial % 2 ? (u(rng) - 0.5) * std::pow(10.0, -12 * u(rng)) : (u(rng) - 0.5) * 1.6;
    const double sigma = std::max(0.0, (half_turns * kPi + offset) * 2 / m.omega) * (trial % 3 ? 1 : -1);
    const long double exact = 2 * std::abs(std::sin(0.5L * std::abs(static_cast<long double>(sigma)) * m.omega));
    const double bound = detail::DistanceRecall::chordFromAbove(m, sigma);
    ASSERT_GE(static_cast<long double>(bound), exact) << trial << " sigma " << sigma;
    const double y = 0.5 * std::abs(sigma) * m.omega;
    EXPECT_LE(bound, static_cast<double>(exact) * (1 + 1e-10) + 1e-14 * (y + 1)) << trial;
    if (std::abs(offset) < 1e-6) ++near_multiple;
  }
  EXPECT_GT(near_multiple, 10000);
  MotionBound still;  // no rotation term
  EXPECT_EQ(detail::DistanceRecall::chordFromAbove(still, 0.3), 0.0);
}

TEST(DistanceRecall, NoRecallWithoutAFullTurnOrWithTheTrajectoryBound) {
  const Body bar = Body::box(Vec3(4, 0.2, 0.2)), wall = Body::box(Vec3(20, 1, 4));
  const Motion spin = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), 2 * kPi * 10, 0.0);
  const Motion quarter = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), 0.5 * kPi, 0.0);
  const Motion still = Motion::stationary(Pose(Eigen::Translation3d(0, 2.6, 0)));
  const detail::SlabMotion w(motionBound(wall, still), still);
  EXPECT_TRUE(detail::DistanceRecall(detail::SlabMotion(motionBound(bar, spin), spin), w).usable());
  EXPECT_FALSE(detail::DistanceRecall(detail::SlabMotion(motionBound(bar, quarter), quarter), w).usable());
  EXPECT_FALSE(detail::DistanceRecall(w, w).usable());
  CcdOptions o;
  o.swept_sets = false;
  o.bound = BoundKind::Trajectory;
  const CcdChecker checker(bar, wall);
  EXPECT_EQ(checker.query(spin, still, o).reused_steps, 0);
  o.bound = BoundKind::Displacement;
  EXPECT_GT(checker.query(spin, still, o).reused_steps, 0);
  o.reuse_distances = false;
  EXPECT_EQ(checker.query(spin, still, o).reused_steps, 0);
}

// A bar of half-length 2 spinning ten turns about z while its axis drifts towards a wall (the
// face at y = w): after some turns its corner reaches the wall. With reuse the loop must find
// the same first contact (never later than the ground truth's), with fewer evaluations.
TEST(DistanceRecallLoop, DriftingSpinHitsAWallAfterSeveralTurns) {
  const Vec3 bar_sides(4.0, 0.2, 0.2), wall_sides(20, 1, 4);
  const CcdChecker checker(Body::box(bar_sides), Body::box(wall_sides));
  for (double w : {2.3, 2.5, 2.7}) {
    const Pose wall_pose(Eigen::Translation3d(0, w + 0.5, 0));
    const Vec3 drift(0, 0.8, 0), spin(0, 0, 2 * kPi * 10);
    const Motion bar = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), drift, spin);
    truth::TruthScene ts;
    ts.a = truth::boxBody(bar_sides), ts.a.pose = Pose::Identity();
    ts.a.motion = truth::linearAngularMotion(Vec3::Zero(), drift, spin);
    ts.b = truth::boxBody(wall_sides), ts.b.pose = wall_pose, ts.b.motion = truth::staticMotion();
    const truth::TruthResult tr = truth::groundTruth(ts);
    ASSERT_TRUE(tr.collides) << w;
    ASSERT_GT(tr.toc_lo, 0.2) << w;  // after two turns at least
    CcdOptions o;
    o.tolerance = 1e-4;
    o.swept_sets = false;
    const CcdResult reused = checker.query(bar, Motion::stationary(wall_pose), o);
    o.reuse_distances = false;
    const CcdResult plain = checker.query(bar, Motion::stationary(wall_pose), o);
    for (const CcdResult& r : {reused, plain}) {
      ASSERT_EQ(r.status, CcdStatus::Contact) << w;
      EXPECT_LE(r.toc, tr.toc_hi) << w;
      EXPECT_GE(r.toc, tr.toc_lo - 1e-3) << w;
      EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << w;
    }
    EXPECT_GT(reused.reused_steps, 0) << w;
    EXPECT_LT(reused.iterations, plain.iterations) << w;
  }
}

// Random multi-turn scenes of meshes and primitives, both bodies moving in a third of them,
// with reuse and without the swept-set certificate, against the ground truth.
TEST(DistanceRecallLoop, RandomSpinsAgreeWithTheGroundTruth) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<testing::TruthCase> cases = testing::meshBoxCapsule(rng);
  int hits = 0, frees = 0, reused = 0;
  for (int trial = 0; trial < 90; ++trial) {
    const testing::TruthCase& a = cases[trial % cases.size()];
    const testing::TruthCase& b = cases[(trial / 3) % cases.size()];
    const CcdChecker checker(a.body, b.body);
    const Pose qa = testing::randomPose(rng, 0.3);
    const Pose qb = testing::randomPose(rng) * Pose(Eigen::Translation3d(2.0 + 0.8 * u(rng), 0, 0));
    const Vec3 axis_point = qa.translation() + testing::randomVec(rng, 0.2), axis = testing::randomVec(rng).normalized();
    const double angle = 2 * kPi * (trial % 2 ? 10.0 : 3.0) * (u(rng) < 0 ? -1 : 1), slide = 0.3 * u(rng);
    const bool both = trial % 3 == 0;
    const Vec3 wb = both ? Vec3(testing::randomVec(rng, 2 * kPi)) : Vec3::Zero();
    truth::TruthScene ts;
    ts.a = a.truth, ts.a.pose = qa, ts.a.motion = truth::screwMotion(axis_point, axis, angle, slide);
    ts.b = b.truth, ts.b.pose = qb;
    ts.b.motion = both ? truth::linearAngularMotion(qb.translation(), Vec3::Zero(), wb) : truth::staticMotion();
    bool contact0 = false;
    truth::separationAt(ts, 0.0, &contact0);
    if (contact0) continue;
    const truth::TruthResult tr = truth::groundTruth(ts);
    ASSERT_FALSE(tr.exhausted) << trial;
    CcdOptions o;
    o.tolerance = 1e-4;
    o.swept_sets = false;
    const Motion ma = Motion::screw(qa, axis_point, axis, angle, slide);
    const Motion mb = both ? Motion::linearAngular(qb, qb.translation(), Vec3::Zero(), wb) : Motion::stationary(qb);
    const CcdResult r = checker.query(ma, mb, o);
    reused += r.reused_steps;
    ASSERT_NE(r.status, CcdStatus::Unresolved) << trial;
    if (tr.collides) {
      ++hits;
      EXPECT_TRUE(r.collides) << trial;
      if (r.collides) {
        EXPECT_LE(r.toc, tr.toc_hi) << trial;
      }
    } else {
      ++frees;
      if (!tr.grazing) {
        EXPECT_FALSE(r.collides) << trial;
      }
    }
    if (r.collides) {
      EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << trial;
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(frees, 10);
  EXPECT_GT(reused, 100);
}

}  // namespace
}  // namespace cdist::ccd
