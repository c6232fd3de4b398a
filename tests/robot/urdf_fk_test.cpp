// URDF reading and forward kinematics: the joint vector follows the file order (not urdfdom's
// sorted maps); link poses equal hand-computed products of joint origins and motions for
// every joint type (revolute, prismatic, continuous, fixed, mimic, planar, floating);
// primitives become the stated point sets; the real models assemble into the bounding
// boxes their SOURCE.md reports.
#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "robot_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot;
using cdist::robot::test_util::TempDir;

namespace {

const char* kChain = R"(<robot name="chain">
  <link name="base"/>
  <joint name="zeta" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l1"><collision><geometry><box size="2 4 6"/></geometry></collision></link>
  <joint name="alpha" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="2 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l2"/>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.5"/></joint>
  <link name="l3"/>
  <joint name="copy" type="continuous"><parent link="l1"/><child link="l4"/><origin xyz="0 1 0"/><axis xyz="0 1 0"/>
    <mimic joint="zeta" multiplier="2" offset="0.1"/></joint>
  <link name="l4"/>
</robot>)";

void expectPose(const Pose& actual, const Mat3& R, const Vec3& t, const std::string& what) {
  EXPECT_LT((actual.linear() - R).norm(), 1e-12) << what;
  EXPECT_LT((actual.translation() - t).norm(), 1e-12) << what << ": " << actual.translation().transpose();
}

Mat3 rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

}  // namespace

TEST(UrdfFk, JointOrderIsFileOrder) {
  const RobotModel m = loadUrdfString(kChain, "/nonexistent/chain.urdf");
  ASSERT_EQ(m.jointVectorSize(), 2u);
  ASSERT_EQ(m.actuatedJoints().size(), 2u);
  EXPECT_EQ(m.joints()[m.actuatedJoints()[0]].name, "zeta");
  EXPECT_EQ(m.joints()[m.actuatedJoints()[1]].name, "alpha");
  EXPECT_EQ(m.links()[0].name, "base");
}

TEST(UrdfFk, HandComputedChain) {
  const RobotModel m = loadUrdfString(kChain, "/nonexistent/chain.urdf");
  for (double theta : {0.0, 0.7, -2.5}) {
    for (double s : {0.0, 0.3, -1.2}) {
      const auto poses = m.forwardKinematics({theta, s});
      const double c = std::cos(theta), sn = std::sin(theta);
      const std::string at = "theta " + std::to_string(theta) + " s " + std::to_string(s);
      expectPose(poses[m.linkIndex("l1")], rz(theta), Vec3(0, 0, 1), "l1 " + at);
      // l2 = Tz(1) Rz(θ) · T(1,0,0) Rz(π/2) · Tx(s): the axis (2,0,0) is normalised.
      expectPose(poses[m.linkIndex("l2")], rz(theta + M_PI / 2), Vec3(c - s * sn, sn + s * c, 1), "l2 " + at);
      expectPose(poses[m.linkIndex("l3")], rz(theta + M_PI / 2), Vec3(c - s * sn, sn + s * c, 1.5), "l3 " + at);
      // The mimic: value 2θ + 0.1 about y, at (0,1,0) in l1.
      expectPose(poses[m.linkIndex("l4")], rz(theta) * ry(2 * theta + 0.1), Vec3(-sn, c, 1), "l4 " + at);
    }
  }
}

TEST(UrdfFk, PlanarAndFloatingJoints) {
  const RobotModel m = loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  ASSERT_EQ(m.jointVectorSize(), 13u);
  EXPECT_EQ(m.degreesOfFreedom(), 12u);
  std::vector<std::string> order;
  for (int j : m.actuatedJoints()) order.push_back(m.joints()[j].name);
  EXPECT_EQ(order, (std::vector<std::string>{"planar_base", "free", "shoulder", "slide", "spin"}));
  std::vector<double> q(13, 0.0);
  q[0] = 0.3, q[1] = -0.4, q[2] = 1.1;                                 // planar x, y, yaw
  q[3] = 1, q[4] = 2, q[5] = 3, q[6] = 2, q[7] = 0, q[8] = 0, q[9] = 2;  // floating: Rz(π/2), quaternion not unit
  const auto poses = m.forwardKinematics(q);
  expectPose(poses[m.linkIndex("base")], rz(1.1), Vec3(0.3, -0.4, 0), "planar");
  // float_link = base · Tz(0.2) · (T(1,2,3) Rz(π/2)).
  expectPose(poses[m.linkIndex("float_link")], rz(1.1 + M_PI / 2), Vec3(0.3, -0.4, 0) + rz(1.1) * Vec3(1, 2, 3.2),
             "floating");
  // The mimic follows the revolute: value −1.5 q + 0.2 about x at (0.5, 0, 0) of upper.
  const double qs = 0.8;
  q[10] = qs;
  const auto p2 = m.forwardKinematics(q);
  const Pose expected_follower = p2[m.linkIndex("upper")] * Eigen::Translation3d(0.5, 0, 0) *
                                 Eigen::AngleAxisd(-1.5 * qs + 0.2, Vec3::UnitX());
  expectPose(p2[m.linkIndex("follower")], expected_follower.linear(), expected_follower.translation(), "mimic");
  const Pose expected_upper = p2[m.linkIndex("float_link")] * Eigen::Translation3d(0, 0, 0.3) *
                              Eigen::AngleAxisd(0.1, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
                              Eigen::AngleAxisd(0.3, Vec3::UnitX()) * Eigen::AngleAxisd(qs, Vec3(0, 1, 1).normalized());
  expectPose(p2[m.linkIndex("upper")], expected_upper.linear(), expected_upper.translation(), "rpy origin + axis");
}

TEST(UrdfFk, PrimitivesAsPointSets) {
  const RobotModel m = loadUrdfString(kChain, "/nonexistent/chain.urdf");
  const auto& box = m.links()[m.linkIndex("l1")].points;
  ASSERT_EQ(box.size(), 8u);
  for (const auto& p : box) EXPECT_EQ(p.cwiseAbs(), Vec3(1, 2, 3));
  const RobotModel all = loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  // Cylinder of radius 0.05, length 1, turned onto the x axis and moved by 0.5: every point
  // is outside the cylinder's lateral surface or on a cap, and the excess is ≤ 1/cos(π/32).
  const auto& cyl = all.links()[all.linkIndex("upper")].points;
  ASSERT_EQ(cyl.size(), 64u);
  for (const auto& p : cyl) {
    const double r = std::hypot(p.y(), p.z());
    EXPECT_GE(r, 0.05 - 1e-12);
    EXPECT_LE(r, 0.05 / std::cos(M_PI / 32) + 1e-12);
    EXPECT_NEAR(std::abs(p.x() - 0.5), 0.5, 1e-12);
  }
  // Sphere: all points at the same radius ≥ 0.1, within 2 %, centred at (0.1, 0, 0).
  const auto& sph = all.links()[all.linkIndex("float_link")].points;
  ASSERT_EQ(sph.size(), 162u);
  for (const auto& p : sph) {
    EXPECT_GE((p - Vec3(0.1, 0, 0)).norm(), 0.1);
    EXPECT_LE((p - Vec3(0.1, 0, 0)).norm(), 0.102);
  }
  EXPECT_TRUE(all.links()[all.linkIndex("world")].points.empty());
}

TEST(UrdfFk, MeshPathsPackagesAndScale) {
  TempDir dir;
  dir.write("mypkg/meshes/tetra.obj", test_util::kTetraObj);
  dir.write("other/stuff/tetra.obj", test_util::kTetraObj);
  dir.write("envroot/envpkg/m/tetra.obj", test_util::kTetraObj);
  const std::string urdf = dir.write("mypkg/urdf/r.urdf", R"(<robot name="r">
    <link name="a"><collision><geometry><mesh filename="package://mypkg/meshes/tetra.obj" scale="2 3 4"/></geometry></collision>
                   <collision><geometry><mesh filename="../meshes/tetra.obj"/></geometry></collision></link>
    <link name="b"><collision><geometry><mesh filename="package://other/stuff/tetra.obj"/></geometry></collision></link>
    <link name="c"><collision><geometry><mesh filename="package://envpkg/m/tetra.obj"/></geometry></collision></link>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="k" type="fixed"><parent link="a"/><child link="c"/></joint>
  </robot>)");
  UrdfOptions options;
  options.use_environment = false;
  // Without the package "envpkg": not found, and the message lists the candidates. ("other"
  // is found as a sibling of the folder above the URDF's folder.)
  try {
    loadUrdf(urdf, options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("package://envpkg/m/tetra.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link 'c'"), std::string::npos) << e.what();
  }
  options.packages["envpkg"] = (dir.path / "envroot" / "envpkg").string();
  const RobotModel m = loadUrdf(urdf, options);
  const auto& a = m.links()[m.linkIndex("a")].points;
  ASSERT_EQ(a.size(), 8u);  // two tetrahedra, scaled and plain
  Vec3 hi = Vec3::Zero();
  for (std::size_t i = 0; i < 4; ++i) hi = hi.cwiseMax(a[i]);
  EXPECT_EQ(hi, Vec3(2, 3, 4));
  EXPECT_EQ(m.links()[m.linkIndex("a")].triangles, 8u);
  // The environment variable: folders holding packages.
  options.packages.erase("envpkg");
  options.use_environment = true;
  ::setenv("CDIST_PACKAGE_PATH", (std::string("/nonexistent:") + (dir.path / "envroot").string()).c_str(), 1);
  EXPECT_NO_THROW(loadUrdf(urdf, options));
  ::setenv("CDIST_PACKAGE_PATH", (dir.path / "envroot" / "envpkg").string().c_str(), 1);  // being the package
  EXPECT_NO_THROW(loadUrdf(urdf, options));
  // … also written with a trailing slash or dot (the slash used to hide the package's name).
  for (const char* tail : {"/", "//", "/."}) {
    ::setenv("CDIST_PACKAGE_PATH", ((dir.path / "envroot" / "envpkg").string() + tail).c_str(), 1);
    EXPECT_NO_THROW(loadUrdf(urdf, options)) << tail;
  }
  ::unsetenv("CDIST_PACKAGE_PATH");
  EXPECT_THROW(loadUrdf(urdf, options), Error);
}

// Link meshes are read like cdist::loadMesh reads models: PLY and OFF in double precision
// (assimp, which they went through before, rounds to float: 1000.00003 became 1000, and a
// link touching an obstacle at 1e-5 was proved free), and a truncated PLY is refused.
TEST(UrdfFk, LinkMeshesAreReadInDoublePrecision) {
  TempDir dir;
  const char* head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                     "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  dir.write("m/tri.ply", std::string(head) + "1000.00003 0 0\n1000.00003 1 0\n1000.00003 0 1\n3 0 1 2\n");
  dir.write("m/cut.ply", std::string(head) + "1000.00003 0 0\n1000.00003 1 0\n");
  const std::string urdf = dir.write("r.urdf", R"(<robot name="r">
    <link name="a"><collision><geometry><mesh filename="m/tri.ply" scale="1 2 3"/></geometry></collision></link>
  </robot>)");
  const RobotModel m = loadUrdf(urdf);
  const auto& a = m.links()[m.linkIndex("a")];
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_EQ(a.points[0].x(), 1000.00003);
  EXPECT_EQ(a.points[2], Vec3(1000.00003, 0, 3));
  EXPECT_EQ(a.triangles, 1u);
  const std::string cut = dir.write("cut.urdf", R"(<robot name="r">
    <link name="a"><collision><geometry><mesh filename="m/cut.ply"/></geometry></collision></link>
  </robot>)");
  try {
    loadUrdf(cut);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::UnreadableFile);
    EXPECT_NE(std::string(e.what()).find("cut.ply"), std::string::npos) << e.what();
  }
}

namespace {
struct RealModel {
  const char* urdf;
  std::size_t dof;
  Vec3 lo, hi;  // bounding box of the collision meshes at q = 0, from SOURCE.md
};
}  // namespace

// forwardKinematics(q, poses, a, b) places exactly the links on the root paths of a and b,
// as the full version does, and leaves every other pose as it was: on a tree (two branches
// below "upper"), for every pair of links and one of them alone.
TEST(UrdfFk, PartialForwardKinematicsPlacesTheTwoRootPathsOnly) {
  const RobotModel m = loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  const int n = int(m.links().size());
  std::mt19937_64 rng(3);
  const std::vector<double> q = test_util::randomJoints(m, rng);
  const std::vector<Pose> full = m.forwardKinematics(q);
  auto on_root_path = [&](int k, int link) {
    for (int at = link; at >= 0; at = m.links()[at].parent_joint < 0 ? -1 : m.joints()[m.links()[at].parent_joint].parent_link)
      if (at == k) return true;
    return false;
  };
  Pose sentinel = Pose::Identity();
  sentinel.translation() = Vec3(7, 7, 7);
  int placed_somewhere = 0, left_somewhere = 0;
  for (int a = -1; a < n; ++a)
    for (int b = -1; b < n; ++b) {
      std::vector<Pose> poses(n, sentinel);
      m.forwardKinematics(q.data(), poses.data(), a, b);
      for (int k = 0; k < n; ++k) {
        const std::string what = "links " + std::to_string(a) + ", " + std::to_string(b) + ": link " + m.links()[k].name;
        if (k == 0 || on_root_path(k, a) || on_root_path(k, b)) {
          EXPECT_EQ(poses[k].matrix(), full[k].matrix()) << what;
          placed_somewhere += k > 0;
        } else {
          EXPECT_EQ(poses[k].matrix(), sentinel.matrix()) << what;
          ++left_somewhere;
        }
      }
    }
  EXPECT_GT(placed_somewhere, 0);
  EXPECT_GT(left_somewhere, 0);
}

TEST(UrdfFk, RealModelsAssembleAsDocumented) {
  const RealModel models[] = {
      {"irb2400/urdf/irb2400.urdf", 6, {-0.474, -0.389, 0}, {0.940, 0.444, 1.565}},
      {"irb2400/urdf/irb2400_12_155.urdf", 6, {-0.474, -0.389, 0}, {0.940, 0.444, 1.565}},
      // SOURCE.md's box is of the meshes; the flange cylinder (0.01016 long) adds to the top.
      {"puma560/puma560_description/urdf/puma560_robot_expanded.urdf", 6, {-0.229, -0.269, 0}, {0.518, 0.203, 1.109 + 0.01016}},
      {"ur5/urdf/ur5_robot.urdf", 6, {-0.074, -0.110, -0.048}, {0.856, 0.204, 0.158}},
  };
  for (const auto& rm : models) {
    const std::string path = cdist::testing::findRealMesh(rm.urdf);
    if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(rm.urdf);
    UrdfOptions options;
    options.use_environment = false;
    const RobotModel m = loadUrdf(path, options);
    EXPECT_EQ(m.jointVectorSize(), rm.dof) << rm.urdf;
    const auto poses = m.forwardKinematics(std::vector<double>(m.jointVectorSize(), 0.0));
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (std::size_t k = 0; k < m.links().size(); ++k)
      for (const auto& p : m.links()[k].points) lo = lo.cwiseMin(poses[k] * p), hi = hi.cwiseMax(poses[k] * p);
    EXPECT_LT((lo - rm.lo).cwiseAbs().maxCoeff(), 1.5e-3) << rm.urdf << " lo " << lo.transpose();
    EXPECT_LT((hi - rm.hi).cwiseAbs().maxCoeff(), 1.5e-3) << rm.urdf << " hi " << hi.transpose();
  }
}

TEST(UrdfFk, IrbJointNamesInFileOrder) {
  const std::string path = cdist::testing::findRealMesh("irb2400/urdf/irb2400_12_155.urdf");
  if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage("irb2400_12_155.urdf");
  const RobotModel m = loadUrdf(path);
  std::vector<std::string> names;
  for (int j : m.actuatedJoints()) names.push_back(m.joints()[j].name);
  EXPECT_EQ(names, (std::vector<std::string>{"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"}));
  // The levers mimic joint_3.
  const auto& lever = m.joints()[m.links()[m.linkIndex("link_lever_b")].parent_joint];
  EXPECT_EQ(m.joints()[lever.mimic_of].name, "joint_3");
  EXPECT_EQ(lever.mimic_multiplier, -1.0);
}
