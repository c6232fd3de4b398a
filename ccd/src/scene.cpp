// SCENE.json of `cdist ccd` (FORMATS.md), parsed with nlohmann-json. Every error names the
// file and the key (dotted path, e.g. "a.motion.axis_direction").
#include <cdist/ccd/scene.hpp>
#include <cdist/error.hpp>
#include <cdist/text_file.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>

namespace cdist::ccd {

namespace {

using Json = nlohmann::json;

class Parser {
 public:
  Parser(std::string name, std::string base_dir) : name_(std::move(name)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(ErrorCode code, const std::string& key, const std::string& what) const {
    throw Error(code, name_ + ": key \"" + key + "\": " + what);
  }

  const Json& required(const Json& object, const std::string& prefix, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(ErrorCode::InvalidArgument, join(prefix, key), "missing");
    return *it;
  }

  // Inside a body or a motion, a key that the format does not know is an error, not ignored:
  // a misspelt "motion" would otherwise make a moving body static, and "free" would be
  // reported for the wrong scene. (Top-level keys are not checked: scene files may carry
  // their own annotations there, as they always could.)
  void allowOnly(const Json& object, const std::string& prefix, std::initializer_list<const char*> keys) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (known) continue;
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(ErrorCode::InvalidArgument, join(prefix, it.key()), "unknown key (expected one of: " + list + ")");
    }
  }

  // Divides a vector whose largest |component| is beyond 1e±100 by that component, so that
  // its Euclidean norm neither overflows (a 1e200 quaternion would become the identity) nor
  // underflows (a 1e-200 axis would be called zero). Others are left bit for bit unchanged.
  template <std::size_t N>
  static void rescaleExtreme(double (&v)[N]) {
    double largest = 0.0;
    for (double c : v) largest = std::max(largest, std::abs(c));
    if (largest > 0.0 && std::isfinite(largest) && (largest > 1e100 || largest < 1e-100))
      for (double& c : v) c /= largest;
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  double number(const Json& j, const std::string& key) const {
    if (!j.is_number()) fail(ErrorCode::InvalidArgument, key, "expected a number, got " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(ErrorCode::NonFiniteValue, key, "the number is not finite");
    return v;
  }

  std::vector<double> numbers(const Json& j, const std::string& key, std::size_t count) const {
    if (!j.is_array() || j.size() != count)
      fail(ErrorCode::InvalidArgument, key, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(j[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  Vec3 vec3(const Json& j, const std::string& key) const {
    const auto v = numbers(j, key, 3);
    return Vec3(v[0], v[1], v[2]);
  }

  Pose pose(const Json& j, const std::string& key) const {
    const auto v = numbers(j, key, 7);
    double q[4] = {v[3], v[4], v[5], v[6]};
    rescaleExtreme(q);
    try {
      return makePose(Vec3(v[0], v[1], v[2]), q[0], q[1], q[2], q[3]);
    } catch (const Error& e) {
      fail(e.code(), key, e.what());
    }
  }

  Body shape(const Json& body, const std::string& prefix, std::string& mesh_path) const {
    static const char* const kShapes[] = {"mesh", "box", "sphere", "capsule", "cylinder"};
    const char* found = nullptr;
    for (const char* s : kShapes)
      if (body.contains(s)) {
        if (found) fail(ErrorCode::InvalidArgument, join(prefix, s), std::string("a body has one shape, but \"") +
                                                                         found + "\" is given as well");
        found = s;
      }
    if (!found) fail(ErrorCode::InvalidArgument, prefix, "missing shape (one of mesh, box, sphere, capsule, cylinder)");
    const std::string key = join(prefix, found);
    const Json& j = body.at(found);
    const std::string kind = found;
    if (body.contains("scale") && kind != "mesh")
      fail(ErrorCode::InvalidArgument, join(prefix, "scale"), "\"scale\" applies only to a mesh");
    try {
      if (kind == "mesh") {
        if (!j.is_string()) fail(ErrorCode::InvalidArgument, key, "expected a file path (string)");
        const std::string rel = j.get<std::string>();
        mesh_path = !rel.empty() && rel[0] == '/' ? rel : (std::filesystem::path(base_dir_) / rel).string();
        const double scale = body.contains("scale") ? number(body.at("scale"), join(prefix, "scale")) : 1.0;
        if (!(scale > 0)) fail(ErrorCode::InvalidArgument, join(prefix, "scale"), "must be positive");
        return Body::mesh(loadMesh(mesh_path), scale);
      }
      if (kind == "box") return Body::box(vec3(j, key));
      if (kind == "sphere") return Body::sphere(number(j, key));
      const auto v = numbers(j, key, 2);
      return kind == "capsule" ? Body::capsule(v[0], v[1]) : Body::cylinder(v[0], v[1]);
    } catch (const Error& e) {
      const std::string what = e.what();
      if (what.rfind(name_ + ":", 0) == 0) throw;  // already names this file and key
      fail(e.code(), key, what);
    }
  }

  Motion motion(const Json& j, const std::string& key, const Pose& start) const {
    if (!j.is_object()) fail(ErrorCode::InvalidArgument, key, "expected an object");
    const Json& type = required(j, key, "type");
    if (!type.is_string()) fail(ErrorCode::InvalidArgument, join(key, "type"), "expected a string");
    const std::string t = type.get<std::string>();
    if (t == "static") {
      allowOnly(j, key, {"type"});
      return Motion::stationary(start);
    }
    if (t == "screw") {
      allowOnly(j, key, {"type", "axis_point", "axis_direction", "angle", "translation"});
      const Vec3 point = vec3(required(j, key, "axis_point"), join(key, "axis_point"));
      const Vec3 given = vec3(required(j, key, "axis_direction"), join(key, "axis_direction"));
      const double angle = number(required(j, key, "angle"), join(key, "angle"));
      const double d = number(required(j, key, "translation"), join(key, "translation"));
      double dir[3] = {given.x(), given.y(), given.z()};
      rescaleExtreme(dir);
      if (!(Vec3(dir[0], dir[1], dir[2]).norm() > 1e-300))
        fail(ErrorCode::InvalidArgument, join(key, "axis_direction"), "the axis direction is zero");
      return Motion::screw(start, point, Vec3(dir[0], dir[1], dir[2]), angle, d);
    }
    if (t == "screw_to") {
      allowOnly(j, key, {"type", "pose"});
      return Motion::screwTo(start, pose(required(j, key, "pose"), join(key, "pose")));
    }
    if (t == "linear_angular") {
      allowOnly(j, key, {"type", "center", "velocity", "angular_velocity"});
      const Vec3 c = vec3(required(j, key, "center"), join(key, "center"));
      const Vec3 v = vec3(required(j, key, "velocity"), join(key, "velocity"));
      const Vec3 w = vec3(required(j, key, "angular_velocity"), join(key, "angular_velocity"));
      try {
        return Motion::linearAngular(start, c, v, w);
      } catch (const Error& e) {  // speeds whose length overflows
        fail(e.code(), key, e.what());
      }
    }
    fail(ErrorCode::InvalidArgument, join(key, "type"),
         "unknown motion '" + t + "' (expected screw, screw_to, linear_angular or static)");
  }

  SceneBody body(const Json& j, const std::string& key, bool may_move) const {
    if (!j.is_object()) fail(ErrorCode::InvalidArgument, key, "expected an object");
    allowOnly(j, key, {"mesh", "box", "sphere", "capsule", "cylinder", "scale", "pose", "motion"});
    std::string mesh_path;
    Body shape_body = shape(j, key, mesh_path);
    const Pose start = pose(required(j, key, "pose"), join(key, "pose"));
    Motion m = Motion::stationary(start);
    if (j.contains("motion")) {
      if (!may_move) fail(ErrorCode::InvalidArgument, join(key, "motion"), "obstacles are static");
      m = motion(j.at("motion"), join(key, "motion"), start);
    }
    return SceneBody{std::move(shape_body), m, mesh_path};
  }

  // "tolerance" and "max_iterations", each optional: out-parameters keep their defaults.
  void limits(const Json& root, double& tolerance, int& max_iterations) const {
    if (root.contains("tolerance")) {
      tolerance = number(root.at("tolerance"), "tolerance");
      if (!(tolerance > 0)) fail(ErrorCode::InvalidArgument, "tolerance", "must be positive");
    }
    if (root.contains("max_iterations")) {
      const double v = number(root.at("max_iterations"), "max_iterations");
      if (v != std::floor(v) || v < 1 || v > 2147483647.0)
        fail(ErrorCode::InvalidArgument, "max_iterations", "expected an integer from 1 to 2147483647");
      max_iterations = static_cast<int>(v);
    }
  }

  Scene scene(const Json& root) const {
    if (!root.is_object()) fail(ErrorCode::InvalidArgument, "(top level)", "expected a JSON object");
    Scene s{body(required(root, "", "a"), "a", true), body(required(root, "", "b"), "b", true), 1e-4, 10000, {}};
    limits(root, s.tolerance, s.max_iterations);
    if (root.contains("obstacles")) {
      const Json& list = root.at("obstacles");
      if (!list.is_array()) fail(ErrorCode::InvalidArgument, "obstacles", "expected an array of bodies");
      for (std::size_t i = 0; i < list.size(); ++i)
        s.obstacles.push_back(body(list[i], "obstacles[" + std::to_string(i) + "]", false));
    }
    return s;
  }

  // The environment reading (parseSceneObstacles): "b" and "obstacles" are static bodies,
  // "a" (the robot's place in a two-body scene) is checked like any body and not returned.
  SceneObstacles obstacles(const Json& root) const {
    if (!root.is_object()) fail(ErrorCode::InvalidArgument, "(top level)", "expected a JSON object");
    SceneObstacles out;
    if (root.contains("a")) body(root.at("a"), "a", true);
    if (root.contains("b")) {
      SceneBody b = body(root.at("b"), "b", true);
      if (!b.motion.isStatic())
        fail(ErrorCode::InvalidArgument, "b.motion", "the environment is static (only the robot moves); remove the motion");
      out.bodies.push_back(std::move(b));
      out.names.push_back("b");
    }
    if (root.contains("obstacles")) {
      const Json& list = root.at("obstacles");
      if (!list.is_array()) fail(ErrorCode::InvalidArgument, "obstacles", "expected an array of bodies");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = "obstacles[" + std::to_string(i) + "]";
        out.bodies.push_back(body(list[i], key, false));
        out.names.push_back(key);
      }
    }
    if (out.bodies.empty())
      throw Error(ErrorCode::InvalidArgument,
                  name_ + ": no obstacles: expected a body \"b\" and/or a non-empty array \"obstacles\"");
    double tolerance = 0.0;
    int max_iterations = 0;
    limits(root, tolerance, max_iterations);
    if (root.contains("tolerance")) out.tolerance = tolerance;
    if (root.contains("max_iterations")) out.max_iterations = max_iterations;
    return out;
  }

 private:
  std::string name_;
  std::string base_dir_;
};

}  // namespace

// Tracks the key path while nlohmann parses, so that an error the parser raises (a number
// too large for a double, "1e999") can name its key like every other error does.
class KeyPathTracker {
 public:
  explicit KeyPathTracker(std::string name) : name_(std::move(name)) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start: countElement(), frames_.push_back({false, "", 0, {}}); break;
      case E::array_start: countElement(), frames_.push_back({true, "", 0, {}}); break;
      case E::object_end:
      case E::array_end: if (!frames_.empty()) frames_.pop_back(); break;
      case E::key:
        if (!frames_.empty()) {
          Frame& f = frames_.back();
          f.key = parsed.get<std::string>();
          // nlohmann keeps the last of repeated keys silently; which one was meant is unknown.
          if (!f.keys.insert(f.key).second)
            throw Error(ErrorCode::InvalidArgument, name_ + ": key \"" + path() + "\": given twice");
        }
        break;
      case E::value: countElement(); break;
    }
    return true;
  }
  // The key of the value being parsed now.
  std::string path() const {
    std::string out;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      // An array holding an open object or array has counted that element already; the
      // innermost one has not counted the scalar being parsed.
      const bool holds_open_element = i + 1 < frames_.size();
      if (f.is_array) out += "[" + std::to_string(holds_open_element ? f.count - 1 : f.count) + "]";
      else out += (out.empty() ? "" : ".") + f.key;
    }
    return out.empty() ? "(top level)" : out;
  }

 private:
  struct Frame {
    bool is_array;
    std::string key;
    int count;  // elements of an array started (nested) or completed (scalars) so far
    std::set<std::string> keys;  // the keys of an object seen so far
  };
  void countElement() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().count;
  }
  std::string name_;
  std::vector<Frame> frames_;
};

namespace {

// The JSON of a scene file, with its parse errors (and repeated keys) named by key.
Json parseJsonText(const std::string& text, const std::string& name) {
  Json root;
  KeyPathTracker tracker(name);
  try {
    root = Json::parse(text, [&tracker](int depth, Json::parse_event_t event, Json& parsed) {
      return tracker(depth, event, parsed);
    });
  } catch (const Json::out_of_range& e) {
    // A failing number has not been counted in its array yet: path() shows its index.
    const std::string key = tracker.path();
    throw Error(ErrorCode::NonFiniteValue, name + ": key \"" + key + "\": the number is not finite (" + e.what() + ")");
  } catch (const Json::exception& e) {
    throw Error(ErrorCode::UnreadableFile, name + ": not valid JSON: " + e.what());
  }
  return root;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& name, const std::string& base_dir) {
  return Parser(name, base_dir.empty() ? "." : base_dir).scene(parseJsonText(text, name));
}

SceneObstacles parseSceneObstacles(const std::string& text, const std::string& name, const std::string& base_dir) {
  return Parser(name, base_dir.empty() ? "." : base_dir).obstacles(parseJsonText(text, name));
}

Scene loadScene(const std::string& path) {
  const std::string text = readTextFile(path, "scene file");
  // The folder of the file ("/" for a file in the root: not "", which would mean ".").
  return parseScene(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace cdist::ccd
