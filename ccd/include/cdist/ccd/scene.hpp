#pragma once
/// @file scene.hpp
/// The SCENE.json of `cdist ccd` (FORMATS.md): two bodies, each with a shape, a pose at
/// τ = 0 and a motion, plus the loop's tolerance and iteration budget.
///
/// Errors are cdist::Error with a message naming the file and the key, e.g.
/// `scene.json: key "a.motion.axis_direction": the axis direction is zero`.

#include <cdist/ccd/body.hpp>
#include <cdist/ccd/ccd.hpp>
#include <cdist/ccd/motion.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cdist::ccd {

/// One body of a scene.
struct SceneBody {
  Body body;            ///< shape and DISP model (body coordinates)
  Motion motion;        ///< its motion over [0, 1]; motion.start() is the scene's "pose"
  std::string mesh_path;  ///< resolved mesh path ("" for a primitive)
};

/// A parsed scene.
struct Scene {
  SceneBody a;                 ///< body "a"
  SceneBody b;                 ///< body "b"
  double tolerance = 1e-4;     ///< "tolerance" (optional, > 0)
  int max_iterations = 10000;  ///< "max_iterations" (optional, ≥ 1)
  /// The static bodies of the optional array "obstacles" (used by `cdist ccd-robot`).
  std::vector<SceneBody> obstacles;

  /// `base` with the scene's tolerance and iteration budget, as `cdist ccd` runs it:
  /// `CcdChecker(a.body, b.body).query(a.motion, b.motion, scene.options())`.
  CcdOptions options(CcdOptions base = {}) const {
    base.tolerance = tolerance;
    base.max_iterations = max_iterations;
    return base;
  }
};

/// Reads and parses a scene file; mesh paths are relative to the file's folder.
/// @throws Error FileNotFound, UnreadableFile (not JSON), InvalidArgument (missing key, wrong
///         type, unknown shape or motion, zero axis, out-of-range value), NonFiniteValue; and
///         the mesh loader's errors. Every message names the file and the key.
Scene loadScene(const std::string& path);

/// Parses scene text. @param[in] name the file name used in messages; @param[in] base_dir
/// the folder that relative mesh paths start from.
Scene parseScene(const std::string& text, const std::string& name, const std::string& base_dir);

/// A scene file read as a static environment (`cdist ccd-robot --env`).
struct SceneObstacles {
  std::vector<SceneBody> bodies;  ///< "b" (if given), then "obstacles" in order; all static
  std::vector<std::string> names;  ///< their keys: "b", "obstacles[0]", …
  std::optional<double> tolerance;  ///< "tolerance" when the file gives one
  std::optional<int> max_iterations;  ///< "max_iterations" when the file gives one
};

/// Parses scene text as an environment: the bodies "b" and "obstacles" (at least one body);
/// "a", when present, is checked like any body and left out. Same rules and errors as
/// parseScene (repeated keys, unknown keys inside bodies, …), and "b" must not move.
SceneObstacles parseSceneObstacles(const std::string& text, const std::string& name, const std::string& base_dir);

}  // namespace cdist::ccd
