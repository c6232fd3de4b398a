// loadEnvironment: the static obstacles of `cdist ccd-robot --env` from a scene file (its
// "b" and "obstacles"; "a" ignored) or from one mesh file.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/ccd/scene.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>
#include <cdist/text_file.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace cdist::ccd {

namespace {

bool endsWithJson(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".json";
}

Environment sceneEnvironment(const std::string& path) {
  const std::string text = readTextFile(path, "environment file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  SceneObstacles parsed = parseSceneObstacles(text, path, dir.empty() ? "." : dir);
  Environment env;
  for (std::size_t i = 0; i < parsed.bodies.size(); ++i)
    env.obstacles.push_back(Obstacle{parsed.bodies[i].body, parsed.bodies[i].motion.start(), parsed.names[i]});
  if (parsed.tolerance) env.tolerance = *parsed.tolerance;
  if (parsed.max_iterations) env.max_iterations = *parsed.max_iterations;
  return env;
}

}  // namespace

Environment loadEnvironment(const std::string& path) {
  // A scene by its extension, or an input that exists but is not a regular file (a pipe:
  // `--env <(generate)` is /dev/fd/N), which only a scene can be: meshes are read from regular
  // files. (A directory then gets the text reader's "is a directory".)
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  if (endsWithJson(path) || (!regular && std::filesystem::exists(path, ec))) return sceneEnvironment(path);
  const Mesh mesh = loadMesh(path);  // its errors name the file
  Environment env;
  try {
    env.obstacles.push_back(Obstacle{Body::mesh(mesh), Pose::Identity(), path});
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
  return env;
}

}  // namespace cdist::ccd
