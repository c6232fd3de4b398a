// The relative-motion bound (ccd/src/relative_bound.hpp, CcdOptions::relative_motion): no
// pair of body points changes its distance faster than it says, on random, identical, nearly
// identical and integrator-style motions; and the loop that steps by it agrees with the
// ground truth while needing a few turns where the bodies' own bounds creep.
#include <cdist/ccd/ccd.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ground_truth.hpp"
#include "relative_bound.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::at;
using testing::kPi;
using testing::randomPose;
using testing::randomVec;

// B's motion, given A's: the kinds of pairs the bound is for, and independent ones.
Motion partnerMotion(std::mt19937_64& rng, const Motion& a, const Pose& start_b, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 w = a.angularVelocity();
  switch (kind % 7) {
    case 0: {  // the same world motion about another centre on the same axis (a screw) or,
               // for a linear + angular motion, the same centre
      const Vec3 axis = w.norm() > 0 ? Vec3(w.normalized()) : Vec3::UnitZ();
      const Vec3 c = a.kind() == MotionKind::Screw ? Vec3(a.center() + 3 * u(rng) * axis) : a.center();
      return Motion::linearAngular(start_b, c, a.velocity(), w);
    }
    case 1:  // an integrator's velocities of one rigid body for both: v_B = v_A + ω × (c_B − c_A)
    {
      const Vec3 cb = start_b.translation();
      return Motion::linearAngular(start_b, cb, a.velocity() + w.cross(cb - a.center()), w);
    }
    case 2:  // nearly the same: rotation and velocity perturbed by 1e-3 of their size
      return Motion::linearAngular(start_b, a.center() + 1e-3 * randomVec(rng),
                                   a.velocity() + 1e-3 * (a.velocity().norm() + 1) * randomVec(rng),
                                   w + 1e-3 * (w.norm() + 1) * randomVec(rng));
    case 3: return Motion::stationary(start_b);
    case 4: {  // a static body near A's rotation axis (a fan's hub)
      const Vec3 axis = w.norm() > 0 ? Vec3(w.normalized()) : Vec3::UnitZ();
      return Motion::stationary(Pose(Eigen::Translation3d(a.center() + 2 * u(rng) * axis + 0.1 * randomVec(rng))));
    }
    case 5: {  // B spinning about an axis through A's centre
      const Vec3 axis = randomVec(rng);
      return Motion::screw(start_b, a.start().translation() + 0.1 * randomVec(rng), axis, 6 * kPi * u(rng), 0.2 * u(rng));
    }
    default: return testing::randomMotion(rng, 4 * kPi, kind);
  }
}

// Dense sampling: for every pair of vertices (a of A, b of B) and sub-interval [t, t + σ],
// | ‖b(t+σ) − a(t+σ)‖ − ‖b(t) − a(t)‖ | ≤ K(t) σ. Fails without the rotation term of K, without
// the lever-arm term ω_A × (c_A − c_B) of g, or with g taken at t alone.
TEST(RelativeBound, NoPairOfPointsChangesItsDistanceFasterThanTheBound) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Mesh ma = testing::jaggedOctahedron(rng, 0.6), mb = testing::boxMesh(Vec3(0.8, 0.3, 0.5), Vec3(0.4, 0.1, 0));
  const Body a = Body::mesh(ma), b = Body::mesh(mb);
  int useful = 0;
  for (int k = 0; k < 800; ++k) {
    Motion motion_a = testing::randomMotion(rng, k % 4 == 0 ? 20 * kPi : 2.0, k % 2);
    Motion motion_b = partnerMotion(rng, motion_a, randomPose(rng, 2.0), k);
    if (k % 2) std::swap(motion_a, motion_b);  // each kind of pair both ways round
    const detail::RelativeMotionBound bound(a, motion_a, motionBound(a, motion_a), b, motion_b, motionBound(b, motion_b));
    if (!bound.useful()) continue;
    ++useful;
    for (int s = 0; s < 30; ++s) {
      const double t = u(rng), sigma = (1 - t) * u(rng) * (s % 3 ? 1.0 : 1e-3);
      const double k_t = bound.speedFrom(t);
      const Pose pa0 = motion_a.poseAt(t), pa1 = motion_a.poseAt(t + sigma);
      const Pose pb0 = motion_b.poseAt(t), pb1 = motion_b.poseAt(t + sigma);
      double worst = 0.0;
      for (const Vec3& x : ma.vertices)
        for (const Vec3& y : mb.vertices) {
          const double change = std::abs((pb1 * y - pa1 * x).norm() - (pb0 * y - pa0 * x).norm());
          worst = std::max(worst, change);
        }
      ASSERT_LE(worst, k_t * sigma + 1e-12) << "case " << k << " (kind " << k % 7 << ") t " << t << " sigma " << sigma;
    }
  }
  EXPECT_GT(useful, 300);
}

// Which pairs it serves: 0 (to rounding) for one motion given twice; not used for a body that
// only translates past a static one (it is then that body's own bound); small for a static body
// near the axis of a rotating one (seen from the rotating body, it circles that axis closely).
TEST(RelativeBound, IsZeroForTheSameMotionAndSmallNearTheAxisOfRotation) {
  std::mt19937_64 rng(23);
  const Body a = Body::box(Vec3(1, 0.5, 0.2)), b = Body::capsule(0.1, 0.6);
  for (int k = 0; k < 100; ++k) {
    const Motion ma = testing::randomMotion(rng, 20 * kPi, k % 2);
    const Motion same = partnerMotion(rng, ma, randomPose(rng, 2.0), 0);
    const detail::RelativeMotionBound together(a, ma, motionBound(a, ma), b, same, motionBound(b, same));
    ASSERT_TRUE(together.useful()) << k;
    const double size = 1 + ma.center().norm() + ma.velocity().norm() + ma.angle() * (1 + ma.center().norm());
    EXPECT_LE(together.speedFrom(0.0), 1e-10 * size) << k;
    const Motion slide = Motion::linearAngular(randomPose(rng), randomVec(rng), randomVec(rng), Vec3::Zero());
    const Motion still = Motion::stationary(randomPose(rng));
    EXPECT_FALSE(detail::RelativeMotionBound(a, slide, motionBound(a, slide), b, still, motionBound(b, still)).useful()) << k;
    EXPECT_FALSE(detail::RelativeMotionBound(a, still, motionBound(a, still), b, slide, motionBound(b, slide)).useful()) << k;
  }
  // A blade 2 long spinning two turns about z; a ball of radius 0.05 at 0.1 from that axis:
  // K = 4π (0.05 + 0.1), against the blade's own 4π · 1.01.
  const Body blade = Body::box(Vec3(2, 0.2, 0.2)), ball = Body::sphere(0.05);
  const Motion spin = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), 4 * kPi, 0.0);
  const Motion near_axis = Motion::stationary(at(0.1, 0, 0.5));
  const detail::RelativeMotionBound fan(blade, spin, motionBound(blade, spin), ball, near_axis,
                                        motionBound(ball, near_axis));
  ASSERT_TRUE(fan.useful());
  EXPECT_NEAR(fan.speedFrom(0.0), 4 * kPi * 0.15, 1e-8);
}

// Two boxes stacked a few tolerances apart and moved by an integrator's velocities of one
// rigid body (v_B = v_A + ω × (c_B − c_A), each box turning about its own centre): the gap
// changes only by the second-order drift of the two linearised motions. With B turning a
// little faster about x (tilt) its corner comes down onto A: a contact. Every answer agrees
// with the ground truth; with the relative bound the free ones take a few turns, without it
// the gap's worth of both motions per turn.
TEST(RelativeBound, StackedBodiesMovedTogetherAgreeWithTheGroundTruthInAFewTurns) {
  const double delta = 1e-4;
  const Vec3 sa(1.0, 1.0, 0.5), sb(0.6, 0.4, 0.3);
  const Body a = Body::box(sa), b = Body::box(sb);
  const CcdChecker checker(a, b);
  int with_turns = 0, without_turns = 0, contacts = 0;
  for (double gap : {3 * delta, 30 * delta, 0.05})
    for (double spin : {0.0, 0.02, 0.2})
      for (double tilt : {0.0, 0.05}) {
        const Pose qa = at(0, 0, 0), qb = at(0.1, -0.2, 0.25 + 0.15 + gap);
        const Vec3 w = Vec3(0.3, -0.5, 0.8).normalized() * spin, v(2.0, 1.0, 0.3);
        const Vec3 wb = w + Vec3(tilt, 0, 0), vb = v + w.cross(qb.translation() - qa.translation());
        const Motion ma = Motion::linearAngular(qa, qa.translation(), v, w);
        const Motion mb = Motion::linearAngular(qb, qb.translation(), vb, wb);
        truth::TruthScene ts;
        ts.a = truth::boxBody(sa), ts.a.pose = qa, ts.a.motion = truth::linearAngularMotion(qa.translation(), v, w);
        ts.b = truth::boxBody(sb), ts.b.pose = qb, ts.b.motion = truth::linearAngularMotion(qb.translation(), vb, wb);
        const truth::TruthResult tr = truth::groundTruth(ts);
        ASSERT_FALSE(tr.exhausted);
        contacts += tr.collides;
        for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
          CcdOptions o;
          o.bound = kind;
          o.tolerance = delta;
          o.max_iterations = 200000;
          const CcdResult r = checker.query(ma, mb, o);
          o.relative_motion = false;
          const CcdResult plain = checker.query(ma, mb, o);
          const std::string what = "gap " + std::to_string(gap) + " spin " + std::to_string(spin) + " tilt " +
                                   std::to_string(tilt) + " " + toString(kind);
          for (const CcdResult* x : {&r, &plain}) {
            ASSERT_NE(x->status, CcdStatus::Unresolved) << what;
            if (tr.collides) {
              ASSERT_TRUE(x->collides) << what;
              EXPECT_LE(x->toc, tr.toc_hi) << what;
            } else if (x->collides) {
              EXPECT_TRUE(tr.grazing) << what << ": contact at " << x->toc << " where the truth is free";
            }
            if (x->collides) {
              EXPECT_LE(truth::separationAt(ts, x->toc, nullptr), delta + 1e-9) << what;
            }
          }
          EXPECT_LE(r.iterations + r.reused_steps, plain.iterations + plain.reused_steps) << what;
          if (tilt == 0) {
            EXPECT_FALSE(tr.collides) << what;
            EXPECT_LE(r.iterations, 8) << what;
            with_turns += r.iterations, without_turns += plain.iterations;
          }
        }
      }
  EXPECT_GT(contacts, 3);
  // The plain loop's turns are about (distance travelled) / (gap): hundreds at 3δ.
  EXPECT_GT(without_turns, 10 * with_turns);
}

}  // namespace
}  // namespace cdist::ccd
