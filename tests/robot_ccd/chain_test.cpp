// Robot CCD on a planar chain built in code, against the independent ground truth of
// robot_truth.hpp (FCL distances, Lipschitz-certified bisection): random edges among box
// obstacles with both bounds, a thin plate that a 1 %-resolution discrete checker steps over,
// self-collision of non-adjacent links, and the degenerate and bad inputs.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <utility>

#include "robot/robot_test_util.hpp"
#include "robot_ccd_test_util.hpp"

using namespace cdist;
using namespace cdist::robot_ccd_test;
using ccd::CcdStatus;
using ccd::RobotCcd;
using ccd::RobotCcdOptions;

namespace {

std::vector<BoxObstacle> chainObstacles() {
  return {{Vec3(0.1, 0.1, 0.3), at(0.8, 0.3, 0.1)},
          {Vec3(0.2, 0.05, 0.3), at(-0.5, 0.6, 0.1)},
          {Vec3(0.05, 0.3, 0.3), at(0.2, -0.9, 0.1)},
          {Vec3(0.1, 0.1, 0.1), at(-0.9, -0.4, 0.12)},
          {Vec3(0.002, 0.3, 0.3), at(0.6, -0.3, 0.1)}};  // a thin plate
}

TEST(RobotCcdChain, RandomEdgesAgreeWithGroundTruthBothBounds) {
  const robot::RobotModel model = planarChain();
  const auto boxes = chainObstacles();
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const TruthScene truth(model, truthObstacles(boxes));
  std::mt19937_64 rng(11);
  Tally tally;
  long calls_chord = 0, calls_trajectory = 0;  // loop turns: one distance bound each
  std::normal_distribution<double> N(0.0, 0.4);
  for (int i = 0; i < 50; ++i) {
    // Long edges across the workspace, and short ones as a planner's local steps.
    const auto q0 = randomWithinLimits(model, rng);
    auto q1 = randomWithinLimits(model, rng);
    if (i % 2) {
      for (std::size_t c = 0; c < q1.size(); ++c) q1[c] = std::clamp(q0[c] + N(rng), -kPi, kPi);
    }
    RobotCcdOptions options;
    const auto chord = ccd.query(q0, q1, options);
    options.bound = robot::BoundForm::Trajectory;
    const auto trajectory = ccd.query(q0, q1, options);
    expectAgrees(chord, truth, q0, q1, options.tolerance, {}, tally, "edge " + std::to_string(i) + " chord");
    Tally ignored;
    expectAgrees(trajectory, truth, q0, q1, options.tolerance, {}, ignored, "edge " + std::to_string(i) + " trajectory");
    calls_chord += chord.iterations;
    calls_trajectory += trajectory.iterations;
  }
  // The suite exercises both answers, and the chord bound takes longer steps (fewer turns).
  EXPECT_GE(tally.contact, 8);
  EXPECT_GE(tally.free, 8);
  EXPECT_LT(calls_chord, calls_trajectory);
}

// Many obstacles at every distance, and links of two elements each (the second offset from
// the link frame): the query settles most obstacle pairs on their balls at τ = 0, once per
// link rather than in a loop per pair, and that must use each element's own placement.
TEST(RobotCcdChain, ManyObstaclesAndTwoElementLinksAgreeWithGroundTruth) {
  robot::RobotModel base = planarChain({0.5, 0.4, 0.3});
  std::vector<robot::Link> links = base.links();
  for (std::size_t k = 1; k < links.size(); ++k)  // a knob above each link's far end
    robot::addCollisionShape(links[k], {robot::ShapeType::Box, at(0.9 * links[k].shapes[0].size.x(), 0, 0.08),
                                        Vec3(0.04, 0.04, 0.1), {}});
  const robot::RobotModel model(links, base.joints(), "two-element chain");
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.4, 1.4), h(0.0, 0.25);
  std::vector<BoxObstacle> boxes;
  while (boxes.size() < 40) {
    const Vec3 p(u(rng), u(rng), h(rng));
    if (std::hypot(p.x(), p.y()) > 0.15) boxes.push_back({Vec3(0.05, 0.05, 0.05), at(p.x(), p.y(), p.z())});
  }
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const TruthScene truth(model, truthObstacles(boxes));
  Tally tally;
  std::normal_distribution<double> N(0.0, 0.3);
  int settled_at_once = 0;
  for (int i = 0; i < 16; ++i) {
    const auto q0 = randomWithinLimits(model, rng);
    auto q1 = randomWithinLimits(model, rng);
    if (i % 2) {
      for (std::size_t c = 0; c < q1.size(); ++c) q1[c] = std::clamp(q0[c] + N(rng), -kPi, kPi);
    }
    const auto [chord, trajectory] = expectBothFormsAgree(ccd, truth, q0, q1, tally, "edge " + std::to_string(i));
    settled_at_once += chord.ball_checks;
  }
  EXPECT_GE(tally.contact, 5);  // 11 and 5 when written
  EXPECT_GE(tally.free, 3);
  EXPECT_GT(settled_at_once, 16 * 4 * 40);  // most of the 16 × 7 × 40 pairs
}

// Every joint type (planar base, floating joint, revolute, prismatic, continuous, mimic,
// fixed) and primitives (box, sphere, cylinder), with self-collision: random edges against the
// ground truth, whose speed bound covers planar and floating joints too (robot_truth.cpp).
TEST(RobotCcdChain, EveryJointTypeAgreesWithGroundTruth) {
  const robot::RobotModel model = robot::loadUrdfString(robot::test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  const std::vector<BoxObstacle> boxes = {{Vec3(0.3, 0.3, 1.5), at(1.2, 0.4, 0.3)},
                                          {Vec3(1.5, 0.1, 0.4), at(0.0, -1.0, 0.5)},
                                          {Vec3(0.4, 0.4, 0.4), at(-1.1, 0.8, 1.0)}};
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  const RobotCcd ccd(model, ccdObstacles(boxes), setup);
  const TruthScene truth(model, truthObstacles(boxes));
  std::mt19937_64 rng(17);
  Tally tally;
  int edges = 0;
  for (int i = 0; i < 80 && edges < 30; ++i) {
    const auto q0 = robot::test_util::randomJoints(model, rng, 0.5);
    auto q1 = q0;
    const auto step = robot::test_util::randomJoints(model, rng, 0.3);
    for (std::size_t c = 0; c < q1.size(); ++c) q1[c] += step[c];
    const int quat = model.joints()[model.links()[model.linkIndex("float_link")].parent_joint].value_index + 3;
    if (Eigen::Vector4d(q0[quat], q0[quat + 1], q0[quat + 2], q0[quat + 3]).norm() < 0.3) continue;  // near zero
    ++edges;
    expectBothFormsAgree(ccd, truth, q0, q1, tally, "edge " + std::to_string(i));
  }
  EXPECT_EQ(edges, 30);
  EXPECT_GE(tally.contact, 5);
  EXPECT_GE(tally.free, 5);
}

TEST(RobotCcdChain, FloatingQuaternionsOfAnyLengthGiveTheSameAnswer) {
  // The quaternion of a floating joint need not be unit: scaled by 1e-200 or 1e200 at both
  // ends it is the same motion (the squares of the antiparallel test underflowed or
  // overflowed, and the segment was refused as passing through zero).
  const robot::RobotModel model = robot::loadUrdfString(robot::test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  const std::vector<BoxObstacle> boxes = {{Vec3(0.3, 0.3, 1.5), at(1.2, 0.4, 0.3)},
                                          {Vec3(1.5, 0.1, 0.4), at(0.0, -1.0, 0.5)}};
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const int quat = model.joints()[model.links()[model.linkIndex("float_link")].parent_joint].value_index + 3;
  std::mt19937_64 rng(23);
  RobotCcdOptions options;
  options.check_limits = false;  // random joint vectors, as in the test above
  int contacts = 0;
  for (int i = 0; i < 20; ++i) {
    auto q0 = robot::test_util::randomJoints(model, rng, 0.5);
    auto q1 = q0;
    const auto step = robot::test_util::randomJoints(model, rng, 0.3);
    for (std::size_t c = 0; c < q1.size(); ++c) q1[c] += step[c];
    if (Eigen::Vector4d(q0[quat], q0[quat + 1], q0[quat + 2], q0[quat + 3]).norm() < 0.3) continue;  // near zero
    const auto reference = ccd.query(q0, q1, options);
    contacts += reference.status == ccd::CcdStatus::Contact;
    for (double scale : {1e-200, 1e200}) {
      auto s0 = q0, s1 = q1;
      for (int c = 0; c < 4; ++c) s0[quat + c] *= scale, s1[quat + c] *= scale;
      const auto scaled = ccd.query(s0, s1, options);
      EXPECT_EQ(scaled.status, reference.status) << i << " " << scale;
      // The same contact; the loop stops somewhere in the last δ of the approach, and the
      // rescaled quaternion's last-bit rounding may make it stop one turn sooner or later
      // (the links move about 1 per unit τ here, so δ = 1e-4 is about 1e-4 of τ).
      if (reference.status == ccd::CcdStatus::Contact) {
        EXPECT_NEAR(scaled.toc, reference.toc, 1e-4) << i << " " << scale;
      }
    }
  }
  EXPECT_GE(contacts, 2);
}

TEST(RobotCcdChain, FloatingQuaternionsOfDifferentLengthsAtTheTwoEnds) {
  // The ends' quaternions need not have the same length either: a + τ (b − a) runs through the
  // same rotations as the unit ends' interpolation, only with another timing. Lengths within
  // a factor 1e6 are accepted; beyond, the path nearly cancels the shorter end and loses
  // precision, which is refused with its own message (it used to be called "antiparallel").
  const robot::RobotModel model = robot::loadUrdfString(robot::test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  const std::vector<BoxObstacle> boxes = {{Vec3(0.3, 0.3, 1.5), at(1.2, 0.4, 0.3)},
                                          {Vec3(1.5, 0.1, 0.4), at(0.0, -1.0, 0.5)}};
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const TruthScene truth(model, truthObstacles(boxes));
  const int quat = model.joints()[model.links()[model.linkIndex("float_link")].parent_joint].value_index + 3;
  std::mt19937_64 rng(29);
  RobotCcdOptions options;
  options.check_limits = false;
  Tally tally;
  int same_rotation = 0;
  for (int i = 0; i < 40 && same_rotation < 12; ++i) {
    auto q0 = robot::test_util::randomJoints(model, rng, 0.5);
    auto q1 = q0;
    const auto step = robot::test_util::randomJoints(model, rng, 0.3);
    for (std::size_t c = 0; c < q1.size(); ++c)
      if (c < std::size_t(quat) || c >= std::size_t(quat) + 4) q1[c] += step[c];
    if (Eigen::Vector4d(q0[quat], q0[quat + 1], q0[quat + 2], q0[quat + 3]).norm() < 0.3) continue;  // near zero
    // The floating joint keeps its rotation: a longer or shorter q1 is the same motion.
    const auto reference = ccd.query(q0, q1, options);
    ++same_rotation;
    for (double length : {1e5, 1e-5}) {
      auto s1 = q1;
      for (int c = 0; c < 4; ++c) s1[quat + c] *= length;
      const auto scaled = ccd.query(q0, s1, options);
      EXPECT_EQ(scaled.status, reference.status) << i << " " << length;
      if (reference.status == ccd::CcdStatus::Contact) {
        EXPECT_NEAR(scaled.toc, reference.toc, 1e-9) << i << " " << length;
      }
    }
    // A rotation too, with a 30 times longer end: against the ground truth (same path).
    auto r1 = q1;
    for (int c = 0; c < 4; ++c) r1[quat + c] = 30.0 * (q0[quat + c] + step[quat + c]);
    if (Eigen::Vector4d(r1[quat], r1[quat + 1], r1[quat + 2], r1[quat + 3]).norm() < 3.0) continue;
    expectBothFormsAgree(ccd, truth, q0, r1, tally, "edge " + std::to_string(i));
  }
  EXPECT_EQ(same_rotation, 12);
  EXPECT_GE(tally.contact + tally.free, 8);
  // Refused, each with its own message: lengths that differ by more than 1e6 (pointing alike),
  // and antiparallel ends of any lengths.
  auto q0 = robot::test_util::randomJoints(model, rng, 0.5), q1 = q0;
  for (int c = 0; c < 4; ++c) q0[quat + c] = c == 0 ? 1.0 : 0.0;
  const auto refused = [&](const std::vector<double>& a, const std::vector<double>& b, const std::string& needle) {
    try {
      ccd.query(a, b, options);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("floating joint 'free'"), std::string::npos) << e.what();
    }
  };
  for (double length : {1e7, 1e-7, 1e200, 1e-200}) {
    for (int c = 0; c < 4; ++c) q1[quat + c] = c == 0 ? length : 0.0;
    refused(q0, q1, "differ too much in length");
    refused(q1, q0, "differ too much in length");
  }
  for (double length : {1.0, 1e-3, 1e3}) {
    for (int c = 0; c < 4; ++c) q1[quat + c] = c == 0 ? -length : (c == 1 ? 1e-9 * length : 0.0);
    refused(q0, q1, "antiparallel");
  }
}

TEST(RobotCcdChain, ThinPlateBetweenTwoSamplesOfADiscreteChecker) {
  // A 1 cm thin arm swings 3 rad about the base joint; its tip moves ~3.9 cm per 1 % of the
  // edge. A 2 mm plate stands across the tip's path where the arm is at τ = 0.505, halfway
  // between the samples τ = 0.50 and 0.51 of a 1 %-resolution checker.
  const robot::RobotModel model = planarChain({0.5, 0.5, 0.3}, kPi, 0.01);
  const std::vector<double> q0 = {-1.5, 0, 0}, q1 = {1.5, 0, 0};
  const double angle = -1.5 + 0.505 * 3.0;
  Pose plate = at(1.2 * std::cos(angle), 1.2 * std::sin(angle), 0.1);
  plate.linear() = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  const std::vector<BoxObstacle> boxes = {{Vec3(0.1, 0.002, 0.1), plate}};
  const RobotCcd ccd(model, ccdObstacles(boxes));
  const TruthScene truth(model, truthObstacles(boxes));

  EXPECT_FALSE(truth.discreteCollides(q0, q1, 100)) << "the 1 % checker should miss the plate";
  EXPECT_TRUE(truth.discreteCollides(q0, q1, 1000)) << "the 0.1 % checker sees it";
  for (const auto form : {robot::BoundForm::Chord, robot::BoundForm::Trajectory}) {
    RobotCcdOptions options;
    options.bound = form;
    const auto r = ccd.query(q0, q1, options);
    EXPECT_EQ(r.status, CcdStatus::Contact);
    EXPECT_EQ(model.links()[r.link].name, "link3");
    EXPECT_EQ(r.obstacle, 0);
    EXPECT_GT(r.toc, 0.49);
    EXPECT_LT(r.toc, 0.505);
    Tally tally;
    expectAgrees(r, truth, q0, q1, options.tolerance, {}, tally, "thin plate");
    EXPECT_EQ(tally.contact, 1);
  }
}

// The obstacle pairs of one link element share their loop's turns (element_loop.hpp): a
// pair near an obstacle the link leaves sets the pace with steps that grow as it gets away,
// while a thin plate further on holds a certificate from an earlier turn. A step that
// outran that certificate would jump the plate. Plates at several places along the sweep,
// each run with the near box, against the truth.
TEST(RobotCcdChain, SharedTurnsStayWithinEveryPairsCertificate) {
  const robot::RobotModel model = planarChain({1.0}, kPi, 0.05);
  const std::vector<double> q0 = {0.0}, q1 = {2.5};
  int contacts = 0;
  for (double plate_angle = 0.4; plate_angle < 2.45; plate_angle += 0.1) {
    for (double plate_radius : {0.35, 0.7, 0.95}) {
      Pose plate = at(plate_radius * std::cos(plate_angle), plate_radius * std::sin(plate_angle), 0.1);
      plate.linear() = Eigen::AngleAxisd(plate_angle, Vec3::UnitZ()).toRotationMatrix();
      const std::vector<BoxObstacle> boxes = {{Vec3(0.02, 0.02, 0.05), at(0.6, -0.06, 0.1)},  // left behind
                                              {Vec3(0.1, 0.002, 0.1), plate}};
      const RobotCcd ccd(model, ccdObstacles(boxes));
      const TruthScene truth(model, truthObstacles(boxes));
      Tally tally;
      const std::string what = "plate at " + std::to_string(plate_angle) + " rad, r = " + std::to_string(plate_radius);
      expectBothFormsAgree(ccd, truth, q0, q1, tally, what);
      EXPECT_EQ(tally.contact, 1) << what;
      contacts += tally.contact;
    }
  }
  EXPECT_GE(contacts, 60);
}

// A planner's path: consecutive edges checked with one workspace, so every pair starts its
// searches where its loop ended on the previous edge (CcdWarmStart). Each answer against the
// truth, obstacles and self-collision; the warm state is then used on an unrelated edge.
TEST(RobotCcdChain, ConsecutiveEdgesWithOneWorkspaceAgreeWithGroundTruth) {
  const robot::RobotModel model = planarChain({0.4, 0.4, 0.4, 0.4});
  const auto boxes = chainObstacles();
  ccd::SelfCollisionSetup self;
  self.enabled = true;
  const RobotCcd ccd(model, ccdObstacles(boxes), self);
  const TruthScene truth(model, truthObstacles(boxes));
  auto ws = ccd.makeWorkspace();
  ASSERT_GT(ws.warm.size(), ccd.selfPairs().size());  // one state per pair: obstacle and self pairs
  std::mt19937_64 rng(12);
  std::normal_distribution<double> step(0.0, 0.15);
  Tally tally;
  std::vector<double> q = randomWithinLimits(model, rng);
  int warm_used = 0;
  for (int i = 0; i < 40; ++i) {
    std::vector<double> next = q;
    for (double& v : next) v = std::clamp(v + step(rng), -kPi, kPi);
    if (i == 30) next = randomWithinLimits(model, rng);  // a jump: the state no longer fits
    RobotCcdOptions options;
    for (const auto& w : ws.warm) warm_used += w.simplex_size > 0;
    const auto r = ccd.query(q.data(), next.data(), ws, options);
    expectAgrees(r, truth, q, next, options.tolerance, ccd.selfPairs(), tally, "path edge " + std::to_string(i));
    q = r.collides ? randomWithinLimits(model, rng) : next;  // after a contact the planner goes elsewhere
  }
  EXPECT_GT(warm_used, 40);  // the pairs carried their simplices over
  EXPECT_GE(tally.free, 10);
}

// "linkA-linkB" for each pair.
std::vector<std::string> pairNames(const robot::RobotModel& model, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::string> out;
  for (auto [a, b] : pairs) out.push_back(model.links()[a].name + "-" + model.links()[b].name);
  return out;
}

TEST(RobotCcdChain, SelfCollisionPairsAndOverrides) {
  const robot::RobotModel model = planarChain({0.4, 0.4, 0.4, 0.4});
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  EXPECT_EQ(pairNames(model, ccd::selfCollisionPairs(model, setup)),
            (std::vector<std::string>{"base-link2", "base-link3", "base-link4", "link1-link3", "link1-link4",
                                      "link2-link4"}));
  setup.skip = {{"link3", "link1"}};
  setup.check = {{"link1", "link2"}};
  EXPECT_EQ(pairNames(model, ccd::selfCollisionPairs(model, setup)),
            (std::vector<std::string>{"base-link2", "base-link3", "base-link4", "link1-link2", "link1-link4",
                                      "link2-link4"}));
  setup.skip_adjacent = false;
  setup.skip.clear();
  EXPECT_EQ(ccd::selfCollisionPairs(model, setup).size(), 10u);
  auto expectSetupError = [&](const ccd::SelfCollisionSetup& bad, const std::string& part) {
    try {
      ccd::selfCollisionPairs(model, bad);
      ADD_FAILURE() << "expected an error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  setup.check = {{"link1", "nosuch"}};
  expectSetupError(setup, "'nosuch'");
  setup.check.clear();
  setup.skip = {{"link2", "link2"}};  // a link with itself: a mistake, not a no-op
  expectSetupError(setup, "names link 'link2' twice");
}

TEST(RobotCcdChain, SrdfEntriesSelectThePairs) {
  const robot::RobotModel model = planarChain({0.4, 0.4, 0.4, 0.4});
  robot::SrdfCollisions srdf;
  srdf.disabled = {{"base", "link3"}};
  srdf.disabled_default = {"link1"};                   // link1 against nothing ...
  srdf.enabled = {{"link3", "link1"}, {"link2", "link3"}, {"base", "link3"}};  // ... but link3; adjacent link2-link3
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  ccd::applySrdf(setup, srdf, model);
  // base-link3 stays disabled although enabled too (an explicit disable wins).
  EXPECT_EQ(pairNames(model, ccd::selfCollisionPairs(model, setup)),
            (std::vector<std::string>{"base-link2", "base-link4", "link1-link3", "link2-link3", "link2-link4"}));
}

TEST(RobotCcdChain, SelfCollisionAgreesWithGroundTruth) {
  const robot::RobotModel model = planarChain({0.4, 0.4, 0.4, 0.4});
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  const RobotCcd ccd(model, {}, setup);
  const TruthScene truth(model, {});
  std::mt19937_64 rng(5);
  Tally tally;
  int self_contacts = 0;
  for (int i = 0; i < 30; ++i) {
    const auto q0 = randomWithinLimits(model, rng), q1 = randomWithinLimits(model, rng);
    const auto r = ccd.query(q0, q1);
    expectAgrees(r, truth, q0, q1, 1e-4, ccd.selfPairs(), tally, "self edge " + std::to_string(i));
    if (r.collides) {
      EXPECT_GE(r.other_link, 0);
      EXPECT_EQ(r.obstacle, -1);
      ++self_contacts;
    }
  }
  EXPECT_GE(tally.contact, 5);
  EXPECT_GE(tally.free, 5);
  EXPECT_EQ(self_contacts, tally.contact + 0 * tally.ambiguous) << "ambiguous edges: " << tally.ambiguous;
}

// An edge of a planar chain that starts nearly straight (every joint within ±0.05 rad) and
// curls up: the base joint ends within ±base_turn, every other joint turns by
// sign · U(bend, bend + spread), so links far apart at τ = 0 come into contact late.
std::pair<std::vector<double>, std::vector<double>> curlingEdge(int joints, std::mt19937_64& rng, double sign,
                                                                double base_turn, double bend, double spread) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> q0(joints), q1(joints);
  for (int j = 0; j < joints; ++j) {
    q0[j] = 0.05 * (2 * U(rng) - 1);
    q1[j] = j == 0 ? base_turn * (2 * U(rng) - 1) : sign * (bend + spread * U(rng));
  }
  return {q0, q1};
}

// A long chain that starts nearly straight and curls up: links far apart at τ = 0 come into
// contact late in the segment. The query settles self pairs on their balls at τ = 0 from one
// preparation of every link's bound (robot_ccd_query.cpp, SelfPairsAtStart); a pair settled
// on a bound over less than the rest of the segment would miss these contacts.
TEST(RobotCcdChain, SelfPairsFarApartAtTheStartThatMeetLateAgreeWithGroundTruth) {
  const robot::RobotModel model = planarChain(std::vector<double>(10, 0.3));
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  const RobotCcd ccd(model, {}, setup);
  const TruthScene truth(model, {});
  std::mt19937_64 rng(19);
  Tally tally;
  int late = 0;
  for (int i = 0; i < 30; ++i) {
    const auto [q0, q1] = curlingEdge(10, rng, i % 2 ? 1.0 : -1.0, 1.0, 0.4, 0.5);  // curls by 3.6 … 8.1 rad
    const auto r = ccd.query(q0, q1);
    expectAgrees(r, truth, q0, q1, 1e-4, ccd.selfPairs(), tally, "fold edge " + std::to_string(i));
    if (r.collides && r.toc > 0.5) ++late;
  }
  EXPECT_GE(tally.contact, 10);
  EXPECT_GE(late, 5) << "contacts late in the segment";
}

// Links of three elements each (the element pairs of one link pair share one loop's turns,
// robot_ccd_query.cpp): the curling chain against the ground truth, both bound forms. The
// extra elements are short boxes at a third and two thirds of each link, raised so that
// they also meet on their own.
TEST(RobotCcdChain, SelfPairsOfThreeElementLinksShareTurnsAndAgreeWithGroundTruth) {
  robot::RobotModel base = planarChain(std::vector<double>(8, 0.3));
  std::vector<robot::Link> links = base.links();
  for (std::size_t k = 1; k < links.size(); ++k)
    for (double along : {0.1, 0.2})
      robot::addCollisionShape(links[k], {robot::ShapeType::Box, at(along, 0, 0.04), Vec3(0.06, 0.08, 0.08), {}});
  const robot::RobotModel model(links, base.joints(), "three-element chain");
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  const RobotCcd ccd(model, {}, setup);
  const TruthScene truth(model, {});
  std::mt19937_64 rng(29);
  Tally tally;
  for (int i = 0; i < 24; ++i) {
    const auto [q0, q1] = curlingEdge(8, rng, i % 2 ? 1.0 : -1.0, 1.0, 0.5, 0.6);
    expectBothFormsAgree(ccd, truth, q0, q1, tally, "three-element edge " + std::to_string(i));
  }
  EXPECT_GE(tally.contact, 8);
}

// RobotCcdOptions::max_seconds: on the curling chain (self-collision) and among boxes, a
// budget far below the query's own time ends it "unresolved" at a time no later than the
// truth's first touch, never "free" where the truth touches; an ample budget changes nothing;
// a value that is not positive is refused.
TEST(RobotCcdChain, TimeBudgetEndsUnresolvedNeverFreeNeverLate) {
  const robot::RobotModel model = planarChain(std::vector<double>(10, 0.3));
  ccd::SelfCollisionSetup setup;
  setup.enabled = true;
  std::vector<BoxObstacle> boxes;
  for (int i = 0; i < 12; ++i) boxes.push_back({Vec3(0.1, 0.1, 0.3), at(-1.5 + 0.27 * i, 1.2 - 0.2 * (i % 3), 0.1)});
  const RobotCcd ccd(model, ccdObstacles(boxes), setup);
  const TruthScene truth(model, truthObstacles(boxes));
  std::mt19937_64 rng(23);
  int cut = 0, touching = 0;
  for (int i = 0; i < 16; ++i) {
    const auto [q0, q1] = curlingEdge(10, rng, i % 2 ? 1.0 : -1.0, 1.5, 0.4, 0.5);
    ccd::RobotCcdOptions ample, tight;
    ample.max_seconds = 1e3;
    tight.max_seconds = 1e-6;
    const auto full = ccd.query(q0, q1), same = ccd.query(q0, q1, ample), r = ccd.query(q0, q1, tight);
    const std::string what = "edge " + std::to_string(i);
    EXPECT_EQ(same.status, full.status) << what;
    EXPECT_EQ(same.iterations, full.iterations) << what;
    const TruthAnswer t = truth.firstTouch(q0, q1, 1e-5, ccd.selfPairs());
    touching += t.touches;
    if (t.touches) {
      EXPECT_TRUE(r.collides) << what;
      EXPECT_LE(r.toc, t.first + 1e-12) << what;
    }
    if (r.status == ccd::CcdStatus::Unresolved) {
      ++cut;
      EXPECT_LE(r.toc, full.collides ? full.toc : 1.0) << what;
    } else {
      EXPECT_EQ(r.status, full.status) << what;  // done before the budget ran out
    }
  }
  EXPECT_GE(touching, 4);
  EXPECT_GE(cut, 8);
  for (double seconds : {0.0, -1.0, std::nan("")}) {
    ccd::RobotCcdOptions bad;
    bad.max_seconds = seconds;
    EXPECT_THROW(ccd.query(std::vector<double>(10, 0.0), std::vector<double>(10, 0.1), bad), Error) << seconds;
  }
}

TEST(RobotCcdChain, DegenerateEdgesAndFarLinks) {
  const robot::RobotModel model = planarChain();
  const RobotCcd ccd(model, ccdObstacles({{Vec3(0.1, 0.1, 0.1), at(0, -0.8, 0.1)}}));
  // No motion, away from everything: free; every link settles in one turn.
  const std::vector<double> q = {1.0, 0.2, 0.1};
  auto r = ccd.query(q, q);
  EXPECT_EQ(r.status, CcdStatus::Free);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_FALSE(std::isfinite(r.toc));
  // No motion, touching the plate: initial contact, toc 0.
  const RobotCcd touching(model, ccdObstacles({{Vec3(0.1, 0.1, 0.1), at(0.5, 0, 0.1)}}));
  r = touching.query(std::vector<double>{0, 0, 0}, std::vector<double>{0, 0, 0});
  EXPECT_EQ(r.status, CcdStatus::InitialContact);
  EXPECT_EQ(r.toc, 0.0);
  // An environment far away: settled by the bounding balls, no exact distance at all.
  const RobotCcd far(model, ccdObstacles({{Vec3(0.1, 0.1, 0.1), at(10, 0, 0)}}));
  r = far.query(std::vector<double>{-3, -3, -3}, std::vector<double>{3, 3, 3});
  EXPECT_EQ(r.status, CcdStatus::Free);
  EXPECT_EQ(r.distance_calls, 0);
  EXPECT_EQ(r.iterations, 4);
  // Nothing to check: free at once.
  const RobotCcd empty(model, {});
  r = empty.query(std::vector<double>{-3, -3, -3}, std::vector<double>{3, 3, 3});
  EXPECT_EQ(r.status, CcdStatus::Free);
  EXPECT_EQ(r.iterations, 0);
}

TEST(RobotCcdChain, IterationBudgetGivesUnresolvedNeverFree) {
  const robot::RobotModel model = planarChain({0.5, 0.5, 0.3}, kPi, 0.01);
  Pose plate = at(1.2, 0, 0.1);
  const RobotCcd ccd(model, ccdObstacles({{Vec3(0.1, 0.002, 0.1), plate}}));
  RobotCcdOptions options;
  options.max_iterations = 2;
  const auto r = ccd.query(std::vector<double>{-1.5, 0, 0}, std::vector<double>{1.5, 0, 0}, options);
  EXPECT_EQ(r.status, CcdStatus::Unresolved);
  EXPECT_TRUE(r.collides);
  EXPECT_GE(r.toc, 0.0);
  EXPECT_LT(r.toc, 0.5);
  EXPECT_EQ(model.links()[r.link].name, "link3");
}

void expectError(const std::function<void()>& f, ErrorCode code, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected an error containing " << part;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// A continuous joint wound to q0 (a wheel after a long run) turns a box 100 out by 0.02 rad,
// past a small cube 0.3 δ beyond the box's path at τ = 0.5. At 1e11 rad the rounding of
// q(τ) alone is 1e-5 rad, 1e-3 at the box: the computed poses stray from the exact motion by
// far more than the δ/2 every step keeps, and the loop reported contact up to 7e-5 of the
// edge late. Now that rounding is part of the margin: there the tolerance is refused with
// its cause, and at smaller values the answers agree with the ground truth.
TEST(RobotCcdChain, AJointWoundToAHugeAngleCountsItsRounding) {
  const robot::RobotModel model = robot::loadUrdfString(R"(<robot name="wheel"><link name="base"/>
    <link name="arm"><collision><origin xyz="100 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <joint name="spin" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint></robot>)",
                                                        "wheel.urdf");
  const double delta = 1e-4;
  RobotCcdOptions options;
  options.tolerance = delta;
  for (const double wound : {0.0, 1e6, 1e8, 1e11}) {
    const std::vector<double> q0 = {wound}, q1 = {wound + 0.02}, half = {wound + 0.01};
    const Pose arm = model.forwardKinematics(half)[1];
    const Vec3 ahead = arm * Vec3(100.05 + 0.01 + 0.3 * delta, 0, 0);
    Pose cube_pose = Pose::Identity();
    cube_pose.linear() = arm.linear(), cube_pose.translation() = ahead;
    const std::vector<BoxObstacle> placed = {{Vec3::Constant(0.02), cube_pose}};
    const RobotCcd ccd(model, ccdObstacles(placed));
    if (wound == 1e11) {
      expectError([&] { ccd.query(q0, q1, options); }, ErrorCode::InvalidArgument, "rounding of the joint values");
      continue;
    }
    const TruthScene truth(model, truthObstacles(placed));
    Tally tally;
    expectAgrees(ccd.query(q0, q1, options), truth, q0, q1, delta, {}, tally, "wound to " + std::to_string(wound));
  }
}

// A prismatic joint at 1e14 whose travel a fixed joint's −1e14 cancels: the plate moves by τ
// exactly, but forward kinematics composes its position at 1e14, where one ulp is 0.016, and
// the computed plate jumped over a wall as thin as itself between two poses; the edge was
// reported free (an audit, 2026-12-25). Each frame's distance from the base now counts in the
// rounding margin: there the tolerance is refused with its cause; at 1e4 (ulp 2e-12) the
// answer is the contact.
TEST(RobotCcdChain, FarFramesCountTheirRoundingEvenWhenTheLinkEndsNearTheBase) {
  for (const double far : {1e4, 1e14}) {
    const std::string urdf = R"(<robot name="slider"><link name="base"/><link name="carriage"/>
      <link name="plate"><collision><geometry><box size="1e-6 1 1"/></geometry></collision></link>
      <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/><axis xyz="1 0 0"/>
        <limit lower="-1e15" upper="1e15" effort="1" velocity="1"/></joint>
      <joint name="back" type="fixed"><parent link="carriage"/><child link="plate"/><origin xyz=")" +
                             std::to_string(-far) + R"( 0 0"/></joint></robot>)";
    const robot::RobotModel model = robot::loadUrdfString(urdf, "slider.urdf");
    const std::vector<BoxObstacle> wall = {{Vec3(1e-6, 1, 1), makePose(Vec3(0.5078125, 0, 0), 1, 0, 0, 0)}};
    const RobotCcd ccd(model, ccdObstacles(wall));
    for (const robot::BoundForm form : {robot::BoundForm::Chord, robot::BoundForm::Trajectory}) {
      RobotCcdOptions options;
      options.bound = form;
      const std::vector<double> q0 = {far}, q1 = {far + 1};
      if (far == 1e14) {
        expectError([&] { ccd.query(q0, q1, options); }, ErrorCode::InvalidArgument, "rounding of the joint values");
        continue;
      }
      const auto r = ccd.query(q0, q1, options);
      EXPECT_EQ(r.status, CcdStatus::Contact);
      EXPECT_NEAR(r.toc, 0.5078125 - 1e-6, 1e-4);
      EXPECT_LE(r.toc, 0.5078125 - 1e-6 + 1e-9);
    }
  }
}

// An obstacle so far out that δ cannot be honoured there (1e9 from the base: margin 2e-4)
// but that the bounding balls settle at once does not refuse the query; the answers are those
// of the environment without it. (The tolerance used to be checked for every pair at once.)
TEST(RobotCcdChain, AFarObstacleTheBallsSettleDoesNotRefuseTheQuery) {
  const robot::RobotModel model = planarChain({0.5, 0.5, 0.3}, 2.0);
  const std::vector<ccd::Obstacle> near = ccdObstacles(chainObstacles());
  std::vector<ccd::Obstacle> with_far = near;
  with_far.push_back({ccd::Body::sphere(0.5), at(1e9, 0, 0), "far"});
  const RobotCcd reference(model, near), ccd(model, with_far);
  std::mt19937_64 rng(5);
  RobotCcdOptions options;
  options.check_limits = false;
  int contacts = 0;
  for (int i = 0; i < 20; ++i) {
    const auto q0 = robot::test_util::randomJoints(model, rng, 0.5);
    auto q1 = q0;
    const auto step = robot::test_util::randomJoints(model, rng, 1.0);
    for (std::size_t c = 0; c < q1.size(); ++c) q1[c] += step[c];
    const auto expected = reference.query(q0, q1, options);
    ccd::RobotCcdResult r;
    ASSERT_NO_THROW(r = ccd.query(q0, q1, options)) << i;
    EXPECT_EQ(r.status, expected.status) << i;
    if (expected.status == ccd::CcdStatus::Contact) {
      EXPECT_EQ(r.toc, expected.toc) << i;
    }
    contacts += expected.status == ccd::CcdStatus::Contact;
  }
  EXPECT_GE(contacts, 2);
}

TEST(RobotCcdChain, BadInputs) {
  const robot::RobotModel model = planarChain({0.5, 0.5, 0.3}, 2.0);
  const RobotCcd ccd(model, ccdObstacles(chainObstacles()));
  const std::vector<double> ok = {0, 0, 0};
  expectError([&] { ccd.query(std::vector<double>{0, 0}, ok); }, ErrorCode::InvalidArgument, "q0: ");
  expectError([&] { ccd.query(ok, std::vector<double>{0, 0, 0, 0}); }, ErrorCode::InvalidArgument, "takes 3");
  expectError([&] { ccd.query(ok, std::vector<double>{0, NAN, 0}); }, ErrorCode::NonFiniteValue, "j2");
  expectError([&] { ccd.query(ok, std::vector<double>{0, 2.5, 0}); }, ErrorCode::InvalidArgument,
              "q1: joint 'j2' = 2.5 is outside its limits [-2, 2]");
  RobotCcdOptions options;
  options.check_limits = false;
  EXPECT_NO_THROW(ccd.query(ok, std::vector<double>{0, 2.5, 0}, options));
  options.tolerance = 0;
  expectError([&] { ccd.query(ok, ok, options); }, ErrorCode::InvalidArgument, "tolerance");
  options.tolerance = 1e-4;
  options.max_iterations = 0;
  expectError([&] { ccd.query(ok, ok, options); }, ErrorCode::InvalidArgument, "max_iterations");

  // A link with points only (no shapes) can do DISP but not CCD.
  std::vector<robot::Link> links(2);
  links[0].name = "a";
  links[1].name = "b";
  links[1].points = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  robot::Joint j;
  j.name = "j";
  j.type = robot::JointType::Continuous;
  j.parent_link = 0;
  j.child_link = 1;
  j.axis = Vec3::UnitZ();
  expectError([&] { RobotCcd(robot::RobotModel(links, {j}, "points.urdf"), {}); }, ErrorCode::InvalidModel,
              "points.urdf: link 'b' has collision points but no collision shapes");

  // An obstacle with a NaN in its pose is refused when the environment is built, by name (a
  // query used to refuse it as "pose of B").
  std::vector<ccd::Obstacle> obstacles = ccdObstacles(chainObstacles());
  obstacles[1].name = "nanbox";
  obstacles[1].pose.translation().y() = NAN;
  expectError([&] { RobotCcd(model, obstacles); }, ErrorCode::NonFiniteValue, "obstacle 'nanbox' pose is not finite");
}

// The ground truth takes boxes as solids, as cdist does (found by an audit, 2026-12-25): an
// element inside another link's box was "apart" from it (its surface far from the box's
// surface), so the truth could not have caught a false "free" there. And a flat box (a zero
// side) is measured without its faces of no area (FCL's triangle distance returned 6.9e-310
// for some poses of one in the audit).
TEST(RobotCcdChain, TheGroundTruthTakesBoxesAsSolids) {
  const robot::RobotModel model = robot::loadUrdfString(R"(<?xml version="1.0"?>
<robot name="nested">
  <link name="base"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="inner"><collision><origin xyz="0.1 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="flat"><collision><origin xyz="2 0 0"/><geometry><box size="0.5 0.5 0"/></geometry></collision></link>
  <joint name="j" type="continuous"><parent link="base"/><child link="inner"/><axis xyz="0 0 1"/></joint>
  <joint name="k" type="continuous"><parent link="base"/><child link="flat"/><axis xyz="0 0 1"/></joint>
</robot>
)", "nested.urdf");
  const TruthScene truth(model, {});
  const std::vector<double> q{0.3, 0};
  EXPECT_EQ(truth.distance(q, 1, 0), 0.0);  // the small box is inside the large one
  EXPECT_NEAR(truth.distance(q, 2, 0), 2 - 0.25 - 0.5, 1e-9);  // the flat box is 1.25 from the large one
  ccd::SelfCollisionSetup self;
  self.enabled = true;
  self.check = {{"inner", "base"}};
  const RobotCcd ccd(model, {}, self);
  EXPECT_EQ(ccd.query(q, q).status, CcdStatus::InitialContact);
}

}  // namespace
