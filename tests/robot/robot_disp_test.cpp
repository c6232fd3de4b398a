// Articulated DISP is exact: for random joint pairs every method, culling order and bounding
// volume returns the brute-force maximum over every vertex of every link (placed by forward
// kinematics), and the reported link and vertex realise it; DISP is symmetric and zero for
// equal joint vectors; culling skips links on the real arms.
#include <cdist/error.hpp>
#include <cdist/robot/robot_disp.hpp>
#include <cdist/robot/robot_model.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "robot_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot;

namespace {

// max over links and their points of ‖T_k(q1) p − T_k(q0) p‖, straight from the definition.
double referenceDisp(const RobotModel& m, const std::vector<double>& q0, const std::vector<double>& q1) {
  const auto a = m.forwardKinematics(q0), b = m.forwardKinematics(q1);
  double best = 0;
  for (std::size_t k = 0; k < m.links().size(); ++k)
    for (const auto& p : m.links()[k].points) best = std::max(best, (b[k] * p - a[k] * p).norm());
  return best;
}

void checkExact(const RobotDisp& robot, int pairs, double scale, std::uint64_t seed, double* culled_fraction = nullptr) {
  std::mt19937_64 rng(seed);
  const RobotModel& m = robot.model();
  auto ws = robot.makeWorkspace();
  long evaluated = 0, possible = 0;
  for (int i = 0; i < pairs; ++i) {
    const auto q0 = test_util::randomJoints(m, rng, scale);
    auto q1 = test_util::randomJoints(m, rng, scale);
    if (i % 7 == 0) {  // small motions as well (the planner's neighbours)
      q1 = q0;
      q1[i % q1.size()] += 1e-3;
    }
    const double ref = referenceDisp(m, q0, q1);
    const double tol = 1e-12 * std::max(1.0, ref);
    for (auto method : {RobotDispMethod::Brute, RobotDispMethod::Hull, RobotDispMethod::Cull, RobotDispMethod::Auto})
      for (auto order : {CullOrder::ByBound, CullOrder::FarFirst, CullOrder::BaseFirst})
        for (auto bound : {CullBound::SphereBox, CullBound::Box, CullBound::Sphere}) {
          const auto r = robot.disp(q0.data(), q1.data(), ws, method, {order, bound});
          ASSERT_NEAR(r.disp, ref, tol) << toString(method) << " " << toString(order) << " " << toString(bound) << " pair " << i;
          ASSERT_GE(r.link, 0);
          const Vec3 p = m.links()[r.link].points[r.vertex];
          ASSERT_NEAR((ws.poses1[r.link] * p - ws.poses0[r.link] * p).norm(), ref, tol) << "realising vertex";
          if (method == RobotDispMethod::Cull && order == CullOrder::ByBound && bound == CullBound::SphereBox)
            evaluated += r.links_evaluated, possible += long(robot.hullVertices() ? m.links().size() : 0);
        }
    EXPECT_NEAR(robot.disp(q1, q0).disp, ref, 1e-12 * std::max(1.0, ref)) << "symmetry";
    EXPECT_EQ(robot.disp(q0, q0).disp, 0.0);
  }
  if (culled_fraction) {
    int with_geometry = 0;
    for (std::size_t k = 0; k < m.links().size(); ++k) with_geometry += robot.hasGeometry(int(k));
    *culled_fraction = 1.0 - double(evaluated) / (double(pairs) * with_geometry);
  }
}

}  // namespace

TEST(RobotDisp, ExactOnChainWithEveryJointType) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  checkExact(robot, 300, 1.0, 1);
  checkExact(robot, 100, 1e-4, 2);
}

TEST(RobotDisp, ExactOnRealArms) {
  for (const char* name : {"irb2400/urdf/irb2400.urdf", "irb2400/urdf/irb2400_12_155.urdf",
                           "puma560/puma560_description/urdf/puma560_robot_expanded.urdf", "ur5/urdf/ur5_robot.urdf"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(name);
    const RobotDisp robot(loadUrdf(path));
    double culled = 0;
    checkExact(robot, 200, 1.0, 3, &culled);
    EXPECT_GT(culled, 0.3) << name << ": culling should skip a good part of the links";
  }
}

// Ties name the first tied link in the model's order with every method, cull order and
// bound (base-first culling used to name the later one); when nothing moves, the first link
// with geometry. Two identical boxes on one link chain: l1 and, fixed to it, l2.
TEST(RobotDisp, TiesNameTheFirstLinkWithEveryMethod) {
  const RobotDisp robot(loadUrdfString(R"(<robot name="tie"><link name="base"/>
    <link name="l1"><collision><origin xyz="0.3 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="l2"><collision><origin xyz="0.3 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
    <joint name="fix" type="fixed"><parent link="l1"/><child link="l2"/></joint></robot>)",
                                       "tie.urdf"));
  const int l1 = robot.model().linkIndex("l1");
  auto ws = robot.makeWorkspace();
  for (double turn : {1.0, 0.0})
    for (auto method : {RobotDispMethod::Brute, RobotDispMethod::Hull, RobotDispMethod::Cull, RobotDispMethod::Auto})
      for (auto order : {CullOrder::ByBound, CullOrder::FarFirst, CullOrder::BaseFirst})
        for (auto bound : {CullBound::SphereBox, CullBound::Box, CullBound::Sphere}) {
          const double q0 = 0.0, q1 = turn;
          const auto r = robot.disp(&q0, &q1, ws, method, {order, bound});
          EXPECT_EQ(r.link, l1) << "turn " << turn << " " << toString(method) << " " << toString(order) << " "
                                << toString(bound);
        }
}

TEST(RobotDisp, RejectsBadJointVectors) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  EXPECT_THROW(robot.disp(std::vector<double>(12, 0.0), std::vector<double>(13, 0.0)), Error);
}

// A floating joint's quaternion of any finite non-zero length is normalised: four
// components of 1.7e308 gave the identity (DISP 0) and subnormal ones a non-rigid pose.
TEST(RobotDisp, FloatingQuaternionsOfExtremeLength) {
  const RobotDisp robot(loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"));
  std::vector<double> q0(13, 0.0), q1(13, 0.0), scaled(13, 0.0);
  q0[6] = 1;  // the identity at q0 (the floating joint: x y z at 3-5, qw qx qy qz at 6-9)
  for (double s : {1.7e308, 1e-320, 4.9406564584124654e-324}) {
    for (int c = 0; c < 4; ++c) q1[6 + c] = 1, scaled[6 + c] = s;  // 120° about (1, 1, 1)
    const auto want = robot.model().forwardKinematics(q1), got = robot.model().forwardKinematics(scaled);
    for (std::size_t k = 0; k < want.size(); ++k)
      EXPECT_NEAR((want[k].matrix() - got[k].matrix()).norm(), 0.0, 1e-14) << s << " link " << k;
    EXPECT_NEAR(robot.disp(q0, scaled).disp, robot.disp(q0, q1).disp, 1e-14) << s;
  }
}

TEST(RobotDisp, BadJointIndicesAndLimitsAreErrors) {
  const auto model = loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  const std::vector<double> q(13, 0.0);
  EXPECT_THROW(model.jointMotion(-1, q.data()), Error);  // read outside the joints before
  EXPECT_THROW(model.jointMotion(int(model.joints().size()), q.data()), Error);
  EXPECT_NO_THROW(model.jointMotion(0, q.data()));
  // NaN limits let every value pass the limit check; crossed ones refused every value.
  for (const auto& [lower, upper, fragment] :
       {std::tuple{std::nan(""), 1.0, "has a NaN limit"}, std::tuple{0.0, std::nan(""), "has a NaN limit"},
        std::tuple{1.0, -1.0, "has its lower limit 1 above its upper limit -1"}}) {
    auto joints = model.joints();
    for (auto& j : joints)
      if (j.name == "shoulder") j.lower = lower, j.upper = upper;
    try {
      RobotModel bad(model.links(), joints);
      ADD_FAILURE() << "accepted limits " << lower << " " << upper;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("joint 'shoulder' ") + fragment), std::string::npos) << e.what();
    }
  }
}

TEST(RobotDisp, NegativeShapeSizesAreRefused) {
  Link link;
  link.name = "l";
  EXPECT_THROW(addCollisionShape(link, {ShapeType::Sphere, Pose::Identity(), Vec3(-1, 0, 0), {}}), Error);
  EXPECT_THROW(addCollisionShape(link, {ShapeType::Box, Pose::Identity(), Vec3(1, -1, 1), {}}), Error);
  EXPECT_NO_THROW(addCollisionShape(link, {ShapeType::Box, Pose::Identity(), Vec3(1, 0, 1), {}}));  // a rectangle
  EXPECT_EQ(link.shapes.size(), 1u);
}

// Links without collision geometry are ignored; a robot with none left is refused (it used to
// answer DISP 0 for every motion).
TEST(RobotDisp, NoGeometryAtAllIsAnError) {
  const auto model = loadUrdfString("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='continuous'>"
                                    "<parent link='a'/><child link='b'/></joint></robot>",
                                    "/nonexistent/r.urdf");
  try {
    const RobotDisp robot(model);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidModel);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/r.urdf: no link has collision geometry"), std::string::npos)
        << e.what();
  }
}
