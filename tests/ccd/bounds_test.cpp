// Motion bounds (bounds.hpp). Validity: over random bodies of every shape and random
// motions (up to 20π of rotation per interval), no sampled point of the body moves further
// than λ (or μ) during any sub-interval [t, t + Δ] — checked at dense times inside it, not
// only at its end — and λ ≤ μ. Exactness: for a screw turning ≤ π the displacement bound is
// attained by a hull vertex (Eq. 5 is the exact maximum). Step inversion: the step is
// feasible and maximal to 1e-9 (also for the small steps near contact, where λ is inverted on
// a polynomial upper bound), and saturates for a pure rotation with a large budget.
#include <cdist/ccd/bounds.hpp>
#include <cdist/error.hpp>

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;
using testing::randomMotion;
using testing::randomVec;

std::vector<Body> sampleBodies(std::mt19937_64& rng) {
  return {Body::mesh(testing::jaggedOctahedron(rng, 1.3)), Body::box(Vec3(0.4, 2.0, 1.1)), Body::sphere(0.7),
          Body::capsule(0.3, 1.8), Body::cylinder(0.5, 1.2)};
}

TEST(Bounds, NoSampledPointMovesFurtherThanTheBound) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto bodies = sampleBodies(rng);
  for (int trial = 0; trial < 150; ++trial) {
    const Body& body = bodies[trial % bodies.size()];
    const double max_angle = trial % 3 == 0 ? 20 * kPi : (trial % 3 == 1 ? 2 * kPi : kPi);
    const Motion motion = randomMotion(rng, max_angle, trial / 5);
    const MotionBound bound = motionBound(body, motion);
    const double t = u(rng), delta = (1.0 - t) * u(rng);
    const double lambda = bound.displacement(delta), mu = bound.trajectory(delta);
    EXPECT_LE(lambda, mu * (1 + 1e-12) + 1e-15);
    const auto points = testing::surfaceSample(body, rng, 120);
    const Pose qt = motion.poseAt(t);
    double worst = 0;
    for (int k = 1; k <= 200; ++k) {
      const Pose qs = motion.poseAt(t + delta * k / 200.0);
      for (const Vec3& p : points) worst = std::max(worst, (qs * p - qt * p).norm());
    }
    EXPECT_LE(worst, lambda * (1 + 1e-10) + 1e-12) << "trial " << trial << " kind " << toString(motion.kind());
  }
}

// displacementAt(σ): how far a point can be at t + σ from where it was at t — at that one
// instant, for σ of either sign and any number of turns; never above λ(|σ|), and back to 0
// after a full turn of a pure rotation.
TEST(Bounds, DisplacementAtBoundsEveryPointAtThatInstant) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto bodies = sampleBodies(rng);
  for (int trial = 0; trial < 150; ++trial) {
    const Body& body = bodies[trial % bodies.size()];
    const Motion motion = randomMotion(rng, trial % 2 ? 20 * kPi : 4 * kPi, trial / 5);
    const MotionBound bound = motionBound(body, motion);
    const auto points = testing::surfaceSample(body, rng, 120);
    for (int k = 0; k < 20; ++k) {
      const double t = u(rng), sigma = u(rng) - t;  // t + σ ∈ [0, 1]
      const Pose qt = motion.poseAt(t), qs = motion.poseAt(t + sigma);
      double worst = 0;
      for (const Vec3& p : points) worst = std::max(worst, (qs * p - qt * p).norm());
      const double at = bound.displacementAt(sigma);
      EXPECT_LE(worst, at * (1 + 1e-10) + 1e-12) << "trial " << trial << " sigma " << sigma;
      EXPECT_LE(at, bound.displacement(std::abs(sigma)) * (1 + 1e-12) + 1e-15);
      EXPECT_EQ(at, bound.displacementAt(-sigma));
    }
  }
  const Body bar = Body::box(Vec3(4, 0.2, 0.2));
  const MotionBound spin = motionBound(bar, Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), 20 * kPi, 0.0));
  EXPECT_NEAR(spin.displacementAt(0.1), 0.0, 1e-12);        // one full turn
  EXPECT_NEAR(spin.displacementAt(0.05), 2 * spin.eta, 1e-12);  // half a turn: the diameter
}

TEST(Bounds, DisplacementBoundIsExactForScrewsUpToHalfATurn) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Body body = Body::mesh(testing::jaggedOctahedron(rng, 2.0));
  for (int trial = 0; trial < 50; ++trial) {
    const Motion m = Motion::screw(testing::randomPose(rng), randomVec(rng), randomVec(rng), kPi * u(rng), u(rng));
    const MotionBound bound = motionBound(body, m);
    const double t = 0.5 * u(rng), delta = 0.5 * u(rng);
    double attained = 0;
    for (const Vec3& p : body.dispModel().hull().vertices)
      attained = std::max(attained, (m.poseAt(t + delta) * p - m.poseAt(t) * p).norm());
    EXPECT_NEAR(attained, bound.displacement(delta), 1e-10 * (1 + attained));
  }
}

TEST(Bounds, SeveralTurnsSaturateAtTwiceEta) {
  // A bar of half-length 1 spinning 20π about its centre: λ = 2η = 2 for any Δ ≥ 1/20
  // (half a turn); μ grows without bound (20π η Δ).
  const Body bar = Body::box(Vec3(2.0, 0.0 + 1e-9, 1e-9));
  const Motion spin = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), 20 * kPi, 0.0);
  const MotionBound b = motionBound(bar, spin);
  EXPECT_NEAR(b.eta, 1.0, 1e-8);
  EXPECT_NEAR(b.displacement(1.0), 2.0, 1e-8);
  EXPECT_NEAR(b.displacement(0.05), 2.0, 1e-8);
  EXPECT_NEAR(b.displacement(0.025), 2.0 * std::sin(kPi / 4), 1e-8);
  EXPECT_NEAR(b.trajectory(1.0), 20 * kPi, 1e-6);
  EXPECT_NEAR(b.displacementLimit(), 2.0, 1e-8);
}

TEST(Bounds, StaticAndTranslatingBodies) {
  const Body box = Body::box(Vec3(1, 2, 3));
  const MotionBound still = motionBound(box, Motion::stationary(Pose::Identity()));
  EXPECT_EQ(still.displacement(1.0), 0.0);
  EXPECT_EQ(still.trajectory(1.0), 0.0);
  const MotionBound slide = motionBound(box, Motion::screwTo(Pose::Identity(), Pose(Eigen::Translation3d(3, 4, 0))));
  EXPECT_NEAR(slide.displacement(0.5), 2.5, 1e-12);
  EXPECT_NEAR(slide.trajectory(0.5), 2.5, 1e-12);
}

// A rotation vector of subnormal components (found by an audit, 2026-12-25): its length
// rounds to a few units of 4.9e-324, so ω / |ω| was 0.87 long, the translation's split along
// and across the axis came out 21 % short, and a step went through a wall. The bound must
// never be below the translation itself, and the axis must be a unit vector.
TEST(Bounds, SubnormalRotationsStillBoundTheTranslation) {
  const Body box = Body::box(Vec3(1, 2, 3));
  const double tiny = 4.9406564584124654e-324;
  for (const Vec3& omega : {Vec3(tiny, tiny, tiny), Vec3(3 * tiny, -tiny, 0), Vec3(0, 0, 7 * tiny), Vec3(1e-310, 2e-310, -1e-310)}) {
    const Vec3 v(1, 1, 1);
    const Motion m = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), v, omega);
    EXPECT_NEAR(m.axis().norm(), 1.0, 1e-15) << omega.transpose();
    const MotionBound bound = motionBound(box, m);
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory})
      for (double delta : {1.0, 0.5, 1e-3}) EXPECT_GE(bound(kind, delta), delta * v.norm() * (1 - 1e-15)) << omega.transpose();
  }
  EXPECT_EQ(Motion::stationary(Pose::Identity()).axis(), Vec3::Zero());
}

TEST(Bounds, StepIsFeasibleAndMaximal) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto bodies = sampleBodies(rng);
  for (int trial = 0; trial < 400; ++trial) {
    const MotionBound a = motionBound(bodies[trial % 5], randomMotion(rng, 20 * kPi, trial));
    const MotionBound b = motionBound(bodies[(trial / 5) % 5], randomMotion(rng, 4 * kPi, trial + 1));
    const double budget = std::pow(10.0, -4 + 5 * u(rng)), max_delta = u(rng);
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      const double step = maxStep(a, b, kind, budget, max_delta);
      ASSERT_GE(step, 0.0);
      ASSERT_LE(step, max_delta);
      EXPECT_LE(a(kind, step) + b(kind, step), budget) << trial;
      if (step < max_delta) {
        const double beyond = std::min(max_delta, step * (1 + 1e-9) + 1e-300);
        EXPECT_GT(a(kind, beyond) + b(kind, beyond), budget) << trial << " " << toString(kind);
      }
    }
    // The displacement bound never allows a shorter step than the trajectory bound.
    EXPECT_GE(maxStep(a, b, BoundKind::Displacement, budget, max_delta),
              maxStep(a, b, BoundKind::Trajectory, budget, max_delta) * (1 - 1e-12));
  }
}

// The λ step inversion searches on a polynomial upper bound of the chord for turns of up to
// 1 radian per step: steps from near contact (a turn of 1e-7 rad) to past the switch (3 rad),
// with and without motion along the axis, must stay feasible for λ itself and maximal.
TEST(Bounds, StepIsFeasibleAndMaximalForSmallAndMediumTurns) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near_switch = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    MotionBound a, b;
    a.eta = 0.1 + 2 * u(rng), a.omega = 0.5 + 60 * u(rng);
    b.eta = trial % 3 == 0 ? 0.0 : 0.1 + 2 * u(rng), b.omega = b.eta > 0 ? 0.5 + 30 * u(rng) : 0.0;
    if (trial % 2 == 1) a.v_perp = 3 * u(rng), b.v_perp = trial % 4 == 1 ? 2 * u(rng) : 0.0;
    if (trial % 5 >= 3) a.v_par = 2 * u(rng);
    // A budget for which A turns by about x = 10^(-7 … 0.5) radians over the step.
    const double x = std::pow(10.0, -7 + 7.5 * u(rng));
    const double budget = x * (a.eta + b.eta * b.omega / a.omega + (a.v_perp + b.v_perp + a.v_par) / a.omega);
    const double step = maxStep(a, b, BoundKind::Displacement, budget, 1.0);
    ASSERT_GT(step, 0.0);
    ASSERT_LE(a.displacement(step) + b.displacement(step), budget) << trial;
    if (step < 1.0) {
      const double beyond = step * (1 + 1e-9);
      EXPECT_GT(a.displacement(beyond) + b.displacement(beyond), budget) << trial << " angle " << step * a.omega;
    }
    // (Never shorter than μ's step, but for the 1e-14 of the budget that λ's search keeps in hand.)
    EXPECT_GE(step, maxStep(a, b, BoundKind::Trajectory, budget, 1.0) * (1 - 1e-13)) << trial;
    if (std::abs(step * std::max(a.omega, b.omega) - 1.0) < 0.1) ++near_switch;
  }
  EXPECT_GT(near_switch, 200);  // the polynomial's end is exercised
}

TEST(Bounds, StepSaturatesForAPureRotation) {
  MotionBound spin;
  spin.eta = 1.0;
  spin.omega = 100.0;
  const MotionBound still;
  EXPECT_EQ(maxStep(spin, still, BoundKind::Displacement, 2.0 + 1e-9, 1e6), 1e6);
  EXPECT_LT(maxStep(spin, still, BoundKind::Displacement, 2.0 - 1e-9, 1e6), 1.0);
  EXPECT_LT(maxStep(spin, still, BoundKind::Trajectory, 2.1, 1e6), 0.03);
  EXPECT_EQ(maxStep(spin, still, BoundKind::Displacement, 0.0, 1.0), 0.0);
  EXPECT_EQ(maxStep(spin, still, BoundKind::Displacement, -1.0, 1.0), 0.0);
}

TEST(Bounds, ParsesBoundNames) {
  EXPECT_EQ(parseBoundKind("displacement"), BoundKind::Displacement);
  EXPECT_EQ(parseBoundKind("trajectory"), BoundKind::Trajectory);
  EXPECT_THROW(parseBoundKind("fast"), Error);
}

// A NaN constant (a MotionBound filled by hand) fails every comparison of the search, which
// then returned the whole interval.
TEST(Bounds, StepIsZeroForANaNConstant) {
  const MotionBound fine{1, 1, 1, 1}, none{};
  const double nan = std::nan("");
  for (const MotionBound& bad : {MotionBound{nan, 1, 0, 0}, MotionBound{1, nan, 0, 0}, MotionBound{1, 1, nan, 0},
                                 MotionBound{1, 1, 0, nan}})
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      EXPECT_EQ(maxStep(bad, none, kind, 0.5, 1.0), 0.0);
      EXPECT_EQ(maxStep(fine, bad, kind, 0.5, 1.0), 0.0);
    }
  EXPECT_GT(maxStep(fine, none, BoundKind::Displacement, 0.5, 1.0), 0.0);
}

}  // namespace
}  // namespace cdist::ccd
