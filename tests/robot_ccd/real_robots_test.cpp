// Robot CCD on the real arms (puma560, irb2400, ur5 from ../shared/meshes; skipped when
// absent) against the independent ground truth of robot_truth.hpp: random edges among an
// obstacle set scaled to each arm's reach, with both bounds, and for each arm an edge that
// grazes a 1 mm cube between two samples of a 1 %-resolution discrete checker (shown to miss
// it) — the certified check must not.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "robot_ccd_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot_ccd_test;
using ccd::CcdStatus;
using ccd::RobotCcd;
using ccd::RobotCcdOptions;

namespace {

const char* const kRobots[] = {"puma560/puma560_description/urdf/puma560_robot_expanded.urdf",
                               "irb2400/urdf/irb2400.urdf", "ur5/urdf/ur5_robot.urdf"};

// The largest distance of any link point from the base origin over random configurations.
double reach(const robot::RobotModel& m) {
  std::mt19937_64 rng(1);
  double r = 0;
  for (int i = 0; i < 50; ++i) {
    const auto poses = m.forwardKinematics(randomWithinLimits(m, rng));
    for (std::size_t k = 0; k < m.links().size(); ++k)
      for (const auto& p : m.links()[k].points) r = std::max(r, (poses[k] * p).norm());
  }
  return r;
}

// Boxes around the arm, scaled to its reach R, one of them a thin plate.
std::vector<BoxObstacle> obstaclesFor(double R) {
  return {{Vec3(0.2, 0.2, 0.8) * R, at(0.55 * R, 0.3 * R, 0.3 * R)},
          {Vec3(0.15, 0.5, 0.15) * R, at(-0.4 * R, 0.5 * R, 0.6 * R)},
          {Vec3(0.005 * R, 0.5 * R, 0.5 * R), at(0.2 * R, -0.6 * R, 0.4 * R)},
          {Vec3(0.3, 0.3, 0.3) * R, at(-0.5 * R, -0.45 * R, 0.2 * R)}};
}

class RealRobot : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    path_ = cdist::testing::findRealMesh(GetParam());
    if (path_.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(GetParam());
    model_ = std::make_unique<robot::RobotModel>(robot::loadUrdf(path_));
  }
  std::string path_;
  std::unique_ptr<robot::RobotModel> model_;
};

TEST_P(RealRobot, RandomEdgesAgreeWithGroundTruth) {
  const robot::RobotModel& model = *model_;
  const auto boxes = obstaclesFor(reach(model));
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const TruthScene truth(model, truthObstacles(boxes));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 0.5);
  Tally tally;
  long calls[2] = {0, 0}, turns[2] = {0, 0};
  for (int i = 0; i < 14; ++i) {
    const auto q0 = randomWithinLimits(model, rng, 0.8);
    auto q1 = randomWithinLimits(model, rng, 0.8);
    if (i % 2) {
      for (std::size_t c = 0; c < q1.size(); ++c) q1[c] = q0[c] + N(rng);
    }
    for (int form = 0; form < 2; ++form) {
      RobotCcdOptions options;
      options.bound = form ? robot::BoundForm::Trajectory : robot::BoundForm::Chord;
      options.check_limits = false;  // the short edges may leave the limits a little
      const auto r = ccd.query(q0, q1, options);
      calls[form] += r.distance_calls;
      turns[form] += r.iterations;
      Tally t;
      expectAgrees(r, truth, q0, q1, options.tolerance, {}, form ? t : tally,
                   std::string(GetParam()) + " edge " + std::to_string(i) + (form ? " trajectory" : " chord"));
    }
  }
  std::printf("%s: %d contact, %d free, %d ambiguous edges; distance calls chord %ld, trajectory %ld; loop turns "
              "chord %ld, trajectory %ld\n",
              GetParam(), tally.contact, tally.free, tally.ambiguous, calls[0], calls[1], turns[0], turns[1]);
  EXPECT_GE(tally.contact, 2) << "free " << tally.free << ", ambiguous " << tally.ambiguous;
  EXPECT_GE(tally.free, 2) << "contact " << tally.contact << ", ambiguous " << tally.ambiguous;
  // The chord bound is never looser, so it takes longer steps: fewer loop turns. (Exact
  // distance calls are nearly equal: most are spent close to contact, where the two agree;
  // the two loops visit different times, so either may need a call or two more on 14 edges.)
  EXPECT_LT(turns[0], turns[1]) << "the chord bound should need fewer loop turns";
  EXPECT_LE(calls[0], calls[1] + std::max(2.0, 0.05 * calls[1]));
}

TEST_P(RealRobot, GrazedCubeBetweenSamplesOfADiscreteChecker) {
  const robot::RobotModel& model = *model_;
  int tip = -1;
  for (std::size_t k = 0; k < model.links().size(); ++k)
    if (!model.links()[k].points.empty()) tip = int(k);
  ASSERT_GE(tip, 0);
  std::mt19937_64 rng(3);
  const double side = 1e-3, depth = 2e-4, tm = 0.505;
  bool found = false;
  for (int attempt = 0; attempt < 20 && !found; ++attempt) {
    // A fast sweep: the first joint turns by 2.5 rad, the others move a little.
    auto q0 = randomWithinLimits(model, rng, 0.5), q1 = q0;
    q0[0] = -1.25;
    q1[0] = 1.25;
    auto lerp = [&](double s) {
      std::vector<double> q(q0.size());
      for (std::size_t i = 0; i < q.size(); ++i) q[i] = q0[i] + s * (q1[i] - q0[i]);
      return q;
    };
    const auto poses = model.forwardKinematics(lerp(tm));
    const auto ahead = model.forwardKinematics(lerp(tm + 1e-4));
    const auto& points = model.links()[tip].points;
    Vec3 far = Vec3::Zero(), v = Vec3::Zero();
    for (const auto& p : points)
      if ((ahead[tip] * p - poses[tip] * p).norm() > v.norm()) v = ahead[tip] * p - poses[tip] * p, far = p;
    const Vec3 u = v.cross(Vec3::UnitZ()).normalized(), w = v.cross(u).normalized();
    for (const Vec3& n : {u, Vec3(-u), w, Vec3(-w)}) {
      // The link's extreme vertex in direction n (across its motion); the cube overlaps it by `depth`.
      Vec3 extreme = poses[tip] * points[0];
      for (const auto& p : points)
        if (n.dot(poses[tip] * p) > n.dot(extreme)) extreme = poses[tip] * p;
      Pose cube = Pose::Identity();
      cube.translation() = extreme + n * (0.5 * side - depth);
      const std::vector<BoxObstacle> boxes = {{Vec3::Constant(side), cube}};
      const TruthScene truth(model, truthObstacles(boxes));
      if (truth.discreteCollides(q0, q1, 100)) continue;  // the 1 % checker sees this one
      const TruthAnswer t = truth.firstTouch(q0, q1, 1e-5);
      if (!t.touches || t.first < 0.49 || t.first > 0.51) continue;
      found = true;
      const RobotCcd ccd(model, ccdObstacles(boxes));
      for (const auto form : {robot::BoundForm::Chord, robot::BoundForm::Trajectory}) {
        RobotCcdOptions options;
        options.bound = form;
        options.check_limits = false;
        const auto r = ccd.query(q0, q1, options);
        EXPECT_EQ(r.status, CcdStatus::Contact) << GetParam();
        EXPECT_LE(r.toc, t.first + 1e-12);
        Tally tally;
        expectAgrees(r, truth, q0, q1, options.tolerance, {}, tally, std::string(GetParam()) + " grazed cube");
        // The hulls' slab carries the approach: a handful of exact distances, not one per turn.
        EXPECT_GT(r.slab_checks, 0) << GetParam();
        EXPECT_LE(r.distance_calls, 12) << GetParam() << ": " << r.iterations << " turns";
      }
      // The same cube moved out to 30 δ beyond the link's extreme vertex at that time: a near
      // miss for that vertex (other parts of the link may still pass nearer, or touch: on the
      // UR5 they do). Ours must agree with the truth either way.
      Pose apart = cube;
      apart.translation() = extreme + n * (0.5 * side + 3e-3);
      const std::vector<BoxObstacle> miss = {{Vec3::Constant(side), apart}};
      const TruthScene miss_truth(model, truthObstacles(miss));
      const RobotCcd miss_ccd(model, ccdObstacles(miss));
      RobotCcdOptions options;
      options.check_limits = false;
      Tally tally;
      expectAgrees(miss_ccd.query(q0, q1, options), miss_truth, q0, q1, options.tolerance, {}, tally,
                   std::string(GetParam()) + " near miss");
      break;
    }
  }
  EXPECT_TRUE(found) << "no edge found that the 1 % discrete checker misses";
}

TEST_P(RealRobot, SelfCollisionAgreesWithGroundTruth) {
  const robot::RobotModel& model = *model_;
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  if (std::string(GetParam()).rfind("irb2400", 0) == 0) setup.skip = {{"link_4", "link_6"}};  // touch by design
  const RobotCcd ccd(model, {}, setup);
  ASSERT_GT(ccd.selfPairs().size(), 10u);
  const TruthScene truth(model, {});
  std::mt19937_64 rng(13);
  Tally tally;
  // Both bound forms: most link pairs of an arm share their first joints, which the pair
  // bound leaves out (JointSegmentBound::pairBound).
  int cover_checks = 0;
  for (int i = 0; i < 6; ++i) {
    const auto q0 = randomWithinLimits(model, rng), q1 = randomWithinLimits(model, rng);
    const auto [chord, trajectory] =
        expectBothFormsAgree(ccd, truth, q0, q1, tally, std::string(GetParam()) + " self edge " + std::to_string(i));
    for (const auto& r : {chord, trajectory}) {
      cover_checks += r.cover_checks;
      if (r.collides) {
        EXPECT_GE(r.other_link, 0);
      }
    }
  }
  // The Puma's and the UR5's links are non-convex meshes whose hulls overlap their neighbours':
  // the convex covers take part (the IRB 2400's links are convex and need none).
  if (std::string(GetParam()).rfind("irb2400", 0) != 0) {
    EXPECT_GT(cover_checks, 0) << GetParam();
  }
  std::printf("%s self-collision: %d contact, %d free, %d ambiguous edges\n", GetParam(), tally.contact, tally.free,
              tally.ambiguous);
  EXPECT_GE(tally.contact + tally.free, 4);
}

// Regression: the UR5's ee_link is a box; against a 1 mm cube the rigid layer's box–box
// distance (GJK) gave a lower bound of 9e-6 for a computed 1e-4+, and the loop could not step
// (10,000 turns at one time). The slab bound now keeps the step going.
TEST(RealRobotRegression, Ur5BoxTipAgainstCubeDoesNotStall) {
  const std::string path = cdist::testing::findRealMesh(kRobots[2]);
  if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(kRobots[2]);
  const robot::RobotModel model = robot::loadUrdf(path);
  std::vector<double> q0 = {-1.25, -2.5815225905516157, -0.47546724641143201, -0.60674827015370081,
                            0.38396684113417212, -2.7648458176030219};
  std::vector<double> q1 = q0;
  q1[0] = 1.25;
  const std::vector<BoxObstacle> boxes = {
      {Vec3::Constant(1e-3), at(-0.79836699192489335, 0.28002739091707435, 0.40999695424294097)}};
  const RobotCcd ccd(model, ccdObstacles(boxes));
  RobotCcdOptions options;
  options.check_limits = false;
  for (const auto form : {robot::BoundForm::Chord, robot::BoundForm::Trajectory}) {
    options.bound = form;
    const auto r = ccd.query(q0, q1, options);
    EXPECT_EQ(r.status, CcdStatus::Contact);
    EXPECT_LT(r.iterations, 500);
    Tally tally;
    expectAgrees(r, TruthScene(model, truthObstacles(boxes)), q0, q1, options.tolerance, {}, tally, "ur5 box tip");
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, RealRobot, ::testing::ValuesIn(kRobots), [](const auto& info) {
  const std::string s = info.param;
  return s.substr(0, s.find('/'));
});

}  // namespace
