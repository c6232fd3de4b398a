// loadEnvironment: the static obstacles of `cdist ccd-robot --env` from a scene file (its
// "b" and "obstacles"; "a" ignored) or from one mesh file.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/ccd/scene.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cdist::ccd {

namespace {

bool endsWithJson(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".json";
}

Environment sceneEnvironment(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::FileNotFound, path + ": cannot open the environment file (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  nlohmann::json root = nlohmann::json::parse(text.str(), nullptr, false);
  // Not JSON or not an object: the scene parser gives its usual message (with the line).
  if (root.is_discarded() || !root.is_object()) parseScene(text.str(), path, dir.empty() ? "." : dir);
  const bool has_b = root.contains("b");
  const bool has_list = root.contains("obstacles") && root["obstacles"].is_array() && !root["obstacles"].empty();
  if (!has_b && !has_list)
    throw Error(ErrorCode::InvalidArgument,
                path + ": no obstacles: expected a body \"b\" and/or a non-empty array \"obstacles\"");
  // The scene parser wants bodies "a" and "b"; stand-ins are dropped again below.
  const nlohmann::json stand_in = {{"sphere", 1.0}, {"pose", {0, 0, 0, 1, 0, 0, 0}}};
  if (!root.contains("a")) root["a"] = stand_in;
  if (!has_b) root["b"] = stand_in;
  const Scene scene = parseScene(root.dump(), path, dir.empty() ? "." : dir);

  Environment env;
  if (has_b) {
    if (!scene.b.motion.isStatic())
      throw Error(ErrorCode::InvalidArgument,
                  path + ": key \"b.motion\": the environment is static (only the robot moves); remove the motion");
    env.obstacles.push_back(Obstacle{scene.b.body, scene.b.motion.start(), "b"});
  }
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    env.obstacles.push_back(
        Obstacle{scene.obstacles[i].body, scene.obstacles[i].motion.start(), "obstacles[" + std::to_string(i) + "]"});
  if (root.contains("tolerance")) env.tolerance = scene.tolerance;
  if (root.contains("max_iterations")) env.max_iterations = scene.max_iterations;
  return env;
}

}  // namespace

Environment loadEnvironment(const std::string& path) {
  if (endsWithJson(path)) return sceneEnvironment(path);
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
