// Periodic configurations (ccd/src/periodic_motion.hpp, CcdOptions::periodicity): a body
// spinning in place next to a static one repeats its configuration every turn, so the loop
// stops after the first. Checked against the ground truth over the whole interval (every turn
// sampled, not one): random spins of meshes and primitives, either body spinning, as screws
// and as linear + angular motions; a 318-turn spin next to a fixture that the loop without
// periodicity cannot finish within its iteration budget; and the motions that do not repeat
// (a slide along the axis, both bodies moving, less than a turn) are left to the full loop.
#include <cdist/ccd/ccd.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ground_truth.hpp"
#include "periodic_motion.hpp"
#include "test_helpers.hpp"
#include "truth_cases.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;

TEST(PeriodicHorizon, OnlyASpinInPlaceNextToAStaticBodyRepeats) {
  const Pose start = testing::at(0.3, -0.2, 0.1);
  const Motion still = Motion::stationary(testing::at(3, 0, 0));
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  const Motion spin = Motion::screw(start, Vec3(0.1, 0, 0), axis, 2 * kPi * 7, 0.0);
  EXPECT_NEAR(detail::periodicHorizon(spin, still), 1.0 / 7, 1e-8);
  EXPECT_NEAR(detail::periodicHorizon(still, spin), 1.0 / 7, 1e-8);
  // At least the exact period: a relative 1e-9 beyond 2π / |ω|.
  EXPECT_GE(detail::periodicHorizon(spin, still), 2 * kPi / spin.angle());
  const Motion about_centre = Motion::linearAngular(start, Vec3(1, 1, 1), Vec3::Zero(), axis * -30.0);
  EXPECT_NEAR(detail::periodicHorizon(still, about_centre), 2 * kPi / 30, 1e-9);
  // Not periodic: a slide along the axis (however small), a centre that moves, both bodies
  // moving, a turn or less, a spin too fast for the loop's times to resolve.
  EXPECT_EQ(detail::periodicHorizon(Motion::screw(start, Vec3::Zero(), axis, 50.0, 1e-12), still), 1.0);
  EXPECT_EQ(detail::periodicHorizon(Motion::linearAngular(start, Vec3::Zero(), Vec3(0, 0, 1e-300), axis * 50), still),
            1.0);
  EXPECT_EQ(detail::periodicHorizon(spin, Motion::screw(testing::at(3, 0, 0), Vec3::Zero(), axis, 1e-9, 0.0)), 1.0);
  EXPECT_EQ(detail::periodicHorizon(Motion::screw(start, Vec3::Zero(), axis, 2 * kPi, 0.0), still), 1.0);
  EXPECT_EQ(detail::periodicHorizon(Motion::screw(start, Vec3::Zero(), axis, 1e201, 0.0), still), 1.0);
  EXPECT_EQ(detail::periodicHorizon(still, still), 1.0);
  EXPECT_LT(detail::periodicHorizon(Motion::screw(start, Vec3::Zero(), axis, 1e200, 0.0), still), 1e-199);
}

// A capsule of length 2 tilted by 45° spinning 2000 rad (318 turns) about z, next to a small
// box at (0.7, 0, 0.5): at height z the capsule's axis is |z| from the spin axis, so it
// passes the box's nearest edge (r, z) = (0.65, 0.55) at (0.65 − 0.55)/√2 − 0.05 ≈ 0.021 on
// every turn. The swept set (a cylinder about z) holds the box, so only the loop can decide:
// each turn costs it ~75 steps, 24,000 in all, beyond the default budget of 10,000.
TEST(PeriodicLoop, ThreeHundredTurnsNextToAFixtureCostOneTurn) {
  const double angle = 2000.0;
  const Pose tilted(Eigen::AngleAxisd(0.25 * kPi, Vec3::UnitY()));
  const Pose box_pose = testing::at(0.7, 0, 0.5);
  const CcdChecker checker(Body::capsule(0.05, 2.0), Body::box(Vec3(0.1, 0.1, 0.1)));
  const Motion spin = Motion::screw(tilted, Vec3::Zero(), Vec3::UnitZ(), angle, 0.0);
  const Motion fixture = Motion::stationary(box_pose);
  truth::TruthScene ts;
  ts.a = truth::capsuleBody(0.05, 2.0), ts.a.pose = tilted;
  ts.a.motion = truth::screwMotion(Vec3::Zero(), Vec3::UnitZ(), angle, 0.0);
  ts.b = truth::boxBody(Vec3(0.1, 0.1, 0.1)), ts.b.pose = box_pose, ts.b.motion = truth::staticMotion();
  const truth::TruthResult tr = truth::groundTruth(ts);
  ASSERT_FALSE(tr.collides);
  ASSERT_FALSE(tr.grazing || tr.exhausted);
  ASSERT_GT(tr.min_distance, 0.015);
  ASSERT_LT(tr.min_distance, 0.025);

  CcdOptions o;
  for (BoundKind bound : {BoundKind::Displacement, BoundKind::Trajectory}) {
    o.bound = bound;
    const CcdResult r = checker.query(spin, fixture, o);
    EXPECT_EQ(r.status, CcdStatus::Free);
    EXPECT_NEAR(r.period, 2 * kPi / angle, 1e-9);
    EXPECT_EQ(r.swept_checks, 0);  // the swept set was never apart from the box
    EXPECT_LT(r.iterations + r.reused_steps, 200);
    // The same pair swapped: the box is A.
    const CcdResult swapped = CcdChecker(Body::box(Vec3(0.1, 0.1, 0.1)), Body::capsule(0.05, 2.0)).query(fixture, spin, o);
    EXPECT_EQ(swapped.status, CcdStatus::Free);
    EXPECT_GT(swapped.period, 0.0);
  }
  o.bound = BoundKind::Displacement;
  o.periodicity = false;
  const CcdResult walked = checker.query(spin, fixture, o);
  EXPECT_EQ(walked.status, CcdStatus::Unresolved);
  EXPECT_EQ(walked.period, 0.0);
  o.max_iterations = 1'000'000;
  EXPECT_EQ(checker.query(spin, fixture, o).status, CcdStatus::Free);
}

// A bar spinning 200 turns, its corner reaching a ball in the first turn: the first contact is
// found there (never later than the truth's), as without periodicity.
TEST(PeriodicLoop, AHitIsFoundInTheFirstTurn) {
  const Vec3 bar_sides(7.0, 0.2, 0.2);
  const CcdChecker checker(Body::box(bar_sides), Body::sphere(0.5));
  const double angle = 2 * kPi * 200;
  const Motion spin = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, angle));
  const Pose ball = testing::at(0, 3.0, 0);
  truth::TruthScene ts;
  ts.a = truth::boxBody(bar_sides), ts.a.pose = Pose::Identity();
  ts.a.motion = truth::linearAngularMotion(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, angle));
  ts.b = truth::sphereBody(0.5), ts.b.pose = ball, ts.b.motion = truth::staticMotion();
  const truth::TruthResult tr = truth::groundTruth(ts);
  ASSERT_TRUE(tr.collides);
  CcdOptions o;
  for (bool periodic : {true, false}) {
    o.periodicity = periodic;
    const CcdResult r = checker.query(spin, Motion::stationary(ball), o);
    ASSERT_EQ(r.status, CcdStatus::Contact) << periodic;
    EXPECT_LE(r.toc, tr.toc_hi) << periodic;
    EXPECT_GE(r.toc, tr.toc_lo - 1e-4) << periodic;
    EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << periodic;
    EXPECT_EQ(r.period > 0, periodic);
  }
}

// Random spins in place (1.3 to 25 turns) of meshes and primitives next to a static body, the
// spinner A or B, as screws without slide and as linear + angular motions about a fixed
// centre, near enough that many hit and many pass within a fraction of their size. Each
// answer, with the library's defaults and with the plain loop plus periodicity, against the
// ground truth over all of [0, 1].
TEST(PeriodicLoop, RandomSpinsInPlaceAgreeWithTheGroundTruth) {
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<testing::TruthCase> cases = testing::meshBoxCapsule(rng);
  const double turns[] = {1.3, 3.0, 10.0, 25.0};
  int hits = 0, frees = 0, near_frees = 0, checked = 0;
  for (int trial = 0; trial < 96; ++trial) {
    const testing::TruthCase& spinner = cases[trial % 3];
    const testing::TruthCase& other = cases[(trial / 3) % 3];
    const bool spinner_is_a = trial % 2 == 0;
    const Pose qs = testing::randomPose(rng, 0.3);
    const Pose qo = testing::randomPose(rng) * Pose(Eigen::Translation3d(1.8 + 0.8 * u(rng), 0, 0));
    const Vec3 centre = qs.translation() + testing::randomVec(rng, 0.2), axis = testing::randomVec(rng).normalized();
    const double angle = 2 * kPi * turns[(trial / 9) % 4] * (u(rng) < 0 ? -1 : 1);
    const bool as_screw = (trial / 2) % 2 == 0;
    const Motion spin = as_screw ? Motion::screw(qs, centre, axis, angle, 0.0)
                                 : Motion::linearAngular(qs, centre, Vec3::Zero(), axis * angle);
    const Motion still = Motion::stationary(qo);
    truth::TruthScene ts;
    truth::TruthBody& ts_spinner = spinner_is_a ? ts.a : ts.b;
    truth::TruthBody& ts_other = spinner_is_a ? ts.b : ts.a;
    ts_spinner = spinner.truth, ts_spinner.pose = qs;
    ts_spinner.motion = as_screw ? truth::screwMotion(centre, axis, angle, 0.0)
                                 : truth::linearAngularMotion(centre, Vec3::Zero(), axis * angle);
    ts_other = other.truth, ts_other.pose = qo, ts_other.motion = truth::staticMotion();
    bool contact0 = false;
    truth::separationAt(ts, 0.0, &contact0);
    if (contact0) continue;
    const truth::TruthResult tr = truth::groundTruth(ts);
    ASSERT_FALSE(tr.exhausted) << trial;
    const CcdChecker checker = spinner_is_a ? CcdChecker(spinner.body, other.body) : CcdChecker(other.body, spinner.body);
    CcdOptions plain;
    plain.tolerance = 1e-4;
    plain.swept_sets = false;
    plain.reuse_distances = false;
    plain.relative_motion = false;
    const CcdOptions defaults = [] {
      CcdOptions o;
      o.tolerance = 1e-4;
      return o;
    }();
    for (const CcdOptions& o : {defaults, plain}) {
      const CcdResult r = spinner_is_a ? checker.query(spin, still, o) : checker.query(still, spin, o);
      ++checked;
      ASSERT_NE(r.status, CcdStatus::Unresolved) << trial;
      EXPECT_NEAR(r.period, 1.0 / turns[(trial / 9) % 4], 1e-8) << trial;
      if (tr.collides) {
        EXPECT_TRUE(r.collides) << trial;
        if (r.collides) {
          EXPECT_LE(r.toc, tr.toc_hi) << trial;
        }
      } else if (!tr.grazing) {
        EXPECT_FALSE(r.collides) << trial;
      }
      if (r.collides) {
        EXPECT_LE(r.toc, r.period) << trial;  // a first contact lies in the first period
        EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << trial;
      }
    }
    if (tr.collides) ++hits;
    else ++frees, near_frees += tr.min_distance < 0.2;
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(frees, 15);
  EXPECT_GT(near_frees, 5);
  EXPECT_GT(checked, 120);
}

}  // namespace
}  // namespace cdist::ccd
