// Bad URDFs and bad joint vectors give one clear cdist::Error of the right kind, naming the
// file, the line (where there is one) and the joint or link involved.
#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "robot_test_util.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::robot;

namespace {

// Expects loading `xml` to throw `code` with every one of `parts` in the message.
void expectError(const std::string& xml, ErrorCode code, const std::vector<std::string>& parts) {
  try {
    UrdfOptions options;
    options.use_environment = false;
    loadUrdfString(xml, "/nonexistent/bad.urdf", options);
    ADD_FAILURE() << "no error for\n" << xml;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << p << "' not in: " << e.what();
  }
}

const std::string kHead = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n";
const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>\n";
}

}  // namespace

// urdfdom's own messages carry no line number: the line of the joint or link it names is
// added ("... for joint [j2]").
TEST(UrdfErrors, UrdfdomRejectionsNameTheLineOfTheirElement) {
  expectError(kHead + joint("j1", "fixed", "a", "b") +
                  joint("j2", "revolute", "b", "c", "<limit lower=\"x\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") +
                  "</robot>",
              ErrorCode::UnreadableFile, {"bad.urdf:6: urdfdom rejects the file", "joint [j2]"});
}

TEST(UrdfErrors, UnknownJointTypeNamesLine) {
  expectError(kHead + joint("j1", "fixed", "a", "b") + joint("j2", "ball", "b", "c") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf:6", "'j2'", "unknown type 'ball'"});
}

TEST(UrdfErrors, Cycle) {
  expectError(kHead + joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "b", "c") + joint("j3", "fixed", "c", "b") +
                  "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf", "'b'"});
  expectError(kHead + joint("j1", "fixed", "b", "c") + joint("j2", "fixed", "c", "b") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf", "cycle", "'b'", "'c'"});
}

TEST(UrdfErrors, Disconnected) {
  expectError(kHead + joint("j1", "fixed", "a", "b") + "</robot>", ErrorCode::InvalidModel,
              {"bad.urdf", "not connected", "'a'", "'c'"});
}

TEST(UrdfErrors, MissingLinkAndMimic) {
  expectError(kHead + joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "b", "nowhere") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf:6", "'nowhere'"});
  expectError(kHead + joint("j1", "revolute", "a", "b", kLimit) +
                  joint("j2", "revolute", "b", "c", kLimit + "<mimic joint=\"ghost\"/>") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf:6", "'j2'", "'ghost'"});
  expectError(kHead + joint("j1", "floating", "a", "b") + joint("j2", "revolute", "b", "c", kLimit + "<mimic joint=\"j1\"/>") +
                  "</robot>",
              ErrorCode::InvalidModel, {"'j2'", "'j1'", "floating"});
}

TEST(UrdfErrors, MissingMesh) {
  expectError("<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh filename=\"package://nopkg/m.stl\"/>"
              "</geometry></collision></link></robot>",
              ErrorCode::FileNotFound, {"bad.urdf", "package://nopkg/m.stl", "link 'a'", "--package"});
  expectError("<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh filename=\"meshes/m.stl\"/>"
              "</geometry></collision></link></robot>",
              ErrorCode::FileNotFound, {"meshes/m.stl", "/nonexistent/meshes/m.stl"});
  // A folder where the mesh should be: said so, not "not found".
  const std::string folder = std::filesystem::temp_directory_path().string();
  expectError("<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh filename=\"" + folder +
                  "\"/></geometry></collision></link></robot>",
              ErrorCode::FileNotFound, {folder, "is a directory, not a file"});
}

TEST(UrdfErrors, NotXmlNotUrdfAndUrdfdomRejections) {
  expectError("<robot name=\"r\"><link name=\"a\">", ErrorCode::UnreadableFile, {"bad.urdf", "XML"});
  expectError("junk", ErrorCode::UnreadableFile, {"/nonexistent/bad.urdf: not a valid XML document"});
  expectError("<model/>", ErrorCode::UnreadableFile, {"bad.urdf", "<robot>"});
  // A revolute joint needs <limit>: urdfdom's own reason is passed on.
  expectError(kHead + joint("j1", "revolute", "a", "b") + joint("j2", "fixed", "b", "c") + "</robot>",
              ErrorCode::UnreadableFile, {"bad.urdf", "urdfdom", "j1"});
  expectError(kHead + joint("j1", "revolute", "a", "b", kLimit + "<axis xyz=\"0 0 0\"/>") + joint("j2", "fixed", "b", "c") +
                  "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf", "'j1'", "axis"});
}

TEST(UrdfErrors, DeepNestingIsRejectedBeforeParsing) {
  std::string xml = "<robot name=\"r\">\n<link name=\"a\"/>\n";
  for (int i = 0; i < 50000; ++i) xml += "<a>";
  for (int i = 0; i < 50000; ++i) xml += "</a>";
  expectError(xml + "</robot>", ErrorCode::UnreadableFile, {"bad.urdf:3", "nest deeper than 256"});
  // A raw '>' inside an attribute value (allowed in XML) does not end the tag: `<x a="/>">`
  // is a start tag, not an empty element (it hid the nesting, and the parser overflowed).
  for (const char* tag : {"<x a=\"/>\">", "<x a='/>'>", "<x a=\"'\" b='\"/>'>"}) {
    std::string quoted = "<robot name=\"r\">\n<link name=\"a\"/>\n";
    for (int i = 0; i < 50000; ++i) quoted += tag;
    for (int i = 0; i < 50000; ++i) quoted += "</x>";
    expectError(quoted + "</robot>", ErrorCode::UnreadableFile, {"bad.urdf:3", "nest deeper than 256"});
  }
  // Comments, CDATA, declarations and empty elements do not count as levels.
  std::string fine = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot>\n<robot name=\"r\"><!-- <a><a> --><![CDATA[<b><b>]]>";
  for (int i = 0; i < 300; ++i) fine += "<link name=\"l" + std::to_string(i) + "\"/>";
  for (int i = 1; i < 300; ++i) fine += joint("j" + std::to_string(i), "fixed", "l" + std::to_string(i - 1), "l" + std::to_string(i));
  EXPECT_NO_THROW(loadUrdfString(fine + "</robot>", "/nonexistent/fine.urdf"));
}

TEST(UrdfErrors, MissingFile) {
  try {
    loadUrdf("/nonexistent/robot.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

TEST(UrdfErrors, WrongJointVector) {
  const RobotModel m = loadUrdfString(test_util::kAllJointsUrdf, "/nonexistent/all.urdf");
  try {
    m.forwardKinematics(std::vector<double>(6, 0.0));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("6 values"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("takes 13"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planar_base"), std::string::npos) << e.what();
  }
  std::vector<double> q(13, 0.0);
  EXPECT_THROW(m.forwardKinematics(q), Error);  // the floating joint's quaternion is zero
  q[6] = 1;
  EXPECT_NO_THROW(m.forwardKinematics(q));
  q[11] = std::nan("");
  EXPECT_THROW(m.forwardKinematics(q), Error);
}

// urdfdom logs and drops a <collision> it cannot read, and still returns the model: that must
// not become a robot without that geometry (a CCD query would answer "free").
TEST(UrdfErrors, CollisionThatUrdfdomCannotReadIsAnError) {
  const std::string head = "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"L\">\n";
  const std::string tail = "</link>\n" + joint("j", "continuous", "base", "L", "<axis xyz=\"0 0 1\"/>") + "</robot>";
  for (const std::string& geometry : {std::string("<box size=\"0.2 0.2\"/>"), std::string("<box size=\"nan 0.2 0.2\"/>"),
                                      std::string("<capsule radius=\"1\" length=\"2\"/>"), std::string("<sphere/>"),
                                      std::string("<mesh/>"), std::string("")}) {
    expectError(head + "<collision><origin xyz=\"1 0 0\"/><geometry>" + geometry + "</geometry></collision>\n" + tail,
                ErrorCode::InvalidModel, {"bad.urdf:4", "link 'L'", "could not be read"});
  }
  expectError(head + "<collision><geometry><box size=\"1 1 1\"/></geometry></collision>\n"
                     "<collision><origin xyz=\"1 0 nan\"/><geometry><box size=\"1 1 1\"/></geometry></collision>\n" + tail,
              ErrorCode::InvalidModel, {"bad.urdf:5", "1 of its 2 <collision> elements"});
}

TEST(UrdfErrors, NegativeSizesAndZeroScale) {
  const std::string head = "<robot name=\"r\"><link name=\"a\"><collision><geometry>";
  const std::string tail = "</geometry></collision></link></robot>";
  expectError(head + "<box size=\"1 -1 1\"/>" + tail, ErrorCode::InvalidModel, {"bad.urdf", "box", "link 'a'", "negative"});
  expectError(head + "<sphere radius=\"-0.5\"/>" + tail, ErrorCode::InvalidModel, {"sphere", "link 'a'"});
  expectError(head + "<cylinder radius=\"1\" length=\"-2\"/>" + tail, ErrorCode::InvalidModel, {"cylinder", "link 'a'"});
  expectError(head + "<mesh filename=\"" + cdist::testing::projectMesh("tetrahedron.obj") + "\" scale=\"0 0 0\"/>" + tail,
              ErrorCode::InvalidModel, {"link 'a'", "scale"});
}

TEST(UrdfErrors, LimitsLowerAboveUpperAndRepeatedElements) {
  const std::string inverted = "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>";
  expectError(kHead + joint("j1", "revolute", "a", "b", "\n" + inverted) + joint("j2", "fixed", "b", "c") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf:6", "'j1'", "lower 1 > upper -1"});
  expectError(kHead + joint("j1", "fixed", "a", "b", "<parent link=\"c\"/>") + joint("j2", "fixed", "b", "c") + "</robot>",
              ErrorCode::InvalidModel, {"bad.urdf:5", "'j1'", "second <parent>"});
  expectError(kHead + joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "b", "c") + "</robot>\n<robot name=\"s\"/>",
              ErrorCode::InvalidModel, {"bad.urdf:8", "second <robot>"});
}

// lower = upper written out locks the joint; URDF's defaults (both 0, left out) still mean no limits.
TEST(UrdfLimits, EqualLimitsLockTheJointOnlyWhenWritten) {
  const std::string locked = "<limit lower=\"0.5\" upper=\"0.5\" effort=\"1\" velocity=\"1\"/>";
  const std::string defaults = "<limit effort=\"1\" velocity=\"1\"/>";
  const RobotModel a = loadUrdfString(kHead + joint("j1", "revolute", "a", "b", locked) + joint("j2", "revolute", "b", "c", defaults) +
                                          "</robot>",
                                      "/nonexistent/limits.urdf");
  EXPECT_EQ(a.joints()[0].lower, 0.5);
  EXPECT_EQ(a.joints()[0].upper, 0.5);
  EXPECT_FALSE(std::isfinite(a.joints()[1].upper));
}
