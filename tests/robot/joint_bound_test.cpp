// Joint-space motion bounds (ARCHITECTURE fact 8) are valid: along random straight joint
// segments, for random sub-intervals [t, t + Δ] and densely sampled s in them, no vertex of
// any link moves from its place at t by more than the chord bound, and the chord bound never
// exceeds the trajectory-length bound. Checked on a chain with every joint type (floating,
// planar, prismatic, mimic), on the real arms, and for tiny and large motions. For a single
// revolute joint moving less than π the chord bound is attained (it is not needlessly loose).
#include <cdist/error.hpp>
#include <cdist/robot/joint_bound.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "robot_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot;

namespace {

std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double s) {
  std::vector<double> q(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) q[i] = a[i] + s * (b[i] - a[i]);
  return q;
}

// A segment of the all-joints chain (test_util::kAllJointsUrdf) on which only the shoulder
// turns, by `angle` rad.
std::pair<std::vector<double>, std::vector<double>> shoulderSweep(const RobotModel& m, double angle) {
  std::vector<double> q0(13, 0.0);
  q0[6] = 1;  // identity quaternion
  auto q1 = q0;
  q1[m.joints()[m.actuatedJoints()[2]].value_index] = angle;
  return {q0, q1};
}

// Largest displacement of each link's vertices from q(t) over s sampled in [t, t + delta].
std::vector<double> sampledDisplacement(const RobotModel& m, const std::vector<double>& q0, const std::vector<double>& q1,
                                        double t, double delta, int samples) {
  const auto at_t = m.forwardKinematics(lerp(q0, q1, t));
  std::vector<double> best(m.links().size(), 0.0);
  for (int i = 1; i <= samples; ++i) {
    const auto at_s = m.forwardKinematics(lerp(q0, q1, t + delta * i / samples));
    for (std::size_t k = 0; k < m.links().size(); ++k)
      for (const auto& p : m.links()[k].points) best[k] = std::max(best[k], (at_s[k] * p - at_t[k] * p).norm());
  }
  return best;
}

constexpr const char* kUr5 = "ur5/urdf/ur5_robot.urdf";

// A random segment q0 → q0 + step (step scaled by `scale`); false when q1 is not a valid
// joint vector (a floating quaternion's 4-vector too close to zero for FK).
bool randomSegment(const RobotModel& m, std::mt19937_64& rng, double scale, std::vector<double>& q0,
                   std::vector<double>& q1) {
  q0 = test_util::randomJoints(m, rng);
  q1 = q0;
  const auto step = test_util::randomJoints(m, rng, scale);
  for (std::size_t c = 0; c < q1.size(); ++c) q1[c] += step[c];
  try {
    m.checkJointVector(q1.data(), q1.size());
  } catch (const Error&) {
    return false;
  }
  return true;
}

// Sub-interval [t, t + delta] of the i-th segment: every third starts at 0, every fourth
// runs to the end.
std::pair<double, double> randomSubInterval(int i, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  const double t = i % 3 == 0 ? 0.0 : U(rng) * 0.8;
  return {t, (1 - t) * (i % 4 == 0 ? 1.0 : U(rng))};
}

void checkBounds(const RobotDisp& robot, int segments, double scale, std::uint64_t seed, int samples = 40) {
  std::mt19937_64 rng(seed);
  const RobotModel& m = robot.model();
  JointSegmentBound bound(robot);
  for (int i = 0; i < segments; ++i) {
    std::vector<double> q0, q1;
    if (!randomSegment(m, rng, scale, q0, q1)) continue;
    const auto [t, delta] = randomSubInterval(i, rng);
    bound.prepare(q0.data(), q1.data(), t);
    const auto moved = sampledDisplacement(m, q0, q1, t, delta, samples);
    for (std::size_t k = 0; k < m.links().size(); ++k) {
      if (!robot.hasGeometry(int(k))) continue;
      const double chord = bound.chord(int(k), delta), traj = bound.trajectory(int(k), delta);
      ASSERT_LE(moved[k], chord * (1 + 1e-12) + 1e-12)
          << "link " << m.links()[k].name << " segment " << i << " t " << t << " delta " << delta;
      ASSERT_LE(chord, traj * (1 + 1e-12) + 1e-15) << "link " << m.links()[k].name;
      // Monotone in Δ.
      ASSERT_LE(bound.chord(int(k), 0.5 * delta), chord * (1 + 1e-12) + 1e-15);
    }
  }
}

// largestStep(link, budget, form, max) against bisection on the bound itself: the step it
// returns is feasible (bound ≤ budget) and within 0.1 % of the largest feasible step, for
// budgets from 1e-6 of the whole-segment bound (tiny steps, where chord ≈ arc) to above it.
void checkStepInversion(const RobotDisp& robot, int segments, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const RobotModel& m = robot.model();
  JointSegmentBound bound(robot);
  int checked = 0;
  for (int i = 0; i < segments; ++i) {
    std::vector<double> q0, q1;
    if (!randomSegment(m, rng, scale, q0, q1)) continue;
    bound.prepare(q0.data(), q1.data(), 0.0);
    for (std::size_t k = 0; k < m.links().size(); ++k) {
      if (!robot.hasGeometry(int(k)) || bound.terms(int(k)).empty()) continue;
      for (BoundForm form : {BoundForm::Chord, BoundForm::Trajectory}) {
        const double whole = form == BoundForm::Chord ? bound.chord(int(k), 1.0) : bound.trajectory(int(k), 1.0);
        if (!(whole > 0)) continue;
        const double budget = whole * std::pow(10.0, -6.0 + 6.5 * U(rng));
        const double got = bound.largestStep(int(k), budget, form, 1.0);
        auto value = [&](double d) { return form == BoundForm::Chord ? bound.chord(int(k), d) : bound.trajectory(int(k), d); };
        ASSERT_LE(value(got), budget) << "infeasible step, link " << m.links()[k].name;
        double lo = 0, hi = 1;  // the largest feasible step by bisection
        if (value(1.0) <= budget) lo = hi;
        while (hi - lo > 1e-12) {
          const double mid = 0.5 * (lo + hi);
          (value(mid) <= budget ? lo : hi) = mid;
        }
        EXPECT_GE(got, lo * (1 - 1.001e-3) - 1e-12) << "step " << got << " vs largest " << lo << ", link "
                                                     << m.links()[k].name << ", budget / whole " << budget / whole;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, segments);
}

// pairBound(a, b) bounds how far the two links move relative to each other: in the frame F
// carried by the joints they share (the child link of the last shared joint, the base if none),
// no point of a or b moves further over [t, t + Δ] than the pair bound says in sum — so their
// distance, the same in any frame, changes by at most that much.
void checkPairBounds(const RobotDisp& robot, int segments, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const RobotModel& m = robot.model();
  JointSegmentBound bound(robot), pair_only(robot);  // pair_only: prepared by prepareLinks(a, b)
  std::vector<int> links;
  for (std::size_t k = 0; k < m.links().size(); ++k)
    if (robot.hasGeometry(int(k))) links.push_back(int(k));
  int with_shared = 0, tighter = 0;
  for (int i = 0; i < segments; ++i) {
    std::vector<double> q0, q1;
    if (!randomSegment(m, rng, scale, q0, q1)) continue;
    const auto [t, delta] = randomSubInterval(i, rng);
    bound.prepare(q0.data(), q1.data(), t);
    const auto at_t = m.forwardKinematics(lerp(q0, q1, t));
    for (int a : links)
      for (int b : links) {
        if (a >= b) continue;
        const int shared = bound.sharedJoints(a, b);
        with_shared += shared > 0;
        const int carrier = shared > 0 ? m.joints()[bound.terms(a)[shared - 1].joint].child_link : -1;
        auto inFrame = [&](const std::vector<Pose>& poses, int k, const Vec3& p) {
          return carrier < 0 ? Vec3(poses[k] * p) : Vec3(poses[carrier].inverse(Eigen::Isometry) * (poses[k] * p));
        };
        double moved_a = 0, moved_b = 0;
        for (int sample = 1; sample <= 12; ++sample) {
          const auto at_s = m.forwardKinematics(lerp(q0, q1, t + delta * sample / 12));
          for (const Vec3& p : m.links()[a].points)
            moved_a = std::max(moved_a, (inFrame(at_s, a, p) - inFrame(at_t, a, p)).norm());
          for (const Vec3& p : m.links()[b].points)
            moved_b = std::max(moved_b, (inFrame(at_s, b, p) - inFrame(at_t, b, p)).norm());
        }
        for (BoundForm form : {BoundForm::Chord, BoundForm::Trajectory}) {
          const double pair = bound.pairBound(a, b, delta, form);
          ASSERT_LE(moved_a + moved_b, pair * (1 + 1e-12) + 1e-12)
              << m.links()[a].name << " and " << m.links()[b].name << ", segment " << i;
          const double both = bound.bound(a, delta, form) + bound.bound(b, delta, form);
          ASSERT_LE(pair, both + 1e-15);
          tighter += shared > 0 && pair < 0.999 * both;
          const double step = bound.largestStep(a, b, 0.3 * pair, form, delta);
          ASSERT_LE(bound.pairBound(a, b, step, form), 0.3 * pair);
          // prepareLinks(a, b) skips the shared joints' η: the pair's values are the same,
          // and neither link alone gives a bound that would leave those joints out.
          pair_only.prepareLinks(q0.data(), q1.data(), t, a, b);
          ASSERT_EQ(pair_only.pairBound(a, b, delta, form), pair);
          ASSERT_EQ(pair_only.largestStep(a, b, 0.3 * pair, form, delta), step);
          if (shared > 0) {
            ASSERT_EQ(pair_only.bound(a, delta, form), std::numeric_limits<double>::infinity());
            ASSERT_EQ(pair_only.largestStep(b, 0.3 * pair, form, delta), 0.0);
          }
        }
      }
  }
  EXPECT_GT(with_shared, segments);  // most pairs of a serial arm share the first joints
  EXPECT_GT(tighter, with_shared / 2);  // and leaving those out makes the bound tighter
}

RobotModel puma9(const std::string& path) {
  std::ifstream in(path);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  xml.insert(xml.find('>', xml.find("<robot")) + 1,
             "<link name=\"world\"/><joint name=\"base\" type=\"planar\"><parent link=\"world\"/><child link=\"link1\"/>"
             "<axis xyz=\"0 0 1\"/></joint>");
  return loadUrdfString(xml, path);
}

}  // namespace

TEST(JointBound, ValidOnChainWithEveryJointType) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  checkBounds(robot, 300, 1.0, 1);   // large motions (angles up to ~π per joint, several joints)
  checkBounds(robot, 200, 0.05, 2);  // small ones
  checkBounds(robot, 50, 3.0, 3);    // beyond a half turn per joint
}

TEST(JointBound, ValidOnRealArms) {
  for (const char* name : {"irb2400/urdf/irb2400_12_155.urdf", "puma560/puma560_description/urdf/puma560_robot_expanded.urdf",
                           "ur5/urdf/ur5_robot.urdf"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(name);
    const RobotDisp robot(loadUrdf(path));
    checkBounds(robot, 40, 1.0, 4, 25);
    checkBounds(robot, 40, 0.1, 5, 25);
    if (std::string(name).find("puma") != std::string::npos) {
      const RobotDisp with_base(puma9(path));
      checkBounds(with_base, 40, 1.0, 6, 25);
    }
  }
}

// Runs check(robot, is_real) on the chain with every joint type, then on the UR5 when its
// files are present; false when they are not (the caller skips with a message).
template <class Check>
bool onChainAndUr5(const Check& check) {
  check(RobotDisp(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf")), false);
  const std::string path = cdist::testing::findRealMesh(kUr5);
  if (path.empty()) return false;
  check(RobotDisp(loadUrdf(path)), true);
  return true;
}

// largestStep is feasible and within 0.1 % of maximal; pairBound leaves out the shared joints
// and still holds (checkStepInversion, checkPairBounds).
TEST(JointBound, StepInversionAndPairBoundsHold) {
  const bool ur5 = onChainAndUr5([](const RobotDisp& robot, bool real) {
    if (real) {
      checkStepInversion(robot, 60, 1.0, 13);
      checkPairBounds(robot, 15, 1.0, 23);
      return;
    }
    checkStepInversion(robot, 100, 1.0, 11);
    checkStepInversion(robot, 100, 3.0, 12);
    checkPairBounds(robot, 60, 1.0, 21);
    checkPairBounds(robot, 30, 3.0, 22);
  });
  if (!ur5) GTEST_SKIP() << cdist::testing::missingMeshMessage(kUr5);
}

TEST(JointBound, SingleRevoluteJointIsTight) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  const RobotModel& m = robot.model();
  const auto [q0, q1] = shoulderSweep(m, 2.0);  // by 2 rad < π
  JointSegmentBound bound(robot);
  bound.prepare(q0.data(), q1.data(), 0.0);
  const int upper = m.linkIndex("upper");
  const auto moved = sampledDisplacement(m, q0, q1, 0.0, 1.0, 1);
  EXPECT_NEAR(bound.chord(upper, 1.0), moved[upper], 1e-12);
  EXPECT_NEAR(bound.trajectory(upper, 1.0), 2.0 * bound.terms(upper).back().eta, 1e-12);
  // largestStep inverts the bound.
  const double budget = 0.5 * bound.chord(upper, 1.0);
  const double step = bound.largestStep(upper, budget, BoundForm::Chord, 1.0);
  EXPECT_NEAR(bound.chord(upper, step), budget, 1e-9);
  EXPECT_LT(step, 1.0);
  EXPECT_EQ(bound.largestStep(upper, 1e9, BoundForm::Chord, 1.0), 1.0);
}

TEST(JointBound, ChordIsNeverBelowTheExactChordAndWithin1e13OfIt) {
  // The chord form evaluates 2 sin(Δr/2) from a series cut so that it bounds it from above
  // (joint_bound.cpp): compared here, in long double, at angles from 1e-300 rad to 60 rad —
  // the chord of the angle Δr as the bound rounds it, times η, less that product's rounding.
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  const RobotModel& m = robot.model();
  const auto [q0, q1] = shoulderSweep(m, 60.0);
  JointSegmentBound bound(robot);
  bound.prepare(q0.data(), q1.data(), 0.0);
  const int upper = m.linkIndex("upper");
  const JointSegmentBound::Term& term = bound.terms(upper).back();
  ASSERT_EQ(term.rotation_rate, 60.0);
  ASSERT_GT(term.eta, 0.0);
  const long double pi = 3.141592653589793238462643383279502884L;
  int checked = 0;
  for (double delta = 1e-302; delta <= 1.0; delta *= 1.0137) {
    for (double d : {delta, std::nextafter(delta, 1.0), 0.5 * 3.14159265358979323846 / 60 * (1 + delta)}) {
      const long double angle = std::min<long double>(d * term.rotation_rate, pi);
      const long double exact = 2 * std::sin(angle / 2) * term.eta * (1 - std::numeric_limits<double>::epsilon() / 2);
      const double chord = bound.chord(upper, d);
      ASSERT_GE(static_cast<long double>(chord), exact) << "Δ = " << d;
      ASSERT_LE(static_cast<long double>(chord), exact * (1 + 1e-13L)) << "Δ = " << d;
      ASSERT_LE(chord, bound.trajectory(upper, d)) << "Δ = " << d;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(JointBound, SaturatedChordGivesTheWholeStep) {
  // A continuous joint turns 50 rad: the chord bound saturates at Δ = π/50 and stays there, so
  // a budget at or above it allows the whole segment. Newton's method stopped at the
  // saturation point (its derivative is 0 there), and a loop near an obstacle crept along by
  // π/50 per turn.
  const RobotDisp robot(loadUrdfString(R"(<robot name="spinner">
    <link name="base"/>
    <link name="arm"><collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></collision></link>
    <joint name="spin" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
  </robot>)", "/nonexistent/spinner.urdf"));
  const std::vector<double> q0 = {0.0}, q1 = {50.0};
  JointSegmentBound bound(robot);
  bound.prepare(q0.data(), q1.data(), 0.0);
  const int arm = robot.model().linkIndex("arm");
  const double saturated = bound.chord(arm, 1.0);
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(bound.chord(arm, pi / 50), saturated, 1e-12);
  for (double budget : {saturated, 1.5 * saturated}) {
    EXPECT_EQ(bound.largestStep(arm, budget, BoundForm::Chord, 1.0), 1.0) << budget;
    EXPECT_EQ(bound.largestStep(arm, -1, budget, BoundForm::Chord, 0.7), 0.7) << budget;
  }
  // Below the saturated value the step ends before it.
  const double step = bound.largestStep(arm, 0.9 * saturated, BoundForm::Chord, 1.0);
  EXPECT_LT(step, pi / 50);
  EXPECT_LE(bound.chord(arm, step), 0.9 * saturated);
}

TEST(JointBound, FloatingQuaternionThroughZeroStaysConservative) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  std::vector<double> q0(13, 0.0), q1(13, 0.0);
  q0[6] = 1, q1[6] = -1;  // the interpolated quaternion passes through zero at τ = 1/2
  JointSegmentBound bound(robot);
  bound.prepare(q0.data(), q1.data(), 0.0);
  const int k = robot.model().linkIndex("float_link");
  EXPECT_NEAR(bound.chord(k, 1.0), 2 * bound.terms(k).back().eta, 1e-12);  // the most a rotation can move it
  EXPECT_TRUE(std::isfinite(bound.trajectory(k, 1.0)));
  // Prepared at the zero itself: the rotation there is undefined, and prepare threw "the
  // point is not finite". The identity stands in; the η it takes do not depend on it.
  JointSegmentBound at_zero(robot);
  ASSERT_NO_THROW(at_zero.prepare(q0.data(), q1.data(), 0.5));
  EXPECT_NEAR(at_zero.terms(k).back().eta, bound.terms(k).back().eta, 1e-12);
  const int tool = robot.model().linkIndex("tool");
  EXPECT_TRUE(std::isfinite(at_zero.chord(tool, 0.5)));
}
