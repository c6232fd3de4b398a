// Screw (Chasles) decomposition, paper §3: every rigid motion is a rotation by θ ∈ [0, π]
// about a line (point a, unit direction ω) followed by a translation d along it. Checked:
//  - round trip decomposeScrew → screwToPose reproduces the motion, on random motions and at
//    the hard angles θ = 0 (pure translation, identity), 1e-12, 1e-8, π − 1e-9 and π;
//  - the screw is the right one: ω unit, θ ∈ [0, π], a ⊥ ω, d = ω·t, the axis is mapped onto
//    itself shifted by d, and θ, ω, a agree with the screw the motion was built from;
//  - Eq. 2: a point at distance r from the axis moves by sqrt(2(1 − cos θ) r² + d²);
//  - screwToPose accepts several turns.
// Near θ = 0 the axis direction of a *given* rotation matrix is itself known only to
// ~1e-16/θ (the matrix entries carry that rounding), so axis checks there use that bound.
#include <gtest/gtest.h>

#include <cdist/error.hpp>
#include <cdist/pose.hpp>
#include <cdist/screw.hpp>

#include <cmath>
#include <random>

namespace cdist {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// The motion of a screw, built here independently of screwToPose: p ↦ R (p − a) + a + d ω.
Pose motionOf(const Vec3& a, const Vec3& w, double theta, double d) {
  Pose m = Pose::Identity();
  m.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
  m.translation() = a - m.linear() * a + d * w;
  return m;
}

// Largest difference of the two motions on points of the ball of radius `radius` (a bound
// computed from matrix and translation differences).
double motionDistance(const Pose& x, const Pose& y, double radius) {
  return (x.linear() - y.linear()).norm() * radius + (x.translation() - y.translation()).norm();
}

// Checks that `s` is a valid screw of `motion`.
void expectScrewOf(const Pose& motion, const Screw& s, double scale, double tol) {
  EXPECT_NEAR(s.axis_direction.norm(), 1.0, 1e-14);
  EXPECT_GE(s.angle, 0.0);
  EXPECT_LE(s.angle, kPi);
  EXPECT_NEAR(s.translation, s.axis_direction.dot(motion.translation()), tol * scale);
  // The axis point is the point of the axis closest to the origin: a · ω = 0.
  EXPECT_LE(std::abs(s.axis_point.dot(s.axis_direction)), tol * std::max(scale, s.axis_point.norm()));
  // Round trip.
  EXPECT_LE(motionDistance(screwToPose(s), motion, scale), tol * scale)
      << "theta " << s.angle << " d " << s.translation << " a " << s.axis_point.transpose();
}

TEST(Screw, RoundTripOnRandomMotions) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-10, 10);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 20000; ++i) {
    const Pose q0 = makePose(Vec3(u(rng), u(rng), u(rng)), n(rng), n(rng), n(rng), n(rng));
    const Pose q1 = makePose(Vec3(u(rng), u(rng), u(rng)), n(rng), n(rng), n(rng), n(rng));
    const Pose motion = relativeMotion(q0, q1);
    const Screw s = decomposeScrew(motion);
    expectScrewOf(motion, s, 30.0, 1e-13);
    // Every point of the axis moves by d along it.
    const Vec3 on_axis = s.axis_point + u(rng) * s.axis_direction;
    EXPECT_LE((motion * on_axis - on_axis - s.translation * s.axis_direction).norm(), 1e-11);
    if (HasFailure()) break;
  }
}

TEST(Screw, KnownScrewsAtEveryHardAngle) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-3, 3);
  for (double theta : {1e-12, 1e-8, 1e-4, 0.5, 2.0, kPi - 1e-9, kPi - 1e-12}) {
    for (int i = 0; i < 200; ++i) {
      const Vec3 w = randomUnit(rng);
      Vec3 a(u(rng), u(rng), u(rng));
      a -= a.dot(w) * w;  // the closest point of the axis to the origin
      const double d = i % 3 == 0 ? 0.0 : u(rng);
      const Pose motion = motionOf(a, w, theta, d);
      const Screw s = decomposeScrew(motion);
      SCOPED_TRACE(::testing::Message() << "theta " << theta << " d " << d);
      expectScrewOf(motion, s, 6.0, 1e-12);
      // The screw found is the one built (the direction is unique for 0 < θ < π).
      const double dir_tol = 1e-13 + 4e-16 / theta;
      EXPECT_NEAR(s.angle, theta, 1e-15 + 1e-15 * theta);
      EXPECT_LE((s.axis_direction - w).norm(), dir_tol);
      EXPECT_NEAR(s.translation, d, 1e-12);
      // The axis location is determined only up to the conditioning of the input: the
      // rounding ε|a| of t = a − R a shifts it by ~ε|a|/θ, and an error δ ≈ ε/θ of ω (through
      // t⊥ = t − d ω) by ~|d| δ / θ.
      const double eps = 1e-15;
      EXPECT_LE((s.axis_point - a).norm(), 1e-12 + eps * a.norm() / theta + std::abs(d) * eps / (theta * theta));
      if (HasFailure()) return;
    }
  }
}

TEST(Screw, HalfTurnsAboutRandomAxes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 500; ++i) {
    const Vec3 w = randomUnit(rng);
    Vec3 a(u(rng), u(rng), u(rng));
    a -= a.dot(w) * w;
    const double d = u(rng);
    // R = 2 ω ωᵀ − I exactly as a matrix (a half turn), and its translation.
    Pose motion = Pose::Identity();
    motion.linear() = 2 * w * w.transpose() - Mat3::Identity();
    motion.translation() = a - motion.linear() * a + d * w;
    const Screw s = decomposeScrew(motion);
    expectScrewOf(motion, s, 6.0, 1e-12);
    EXPECT_NEAR(s.angle, kPi, 1e-12);
    // At θ = π the direction is defined up to sign (rotating by π either way is the same);
    // d follows the sign of the direction.
    const double sign = s.axis_direction.dot(w) > 0 ? 1.0 : -1.0;
    EXPECT_LE((sign * s.axis_direction - w).norm(), 1e-12);
    EXPECT_NEAR(sign * s.translation, d, 1e-12);
    EXPECT_LE((s.axis_point - a).norm(), 1e-12);
    if (HasFailure()) return;
  }
}

TEST(Screw, PureTranslationAndIdentity) {
  const Pose identity = Pose::Identity();
  const Screw s0 = decomposeScrew(identity);
  EXPECT_EQ(s0.angle, 0.0);
  EXPECT_EQ(s0.translation, 0.0);
  EXPECT_EQ(s0.axis_direction, Vec3::UnitZ());
  EXPECT_EQ(s0.axis_point, Vec3::Zero());
  EXPECT_LE(motionDistance(screwToPose(s0), identity, 1), 0.0);

  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int i = 0; i < 200; ++i) {
    Pose motion = Pose::Identity();
    const Vec3 t(u(rng), u(rng), u(rng));
    motion.translation() = t * (i % 2 ? 1.0 : 1e-150);  // also a tiny translation
    const Screw s = decomposeScrew(motion);
    EXPECT_EQ(s.angle, 0.0);
    EXPECT_NEAR(s.translation, motion.translation().norm(), 1e-15 * motion.translation().norm());
    EXPECT_LE((s.axis_direction - motion.translation().normalized()).norm(), 1e-15);
    EXPECT_LE((screwToPose(s).translation() - motion.translation()).norm(), 1e-15 * motion.translation().norm());
    EXPECT_LE((screwToPose(s).linear() - Mat3::Identity()).norm(), 0.0);
  }
}

// Eq. 2: a point at distance r from the axis moves by sqrt(2(1 − cos θ) r² + d²).
TEST(Screw, DisplacementOfAPointEq2) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-4, 4), angle(0, kPi);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 w = randomUnit(rng);
    Vec3 a(u(rng), u(rng), u(rng));
    a -= a.dot(w) * w;
    const double theta = i % 10 == 0 ? std::pow(10.0, -u(rng) - 8) : angle(rng), d = u(rng);
    const Pose motion = motionOf(a, w, theta, d);
    const Screw s = decomposeScrew(motion);
    const Vec3 p(u(rng), u(rng), u(rng));
    const Vec3 rel = p - s.axis_point;
    const double r = (rel - rel.dot(s.axis_direction) * s.axis_direction).norm();
    // 2(1 − cos θ) = 4 sin²(θ/2), the stable form.
    const double half = std::sin(s.angle / 2);
    const double eq2 = std::sqrt(4 * half * half * r * r + s.translation * s.translation);
    const double moved = (motion * p - p).norm();
    EXPECT_NEAR(moved, eq2, 1e-12 * (1 + moved)) << "theta " << theta;
    if (HasFailure()) return;
  }
}

TEST(Screw, ScrewToPoseAcceptsSeveralTurns) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 200; ++i) {
    Screw s;
    s.axis_direction = randomUnit(rng);
    s.axis_point = Vec3(u(rng), u(rng), u(rng));
    s.angle = u(rng);
    s.translation = u(rng);
    Screw turned = s;
    turned.angle += 2 * kPi * (1 + i % 4);
    EXPECT_LE(motionDistance(screwToPose(s), screwToPose(turned), 6), 1e-12);
    // A negative angle about ω is the positive angle about −ω.
    Screw flipped = s;
    flipped.angle = -s.angle;
    flipped.axis_direction = -s.axis_direction;
    flipped.translation = -s.translation;
    EXPECT_LE(motionDistance(screwToPose(s), screwToPose(flipped), 6), 1e-12);
  }
}

}  // namespace
}  // namespace cdist

// A pure translation too small to square (below 1e-154) keeps its length and direction.
TEST(Screw, TinyPureTranslationDoesNotUnderflow) {
  using namespace cdist;
  Pose m = Pose::Identity();
  m.translation() = Vec3(1e-200, 0, 0);
  const Screw s = decomposeScrew(m);
  EXPECT_EQ(s.angle, 0.0);
  EXPECT_DOUBLE_EQ(s.translation, 1e-200);
  EXPECT_DOUBLE_EQ(s.axis_direction.x(), 1.0);
}

// A NaN drops out of every comparison, so it used to read as "no rotation" (angle 0).
TEST(Screw, NonFiniteMotionsAreRefused) {
  using namespace cdist;
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL})
    for (int entry = 0; entry < 12; ++entry) {
      Pose m = Pose::Identity();
      m.matrix()(entry % 3, entry / 3) = bad;
      try {
        decomposeScrew(m);
        ADD_FAILURE() << "no error at entry " << entry;
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::NonFiniteValue);
      }
    }
}

// screwToPose checks its screw as decomposeScrew checks its motion: a zero direction gave a
// zero rotation matrix, a NaN angle a NaN pose.
TEST(Screw, BadScrewsAreRefused) {
  using namespace cdist;
  Screw s;
  s.axis_direction = Vec3::Zero();
  EXPECT_THROW(screwToPose(s), Error);
  s.axis_direction = Vec3(1e-320, 1e-320, 0);  // tiny but not zero: normalised
  s.angle = 1.0;
  EXPECT_NEAR(decomposeScrew(screwToPose(s)).angle, 1.0, 1e-15);
  s.angle = std::nan("");
  EXPECT_THROW(screwToPose(s), Error);
  s.angle = 1.0;
  s.axis_point = Vec3(0, INFINITY, 0);
  EXPECT_THROW(screwToPose(s), Error);
}
