// SCENE.json parsing (scene.hpp, FORMATS.md `cdist ccd`): every shape and motion of the
// format is read into the right body and motion; every bad file — not JSON, missing keys,
// wrong types, unknown shape or motion, non-finite numbers, a zero axis, out-of-range
// values, a missing mesh — is one cdist::Error whose message names the file and the key.
#include <cdist/ccd/scene.hpp>
#include <cdist/error.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

namespace fs = std::filesystem;

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cdist_scene_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "models");
    std::ofstream(dir_ / "models" / "tet.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string path = (dir_ / "scene.json").string();
    std::ofstream(path) << text;
    return path;
  }

  // Expects loading `text` to fail with `code` and a message naming the file and `key`.
  void expectError(const std::string& text, ErrorCode code, const std::string& key) {
    const std::string path = write(text);
    try {
      loadScene(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      if (!key.empty()) {
        EXPECT_NE(what.find("\"" + key + "\""), std::string::npos) << "key " << key << " not in: " << what;
      }
    }
  }

  fs::path dir_;
};

const char* kGood = R"({
  "a": { "mesh": "models/tet.obj", "scale": 2, "pose": [1, 2, 3, 1, 0, 0, 0],
         "motion": {"type": "screw", "axis_point": [0, 0, 0], "axis_direction": [0, 0, 2], "angle": 62.83, "translation": 1.5} },
  "b": { "box": [1, 2, 3], "pose": [0, 0, 0, 0, 0, 0, 2],
         "motion": {"type": "linear_angular", "center": [0, 0, 0], "velocity": [1, 0, 0], "angular_velocity": [0, 3, 0]} },
  "tolerance": 1e-5,
  "max_iterations": 77
})";

TEST_F(SceneFiles, ReadsAGoodScene) {
  const Scene s = loadScene(write(kGood));
  EXPECT_EQ(s.a.body.kind(), ShapeKind::Mesh);
  EXPECT_EQ(s.a.body.triangleMesh().vertices[1], Vec3(2, 0, 0));  // scaled
  EXPECT_EQ(s.a.motion.kind(), MotionKind::Screw);
  EXPECT_NEAR(s.a.motion.angle(), 62.83, 1e-12);
  EXPECT_NEAR(s.a.motion.velocity().z(), 1.5, 1e-12);
  EXPECT_EQ(s.a.motion.start().translation(), Vec3(1, 2, 3));
  EXPECT_EQ(s.b.body.kind(), ShapeKind::Box);
  EXPECT_EQ(s.b.body.parameters(), Vec3(1, 2, 3));
  EXPECT_EQ(s.b.motion.kind(), MotionKind::LinearAngular);
  EXPECT_NEAR((s.b.motion.start().linear() * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 0.0, 1e-15);  // quaternion normalised
  EXPECT_EQ(s.tolerance, 1e-5);
  EXPECT_EQ(s.max_iterations, 77);
  EXPECT_NE(s.a.mesh_path.find("models/tet.obj"), std::string::npos);
  // The query settings the scene gives, on top of the caller's other options.
  CcdOptions mine;
  mine.bound = BoundKind::Trajectory;
  const CcdOptions o = s.options(mine);
  EXPECT_EQ(o.tolerance, 1e-5);
  EXPECT_EQ(o.max_iterations, 77);
  EXPECT_EQ(o.bound, BoundKind::Trajectory);
  EXPECT_EQ(s.options().bound, CcdOptions{}.bound);
}

TEST_F(SceneFiles, ReadsEveryShapeAndMotionAndDefaults) {
  const Scene s = loadScene(write(R"({
    "a": {"capsule": [0.5, 2], "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw_to", "pose": [1,0,0,0,0,0,1]}},
    "b": {"cylinder": [0.5, 2], "pose": [0,0,0,1,0,0,0], "motion": {"type": "static"}},
    "obstacles": [{"sphere": 0.25, "pose": [5,0,0,1,0,0,0]}]
  })"));
  EXPECT_EQ(s.a.body.kind(), ShapeKind::Capsule);
  EXPECT_LT((s.a.motion.poseAt(1.0).translation() - Vec3(1, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(s.b.body.kind(), ShapeKind::Cylinder);
  EXPECT_TRUE(s.b.motion.isStatic());
  EXPECT_EQ(s.tolerance, 1e-4);
  EXPECT_EQ(s.max_iterations, 10000);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].body.kind(), ShapeKind::Sphere);
  const Scene still = loadScene(write(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]},
                                          "b": {"sphere": 1, "pose": [3,0,0,1,0,0,0]}})"));
  EXPECT_TRUE(still.a.motion.isStatic());
}

TEST_F(SceneFiles, MissingKeys) {
  expectError(R"({"b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})", ErrorCode::InvalidArgument, "a");
  expectError(R"({"a": {"sphere": 1}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})", ErrorCode::InvalidArgument,
              "a.pose");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, "b": {"pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "b");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw", "axis_point": [0,0,0],
              "angle": 1, "translation": 0}}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.motion.axis_direction");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"angle": 1}},
              "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})", ErrorCode::InvalidArgument, "a.motion.type");
}

TEST_F(SceneFiles, WrongTypes) {
  expectError(R"([1, 2])", ErrorCode::InvalidArgument, "(top level)");
  expectError(R"({"a": 5, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})", ErrorCode::InvalidArgument, "a");
  expectError(R"({"a": {"sphere": "big", "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.sphere");
  expectError(R"({"a": {"box": [1, 2], "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.box");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.pose");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,"x",1,0,0,0]}})",
              ErrorCode::InvalidArgument, "b.pose[2]");
  expectError(R"({"a": {"mesh": 3, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.mesh");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw", "axis_point": [0,0,0],
              "axis_direction": [0,0,1], "angle": "fast", "translation": 0}}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.motion.angle");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]},
              "tolerance": "small"})", ErrorCode::InvalidArgument, "tolerance");
}

TEST_F(SceneFiles, UnknownShapeOrMotionAndTwoShapes) {
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "wobble"}},
              "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})", ErrorCode::InvalidArgument, "a.motion.type");
  expectError(R"({"a": {"cone": 1, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.cone");
  expectError(R"({"a": {"sphere": 1, "box": [1,1,1], "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.sphere");
  expectError(R"({"a": {"sphere": 1, "scale": 2, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.scale");
}

TEST_F(SceneFiles, NonFiniteNumbersAndZeroAxis) {
  expectError(R"({"a": {"sphere": 1e999, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::NonFiniteValue, "a.sphere");
  expectError(R"({"a": {"sphere": 1, "pose": [0,-1e400,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::NonFiniteValue, "a.pose[1]");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "linear_angular", "center": [0,0,0],
              "velocity": [1e999,0,0], "angular_velocity": [0,0,0]}}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::NonFiniteValue, "a.motion.velocity[0]");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw", "axis_point": [0,0,0],
              "axis_direction": [0,0,0], "angle": 1, "translation": 0}}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.motion.axis_direction");
  expectError(R"({"a": {"sphere": 1, "pose": [0,0,0,0,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.pose");
}

TEST_F(SceneFiles, OutOfRangeValues) {
  const std::string bodies = R"("a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]})";
  expectError("{" + bodies + R"(, "tolerance": 0})", ErrorCode::InvalidArgument, "tolerance");
  expectError("{" + bodies + R"(, "tolerance": -1e-3})", ErrorCode::InvalidArgument, "tolerance");
  expectError("{" + bodies + R"(, "max_iterations": 0})", ErrorCode::InvalidArgument, "max_iterations");
  expectError("{" + bodies + R"(, "max_iterations": 2.5})", ErrorCode::InvalidArgument, "max_iterations");
  expectError(R"({"a": {"sphere": -1, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.sphere");
  expectError(R"({"a": {"capsule": [1, -2], "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.capsule");
  expectError(R"({"a": {"mesh": "models/tet.obj", "scale": 0, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.scale");
  // Finite numbers whose length overflows: the rod spinning into the ball was reported free.
  expectError(R"({"a": {"box": [4, 0.1, 0.1], "pose": [0,0,0,1,0,0,0], "motion": {"type": "linear_angular",
                 "center": [0,0,0], "velocity": [0,0,0], "angular_velocity": [1.7e308, 1.7e308, 1.7e308]}},
                 "b": {"sphere": 0.4, "pose": [0,2.3,0,1,0,0,0]}})",
              ErrorCode::NonFiniteValue, "a.motion");
  expectError(R"({"a": {"sphere": 1e300, "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::InvalidArgument, "a.sphere");
}

TEST_F(SceneFiles, BadFiles) {
  expectError(R"({"a": )", ErrorCode::UnreadableFile, "");
  expectError(R"({"a": {"mesh": "models/none.obj", "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})",
              ErrorCode::FileNotFound, "a.mesh");
  EXPECT_THROW(loadScene((dir_ / "no_such_scene.json").string()), Error);
  try {
    loadScene((dir_ / "no_such_scene.json").string());
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
  }
}

// Mesh paths are relative to the scene file's folder, also when that is the root: a scene
// "/s.json" used to resolve its meshes against the current folder (its folder taken as ""),
// silently reading another file of the same name there.
TEST_F(SceneFiles, MeshPathsOfASceneInTheRootAreInTheRoot) {
  const std::string text =
      R"({"a": {"mesh": "no_such_mesh_7f3a.off", "pose": [0,0,0,1,0,0,0]}, "b": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}})";
  try {
    parseScene(text, "/s.json", "/");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("/no_such_mesh_7f3a.off"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("//no_such"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("./no_such"), std::string::npos) << e.what();
  }
}

// ---- the audit of FORMATS.md: what a lenient reader would silently get wrong ----

namespace strict {

const char* kB = R"("b": {"sphere": 1, "pose": [5,0,0,1,0,0,0]})";

}  // namespace strict

class StrictSceneFiles : public SceneFiles {};

TEST_F(StrictSceneFiles, RepeatedKeysAreErrors) {
  // nlohmann keeps the last of two equal keys; which value was meant is unknown.
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB +
                  R"(, "tolerance": 1e-4, "tolerance": 5})",
              ErrorCode::InvalidArgument, "tolerance");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "pose": [9,0,0,1,0,0,0]}, )") +
                  strict::kB + "}",
              ErrorCode::InvalidArgument, "a.pose");
  // Inside an element of an array, the key names that element (it once named the next one).
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB +
                  R"(, "obstacles": [{"sphere": 1, "pose": [0,0,0,1,0,0,0]},
                  {"box": [1,1,1], "pose": [0,0,0,1,0,0,0], "box": [2,2,2]}]})",
              ErrorCode::InvalidArgument, "obstacles[1].box");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB +
                  R"(, "obstacles": [{"sphere": 1, "pose": [0,0,0,1,0,0,0]},
                  {"box": [1,1,1], "pose": [0,0,0,1e999,0,0,0]}]})",
              ErrorCode::NonFiniteValue, "obstacles[1].pose[3]");
  const std::string path = write(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB +
                                 R"(, "max_iterations": 5, "max_iterations": 6})");
  try {
    loadScene(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
  }
}

TEST_F(StrictSceneFiles, UnknownKeysAreErrors) {
  // A misspelt "motion" made the body static: "free" was reported for a body that moves.
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motoin": {"type": "screw",
              "axis_point": [0,0,0], "axis_direction": [0,0,1], "angle": 1, "translation": 9}}, )") + strict::kB + "}",
              ErrorCode::InvalidArgument, "a.motoin");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw",
              "axis_point": [0,0,0], "axis_direction": [0,0,1], "angle": 1, "translation": 0, "speed": 2}}, )") +
                  strict::kB + "}",
              ErrorCode::InvalidArgument, "a.motion.speed");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw_to",
              "pose": [1,0,0,1,0,0,0], "angle": 3}}, )") + strict::kB + "}",
              ErrorCode::InvalidArgument, "a.motion.angle");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "linear_angular",
              "center": [0,0,0], "velocity": [1,0,0], "angular_velocity": [0,0,0], "axis_point": [0,0,0]}}, )") +
                  strict::kB + "}",
              ErrorCode::InvalidArgument, "a.motion.axis_point");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "static", "x": 1}}, )") +
                  strict::kB + "}",
              ErrorCode::InvalidArgument, "a.motion.x");
  expectError(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB +
                  R"(, "obstacles": [{"box": [1,1,1], "pose": [0,0,0,1,0,0,0], "colour": "red"}]})",
              ErrorCode::InvalidArgument, "obstacles[0].colour");
}

// Top-level keys the format does not define are the files' own annotations (a suite's
// expected result, a comment): accepted and ignored, as they always were.
TEST_F(StrictSceneFiles, TopLevelAnnotationsAreAccepted) {
  const auto path = dir_ / "annotated.json";
  std::ofstream(path) << std::string(R"({"comment": "two spheres", "expected": {"collides": false}, )") +
                             R"("a": {"sphere": 1, "pose": [0,0,0,1,0,0,0]}, )" + strict::kB + "}";
  const Scene scene = loadScene(path.string());
  EXPECT_EQ(scene.tolerance, 1e-4);
}

// Zero sizes are degenerate bodies (a point, a segment, a flat box), not errors; negative
// sizes are errors naming the key.
TEST_F(StrictSceneFiles, ZeroSizesAreBodiesNegativeSizesAreErrors) {
  const auto path = dir_ / "zero.json";
  std::ofstream(path) << R"({"a": {"sphere": 0, "pose": [0,0,0,1,0,0,0]}, "b": {"box": [3, 3, 0], "pose": [0,0,-1,1,0,0,0]}})";
  const Scene scene = loadScene(path.string());
  EXPECT_EQ(scene.a.body.parameters().x(), 0.0);
  EXPECT_EQ(scene.b.body.parameters().z(), 0.0);
  expectError(std::string(R"({"a": {"sphere": -1, "pose": [0,0,0,1,0,0,0]}, )") + strict::kB + "}",
              ErrorCode::InvalidArgument, "a.sphere");
  expectError(std::string(R"({"a": {"cylinder": [0.5, -2], "pose": [0,0,0,1,0,0,0]}, )") + strict::kB + "}",
              ErrorCode::InvalidArgument, "a.cylinder");
}

TEST_F(StrictSceneFiles, ExtremeQuaternionsAndAxesAreNormalisedNotMangled) {
  // (1e200, 1e200, 0, 0) is a quarter turn about x; its Euclidean norm overflows, and the
  // rotation used to become the identity. (1e-200, 1e-200, 0, 0) used to be called zero.
  const Mat3 quarter_x = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  for (const char* q : {"1e200, 1e200, 0, 0", "1e-200, 1e-200, 0, 0", "1, 1, 0, 0"}) {
    SCOPED_TRACE(q);
    const Scene s = loadScene(write(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,)") + q + "]}, " +
                                    strict::kB + "}"));
    EXPECT_TRUE(s.a.motion.start().linear().isApprox(quarter_x, 1e-15)) << s.a.motion.start().linear();
  }
  // An axis direction of any finite non-zero length is a direction.
  const auto screwAbout = [&](const std::string& dir) {
    return loadScene(write(std::string(R"({"a": {"sphere": 1, "pose": [0,0,0,1,0,0,0], "motion": {"type": "screw",
              "axis_point": [0,0,0], "axis_direction": [)") + dir + R"(], "angle": 2, "translation": 1}}, )" +
                           strict::kB + "}"))
        .a.motion.poseAt(1.0);
  };
  const Pose reference = screwAbout("1, 1, 0");
  for (const char* dir : {"1e200, 1e200, 0", "1e-310, 1e-310, 0"}) {
    SCOPED_TRACE(dir);
    const Pose p = screwAbout(dir);
    EXPECT_TRUE(p.linear().isApprox(reference.linear(), 1e-14)) << p.linear();
    EXPECT_TRUE(p.translation().isApprox(reference.translation(), 1e-14)) << p.translation().transpose();
  }
}

TEST_F(StrictSceneFiles, DirectoryIsNotAScene) {
  try {
    loadScene(dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cdist::ccd
