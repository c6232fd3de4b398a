// The swept-set certificate (ccd/src/swept_core.hpp) for thin bodies spinning fast just above
// a floor, as a rigid-body integrator's step makes them: the K-gon prism that holds the
// cylinder a spinning body fills reaches 2 % of η beyond it, so a needle or plate closer to the
// floor than that was walked turn by turn — 100 turns of the loop per revolution — and the
// iteration budget ran out ("unresolved") on a step the ground truth proves free. Turned so
// that a side faces the floor, the prism is exactly as far out as the cylinder there. Every
// answer is checked against the ground truth: free only where it finds no contact, a contact
// never later than its first contact.
#include <cdist/ccd/ccd.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "ground_truth.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Spinner {
  Body body;
  truth::TruthBody truth;
  double reach;  // largest distance of the body to its spin axis (the body's centre line)
};

// One integrator step: the body's centre at height `height` above the floor's top face (z = 0
// in the scene's own frame, which `frame` places in the world), turning by `spin` about the
// scene's y axis while drifting by `drift`.
struct FloorStep {
  Motion a, b;
  truth::TruthScene truth;
};

// The floor (10 × 10 × 1) may be turned by `floor_yaw` about its normal.
FloorStep floorStep(const Spinner& s, double height, double spin, const Vec3& drift, const Pose& frame,
                    double floor_yaw = 0.0) {
  // A capsule's or box's long side along the scene's x (FCL's capsule lies along z).
  const Pose lying = frame * Pose(Eigen::Translation3d(0, 0, height)) * Pose(Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitY()));
  const Pose floor = frame * Pose(Eigen::Translation3d(0, 0, -0.5)) * Pose(Eigen::AngleAxisd(floor_yaw, Vec3::UnitZ()));
  const Vec3 centre = lying.translation(), velocity = frame.linear() * drift, omega = frame.linear() * Vec3(0, spin, 0);
  FloorStep step;
  step.a = Motion::linearAngular(lying, centre, velocity, omega);
  step.b = Motion::stationary(floor);
  step.truth.a = s.truth, step.truth.a.pose = lying;
  step.truth.a.motion = truth::linearAngularMotion(centre, velocity, omega);
  step.truth.b = truth::boxBody(Vec3(10, 10, 1)), step.truth.b.pose = floor, step.truth.b.motion = truth::staticMotion();
  return step;
}

// The audit's cases: a needle (capsule r = 0.001, length 1) and a plate (0.3 × 1 × 0.002,
// turning about its short side) 1e-3 … 5e-3 above a floor, 200 rad per step, drifting.
TEST(SweptSets, ThinBodiesSpinningJustAboveAFloorAreProvedFree) {
  const Spinner needle{Body::capsule(0.001, 1.0), truth::capsuleBody(0.001, 1.0), 0.501};
  const Spinner plate{Body::box(Vec3(0.002, 0.3, 1.0)), truth::boxBody(Vec3(0.002, 0.3, 1.0)), std::hypot(0.5, 0.001)};
  const CcdChecker needle_floor(needle.body, Body::box(Vec3(10, 10, 1)));
  const CcdChecker plate_floor(plate.body, Body::box(Vec3(10, 10, 1)));
  int proved = 0;
  for (const Spinner* s : {&needle, &plate})
    for (double clearance : {1e-3, 2e-3, 5e-3}) {
      const Vec3 drift = s == &needle ? Vec3(0.01, 0, 0) : Vec3(0, 0, -1e-4);
      const FloorStep step = floorStep(*s, s->reach + clearance, 200.0, drift, Pose::Identity());
      const CcdChecker& checker = s == &needle ? needle_floor : plate_floor;
      const CcdResult r = checker.query(step.a, step.b);
      const std::string what = std::string(s == &needle ? "needle" : "plate") + " clearance " + std::to_string(clearance);
      const truth::TruthResult tr = truth::groundTruth(step.truth);
      ASSERT_FALSE(tr.collides) << what;
      ASSERT_FALSE(tr.exhausted) << what;
      EXPECT_EQ(r.status, CcdStatus::Free) << what << ": " << toString(r.status) << " after " << r.iterations << " turns";
      EXPECT_LE(r.iterations, 10) << what;
      proved += r.status == CcdStatus::Free;
    }
  EXPECT_EQ(proved, 6);
}

// The same spins over floors turned about their normal and built with their vertices in other
// orders: a face contact's closest point is anywhere on the floor under the body, and the
// K-gon was turned towards whichever one GJK met — slanted, by the floor's vertex order and
// turn, so that its corners reached into the floor: up to a sixth of these stayed unresolved
// after 200–630 turns. It now faces along the direction from the spin axis to the floor.
TEST(SweptSets, ThinSpinsOverFloorsOfAnyVertexOrderAreProvedFree) {
  const Spinner needle{Body::capsule(0.001, 1.0), truth::capsuleBody(0.001, 1.0), 0.501};
  const Spinner plate{Body::box(Vec3(0.002, 0.3, 1.0)), truth::boxBody(Vec3(0.002, 0.3, 1.0)), std::hypot(0.5, 0.001)};
  const Mesh slab = testing::boxMesh(Vec3(10, 10, 1));
  std::vector<Body> floors = {Body::box(Vec3(10, 10, 1))};
  for (std::uint64_t seed : {0, 1, 2, 3, 4}) floors.push_back(Body::mesh(testing::withShuffledVertices(slab, seed)));
  int cases = 0, proved = 0;
  for (std::size_t f = 0; f < floors.size(); ++f)
    for (const Spinner* s : {&needle, &plate}) {
      const CcdChecker checker(s->body, floors[f]);
      for (double yaw : {0.0, 0.4, 0.25 * kPi, 1.2, 2.0})
        for (double clearance : {1e-3, 5e-3}) {
          const Vec3 drift = s == &needle ? Vec3(0.01, 0, 0) : Vec3(0, 0, -1e-4);
          const FloorStep step = floorStep(*s, s->reach + clearance, 200.0, drift, Pose::Identity(), yaw);
          const CcdResult r = checker.query(step.a, step.b);
          const std::string what = std::string(s == &needle ? "needle" : "plate") + " over floor " + std::to_string(f) +
                                   " turned by " + std::to_string(yaw) + ", clearance " + std::to_string(clearance);
          // Free by construction (the lowest point of the turn stays `clearance` above the
          // floor; the drift keeps it above); checked by the ground truth on the first floor.
          if (f == 0) {
            const truth::TruthResult tr = truth::groundTruth(step.truth);
            ASSERT_FALSE(tr.collides) << what;
          }
          EXPECT_EQ(r.status, CcdStatus::Free) << what << ": " << toString(r.status) << " after " << r.iterations << " turns";
          EXPECT_LE(r.iterations, 10) << what;
          ++cases, proved += r.status == CcdStatus::Free;
        }
    }
  EXPECT_EQ(cases, 6 * 2 * 5 * 2);
  EXPECT_EQ(proved, cases);
}

// Random frames (the floor tilted and placed anywhere), drifts and spins of 50–500 rad, the
// floor from 10δ below the lowest point of the turn (a hit) to 2 % of η above it: every answer
// is certified by the ground truth, and most near misses are settled in a few turns.
TEST(SweptSets, RandomThinSpinsOverAFloorAgreeWithTheGroundTruth) {
  std::mt19937_64 rng(2026'12'24);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const Spinner needle{Body::capsule(0.001, 1.0), truth::capsuleBody(0.001, 1.0), 0.501};
  const CcdChecker checker(needle.body, Body::box(Vec3(10, 10, 1)));
  const double delta = CcdOptions{}.tolerance;
  int free = 0, quick = 0, hits = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Pose frame = Pose(Eigen::Translation3d(testing::randomVec(rng, 3.0))) *
                       Pose(Eigen::AngleAxisd(0.3 * u(rng), testing::randomVec(rng).normalized()));
    const double clearance = trial % 4 == 0 ? -10 * delta : 0.01 * needle.reach * u01(rng) + 2 * delta;
    const double spin = (50 + 450 * u01(rng)) * (u(rng) < 0 ? -1 : 1);
    const Vec3 drift(0.02 * u(rng), 0.02 * u(rng), trial % 3 == 0 ? -1e-5 : 0.0);
    const FloorStep step = floorStep(needle, needle.reach + clearance, spin, drift, frame);
    const CcdResult r = checker.query(step.a, step.b);
    const truth::TruthResult tr = truth::groundTruth(step.truth);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_FALSE(tr.exhausted) << what;
    ASSERT_NE(r.status, CcdStatus::InitialContact) << what;
    if (tr.collides) {
      ++hits;
      EXPECT_TRUE(r.collides) << what << ": a contact reported free";
      EXPECT_LE(r.toc, tr.toc_hi) << what;
    } else if (r.status == CcdStatus::Free) {
      ++free;
      quick += r.iterations <= 10;
    }
    if (r.status == CcdStatus::Contact) {
      EXPECT_LE(r.toc, tr.toc_hi) << what;
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_GE(free, 15);
  EXPECT_GE(quick, 15);
}

}  // namespace
}  // namespace cdist::ccd
