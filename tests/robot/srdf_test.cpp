// Reading SRDF self-collision entries (cdist/robot/srdf.hpp) and applying them to the
// self-collision pairs of the CCD layer is tested in tests/robot_ccd; here: the reader's
// values and errors (file, line, the link or attribute involved).
#include <cdist/error.hpp>
#include <cdist/robot/srdf.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "robot_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot;

namespace {

RobotModel allJoints() { return loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf"); }

void expectError(const std::string& xml, ErrorCode code, const std::string& message) {
  try {
    parseSrdf(xml, "robot.srdf", allJoints());
    ADD_FAILURE() << "no error for: " << xml;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << "expected '" << message << "' in: " << e.what();
  }
}

TEST(Srdf, ReadsTheThreeKindsOfEntriesAndIgnoresTheRest) {
  const SrdfCollisions s = parseSrdf(R"(<?xml version="1.0"?>
<robot name="all_joints">
  <group name="arm"><chain base_link="base" tip_link="tool"/></group>
  <disable_collisions link1="base" link2="upper" reason="Adjacent"/>
  <disable_collisions link1="wrist" link2="slider" reason="Never"/>
  <disable_default_collisions link="follower"/>
  <enable_collisions link1="follower" link2="tool"/>
  <end_effector name="hand" parent_link="tool" group="arm"/>
</robot>)",
                                     "robot.srdf", allJoints());
  ASSERT_EQ(s.disabled.size(), 2u);
  EXPECT_EQ(s.disabled[1], std::make_pair(std::string("wrist"), std::string("slider")));
  ASSERT_EQ(s.disabled_default.size(), 1u);
  EXPECT_EQ(s.disabled_default[0], "follower");
  ASSERT_EQ(s.enabled.size(), 1u);
  EXPECT_EQ(s.enabled[0].second, "tool");
}

TEST(Srdf, ErrorsNameTheFileTheLineAndTheProblem) {
  expectError("<robot><disable_collisions link1=\"base\"", ErrorCode::UnreadableFile, "robot.srdf:1: not a valid XML");
  expectError("<srdf/>", ErrorCode::UnreadableFile, "robot.srdf: no <robot> element");
  // Text with no element at all: TinyXML knows no line, and the message gives none (not ":0:").
  expectError("junk", ErrorCode::UnreadableFile, "robot.srdf: not a valid XML document");
  expectError("<robot>\n  <disable_collisions link1=\"base\"/>\n</robot>", ErrorCode::InvalidModel,
              "robot.srdf:2: <disable_collisions> has no link2 attribute");
  expectError("<robot>\n\n  <enable_collisions link1=\"base\" link2=\"elbow\"/>\n</robot>", ErrorCode::InvalidModel,
              "robot.srdf:3: <enable_collisions> names link 'elbow', which");
  expectError("<robot><disable_default_collisions/></robot>", ErrorCode::InvalidModel,
              "<disable_default_collisions> has no link attribute");
  expectError("<robot>\n<disable_collisions link1=\"base\" link2=\"base\"/></robot>", ErrorCode::InvalidModel,
              "robot.srdf:2: <disable_collisions> names link 'base' twice");
  // Nested 50,000 deep, TinyXML's recursive parser would overflow the stack.
  std::string deep = "<robot>\n";
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  expectError(deep + "</robot>", ErrorCode::UnreadableFile, "robot.srdf:2: elements nest deeper than 256 levels");
  try {
    loadSrdf("/nonexistent/robot.srdf", allJoints());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.srdf"), std::string::npos) << e.what();
  }
}

TEST(Srdf, ReadsTheUr5Srdf) {
  const std::string urdf = cdist::testing::findRealMesh("ur5/urdf/ur5_robot.urdf");
  const std::string srdf = cdist::testing::findRealMesh("ur5/srdf/ur5.srdf");
  if (urdf.empty() || srdf.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage("ur5/srdf/ur5.srdf");
  const SrdfCollisions s = loadSrdf(srdf, loadUrdf(urdf));
  EXPECT_EQ(s.disabled.size(), 10u);
  EXPECT_TRUE(s.disabled_default.empty());
}

}  // namespace
