// Motions (motion.hpp): the pose at τ of each kind against its definition, the end pose of
// screw_to, restriction to a sub-interval as exact reparametrisation, several turns per
// interval, and rejection of bad input.
#include <cdist/ccd/motion.hpp>
#include <cdist/error.hpp>
#include <cdist/screw.hpp>

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;
using testing::randomMotion;
using testing::randomPose;
using testing::randomVec;

double poseDistance(const Pose& a, const Pose& b) {
  return (a.linear() - b.linear()).norm() + (a.translation() - b.translation()).norm();
}

TEST(Motion, StartsAtTheStartPose) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 60; ++i) {
    const Motion m = randomMotion(rng, 20 * kPi, i);
    EXPECT_LT(poseDistance(m.poseAt(0.0), m.start()), 1e-14);
  }
}

TEST(Motion, ScrewFollowsItsDefinition) {
  // Every point rotates by τθ about the fixed axis and moves τd along it: its distance to the
  // axis is constant, its height along the axis grows linearly, its angle about it too.
  std::mt19937_64 rng(2);
  for (int i = 0; i < 40; ++i) {
    const Pose start = randomPose(rng);
    const Vec3 a = randomVec(rng), u = randomVec(rng).normalized();
    const double theta = 7.0 * (i - 20) / 20.0, d = 0.3 * i;
    const Motion m = Motion::screw(start, a, u * 3.0, theta, d);
    const Vec3 x = randomVec(rng);  // body point
    const Vec3 x0 = start * x;
    for (double tau : {0.1, 0.5, 0.77, 1.0}) {
      const Vec3 xt = m.poseAt(tau) * x;
      const Vec3 expected = Eigen::AngleAxisd(tau * theta, u) * (x0 - a) + a + tau * d * u;
      EXPECT_LT((xt - expected).norm(), 1e-12);
    }
  }
}

TEST(Motion, LinearAngularRotatesAboutTheMovingCentre) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 40; ++i) {
    const Pose start = randomPose(rng);
    const Vec3 c = randomVec(rng), v = randomVec(rng), w = randomVec(rng, 3.0);
    const Motion m = Motion::linearAngular(start, c, v, w);
    const Vec3 x = randomVec(rng);
    for (double tau : {0.0, 0.25, 0.6, 1.0}) {
      const Vec3 expected = Eigen::AngleAxisd(tau * w.norm(), w.normalized()) * (start * x - c) + c + tau * v;
      EXPECT_LT((m.poseAt(tau) * x - expected).norm(), 1e-12);
    }
  }
}

TEST(Motion, ScrewToReachesTheEndPose) {
  std::mt19937_64 rng(4);
  for (int i = 0; i < 100; ++i) {
    const Pose q0 = randomPose(rng), q1 = randomPose(rng);
    const Motion m = Motion::screwTo(q0, q1);
    EXPECT_LT(poseDistance(m.poseAt(1.0), q1), 1e-11);
    EXPECT_LE(m.angle(), kPi + 1e-12);
  }
  // Pure translation and identity.
  const Pose q0 = randomPose(rng);
  Pose q1 = q0;
  q1.translation() += Vec3(1, 2, 3);
  EXPECT_LT(poseDistance(Motion::screwTo(q0, q1).poseAt(1.0), q1), 1e-14);
  EXPECT_LT(poseDistance(Motion::screwTo(q0, q0).poseAt(0.5), q0), 1e-14);
  EXPECT_TRUE(Motion::screwTo(q0, q0).isStatic());
}

TEST(Motion, RestrictionIsAReparametrisation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 90; ++i) {
    const Motion m = randomMotion(rng, 20 * kPi, i);
    double t0 = u(rng), t1 = u(rng);
    if (i % 5 == 0) std::swap(t0, t1);  // backwards as well
    const Motion r = m.restricted(t0, t1);
    for (double s : {0.0, 0.3, 0.5, 1.0})
      EXPECT_LT(poseDistance(r.poseAt(s), m.poseAt(t0 + s * (t1 - t0))), 1e-11) << i << " s=" << s;
    EXPECT_NEAR(r.angle(), std::abs(t1 - t0) * m.angle(), 1e-12 * (1 + m.angle()));
  }
}

TEST(Motion, SeveralTurnsPerInterval) {
  // A spin of 2π (or 20π) per interval is not "no rotation": halfway through it the body is
  // turned by π (10π ≡ 0 for 20π, but a quarter of 20π is 5π ≡ π).
  const Pose start = Pose::Identity();
  for (double turns : {1.0, 10.0}) {
    const Motion m = Motion::screw(start, Vec3::Zero(), Vec3::UnitZ(), 2 * kPi * turns, 0.0);
    EXPECT_NEAR(m.angle(), 2 * kPi * turns, 1e-12);
    EXPECT_LT(poseDistance(m.poseAt(1.0), start), 1e-12 * turns);
    const double quarter_turn_tau = 0.25 / turns;  // τ at which the body has turned π/2
    EXPECT_LT((m.poseAt(quarter_turn_tau) * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
    EXPECT_LT((m.poseAt(2 * quarter_turn_tau) * Vec3::UnitX() + Vec3::UnitX()).norm(), 1e-12);
  }
  // Negative angles turn the other way.
  const Motion back = Motion::screw(start, Vec3::Zero(), Vec3::UnitZ(), -kPi / 2, 0.0);
  EXPECT_LT((back.poseAt(1.0) * Vec3::UnitX() + Vec3::UnitY()).norm(), 1e-14);
}

TEST(Motion, RejectsBadInput) {
  const Pose q = Pose::Identity();
  const double nan = std::nan("");
  EXPECT_THROW(Motion::screw(q, Vec3::Zero(), Vec3::Zero(), 1.0, 0.0), Error);
  EXPECT_THROW(Motion::screw(q, Vec3::Zero(), Vec3::UnitZ(), nan, 0.0), Error);
  EXPECT_THROW(Motion::screw(q, Vec3(nan, 0, 0), Vec3::UnitZ(), 1.0, 0.0), Error);
  EXPECT_THROW(Motion::linearAngular(q, Vec3::Zero(), Vec3(0, INFINITY, 0), Vec3::Zero()), Error);
  try {
    Motion::screw(q, Vec3::Zero(), Vec3::Zero(), 1.0, 0.0);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
  }
}

// Components that are finite but whose length overflows (1.7e308 each): the angle was
// infinite, every pose NaN, and a rod spinning into a ball was reported free.
TEST(Motion, SpeedsWhoseLengthOverflowsAreRefused) {
  const Pose q = Pose::Identity();
  const double big = 1.7e308;
  EXPECT_THROW(Motion::linearAngular(q, Vec3::Zero(), Vec3::Zero(), Vec3(big, big, big)), Error);
  EXPECT_THROW(Motion::linearAngular(q, Vec3::Zero(), Vec3(big, big, big), Vec3::Zero()), Error);
  // Just in range: a finite angle.
  const Motion fast = Motion::linearAngular(q, Vec3::Zero(), Vec3::Zero(), Vec3(1e307, 1e307, 1e307));
  EXPECT_TRUE(std::isfinite(fast.angle()));
  EXPECT_TRUE(fast.poseAt(0.5).matrix().allFinite());
}

// Non-finite times, and restrictions far outside [0, 1] whose products overflow: a CCD query
// on such a restriction failed with "tolerance too small ... the distance margin is nan".
TEST(Motion, NonFiniteTimesAndOverflowingRestrictionsAreRefused) {
  Pose q = Pose::Identity();
  q.translation() = Vec3(-3, 0, 0);
  const Motion m = Motion::linearAngular(q, Vec3(-3, 0, 0), Vec3(6, 0, 0), Vec3(0, 0, 1));
  const double nan = std::nan(""), inf = INFINITY;
  for (double t : {nan, inf, -inf}) {
    EXPECT_THROW(m.poseAt(t), Error);
    EXPECT_THROW(m.worldMotionAt(t), Error);
    EXPECT_THROW(m.restricted(t, 1.0), Error);
    EXPECT_THROW(m.restricted(0.0, t), Error);
  }
  try {
    m.restricted(0.0, 1e308);  // the velocity 6e308 overflows
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::NonFiniteValue);
    EXPECT_NE(std::string(e.what()).find("beyond floating-point range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Motion::restricted"), std::string::npos) << e.what();
  }
  EXPECT_THROW(m.restricted(-1e308, 1e308), Error);  // the span overflows
  EXPECT_THROW(Motion::linearAngular(q, Vec3::Zero(), Vec3(1, 1, 1), Vec3::Zero()).restricted(0.0, 1.5e308), Error);
  // Far but in range: the reparametrisation still holds.
  const Motion far = m.restricted(-1e6, 1e6);
  EXPECT_TRUE(far.poseAt(0.5).matrix().allFinite());
  EXPECT_NEAR((far.poseAt(0.5).translation() - m.poseAt(0.0).translation()).norm(), 0.0, 1e-6);
}

// Finite inputs whose poses are not: screwTo between poses 1.5e308 apart gave an end pose
// of NaN, and a screw about an axis 1e308 out of a body at −1e308 poses of infinities.
TEST(Motion, MotionsWhosePosesOverflowAreRefused) {
  const Pose far = makePose(Vec3(1.5e308, 1.5e308, 1.5e308), std::cos(0.25), 0, 0, std::sin(0.25));
  EXPECT_THROW(Motion::screwTo(Pose::Identity(), far), Error);
  const Pose minus = makePose(Vec3(-1e308, 0, 0), 1, 0, 0, 0);
  EXPECT_THROW(Motion::screw(minus, Vec3(1e308, 0, 0), Vec3::UnitZ(), 1.0, 0.0), Error);
  EXPECT_THROW(Motion::linearAngular(minus, Vec3(1e308, 0, 0), Vec3::Zero(), Vec3::UnitZ()), Error);
  // The world motion c + τv − R c reaches 2|c|: a start and centre at 1e308 turning by π.
  const Pose at_max = makePose(Vec3(1e308, 0, 0), 1, 0, 0, 0);
  EXPECT_THROW(Motion::linearAngular(at_max, Vec3(1e308, 0, 0), Vec3::Zero(), Vec3(0, 0, M_PI)), Error);
  // Large but in range: built, with finite poses.
  const Pose big = makePose(Vec3(1e300, 1e300, 1e300), std::cos(0.25), 0, 0, std::sin(0.25));
  const Motion m = Motion::screwTo(Pose::Identity(), big);
  EXPECT_TRUE(m.poseAt(1.0).matrix().allFinite());
  const Motion in_range = Motion::screw(minus, Vec3(1e307, 0, 0), Vec3::UnitZ(), 1.0, 1e307);
  for (double t : {0.0, 0.5, 1.0}) {
    EXPECT_TRUE(in_range.poseAt(t).matrix().allFinite()) << t;
    EXPECT_TRUE(in_range.worldMotionAt(t).matrix().allFinite()) << t;
  }
}

// A screw axis of any finite non-zero length is normalised: (1e-323, 1e-323, 0) was taken
// as (1, 1, 0) (the norm of subnormals rounds) and turned the body by 1.414 rad, not 1.
TEST(Motion, ScrewAxesOfExtremeLengthAreNormalised) {
  const double tiny = 4.9406564584124654e-324;
  for (const Vec3& axis : {Vec3(tiny, tiny, 0), Vec3(1e-320, 1e-320, 0), Vec3(1.7e308, 1.7e308, 0)}) {
    const Motion m = Motion::screw(Pose::Identity(), Vec3::Zero(), axis, 1.0, 0.0);
    EXPECT_NEAR(decomposeScrew(m.poseAt(1.0)).angle, 1.0, 1e-15) << axis.transpose();
    EXPECT_NEAR(m.angle(), 1.0, 1e-15) << axis.transpose();
  }
}

}  // namespace
}  // namespace cdist::ccd
