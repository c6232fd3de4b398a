#include "truth_scene.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

namespace cdist::truth {

using nlohmann::json;

namespace {

[[noreturn]] void fail(ErrorCode code, const std::string& file, const std::string& key, const std::string& why) {
  throw Error(code, file + ": key '" + key + "': " + why);
}

double number(const json& j, const std::string& file, const std::string& key) {
  if (!j.is_number()) fail(ErrorCode::InvalidArgument, file, key, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(ErrorCode::NonFiniteValue, file, key, "not finite");
  return v;
}

Vec3 vec3(const json& j, const std::string& file, const std::string& key) {
  if (!j.is_array() || j.size() != 3) fail(ErrorCode::InvalidArgument, file, key, "expected 3 numbers");
  return Vec3(number(j[0], file, key), number(j[1], file, key), number(j[2], file, key));
}

Pose pose7(const json& j, const std::string& file, const std::string& key) {
  if (!j.is_array() || j.size() != 7) fail(ErrorCode::InvalidArgument, file, key, "expected 7 numbers");
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = number(j[i], file, key);
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (!(q.norm() > 1e-300)) fail(ErrorCode::InvalidArgument, file, key, "zero quaternion");
  Pose p = Pose::Identity();
  p.translate(Vec3(v[0], v[1], v[2]));
  p.rotate(q.normalized());
  return p;
}

const json& need(const json& j, const std::string& k, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(k)) fail(ErrorCode::InvalidArgument, file, where + k, "missing");
  return j.at(k);
}

TruthMotion motion(const json& j, const Pose& start, const std::string& file, const std::string& where) {
  const std::string type = need(j, "type", file, where).is_string() ? j.at("type").get<std::string>() : "";
  if (type == "static") return staticMotion();
  if (type == "screw")
    return screwMotion(vec3(need(j, "axis_point", file, where), file, where + "axis_point"),
                       vec3(need(j, "axis_direction", file, where), file, where + "axis_direction"),
                       number(need(j, "angle", file, where), file, where + "angle"),
                       j.contains("translation") ? number(j.at("translation"), file, where + "translation") : 0.0);
  if (type == "screw_to") return screwToMotion(start, pose7(need(j, "pose", file, where), file, where + "pose"));
  if (type == "linear_angular")
    return linearAngularMotion(vec3(need(j, "center", file, where), file, where + "center"),
                               vec3(need(j, "velocity", file, where), file, where + "velocity"),
                               vec3(need(j, "angular_velocity", file, where), file, where + "angular_velocity"));
  fail(ErrorCode::InvalidArgument, file, where + "type", "unknown motion '" + type + "'");
}

TruthBody body(const json& j, const std::string& file, const std::string& dir, const std::string& name) {
  const std::string w = name + ".";
  TruthBody b;
  if (j.contains("mesh")) {
    if (!j.at("mesh").is_string()) fail(ErrorCode::InvalidArgument, file, w + "mesh", "expected a path");
    const double scale = j.contains("scale") ? number(j.at("scale"), file, w + "scale") : 1.0;
    std::string path = j.at("mesh").get<std::string>();
    if (!path.empty() && path[0] != '/') path = dir + path;
    b = meshBody(path, scale);
  } else if (j.contains("box")) {
    b = boxBody(vec3(j.at("box"), file, w + "box"));
  } else if (j.contains("sphere")) {
    b = sphereBody(number(j.at("sphere"), file, w + "sphere"));
  } else if (j.contains("capsule") || j.contains("cylinder")) {
    const std::string k = j.contains("capsule") ? "capsule" : "cylinder";
    const json& v = j.at(k);
    if (!v.is_array() || v.size() != 2) fail(ErrorCode::InvalidArgument, file, w + k, "expected [r, length]");
    const double r = number(v[0], file, w + k), l = number(v[1], file, w + k);
    b = k == "capsule" ? capsuleBody(r, l) : cylinderBody(r, l);
  } else {
    fail(ErrorCode::InvalidArgument, file, name, "no mesh, box, sphere, capsule or cylinder");
  }
  b.pose = pose7(need(j, "pose", file, w), file, w + "pose");
  b.motion = j.contains("motion") ? motion(j.at("motion"), b.pose, file, w + "motion.") : staticMotion();
  return b;
}

}  // namespace

TruthBody meshBody(const std::string& path, double scale) { return meshBody(loadMesh(path), scale); }

TruthBody meshBody(const Mesh& mesh, double scale) {
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  v.reserve(mesh.vertices.size());
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.vertices) {
    v.push_back(scale * p);
    box.extend(scale * p);
  }
  for (const auto& f : mesh.triangles) t.emplace_back(f[0], f[1], f[2]);
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  model->addSubModel(v, t);
  model->endModel();
  model->computeLocalAABB();
  TruthBody b;
  b.geometry = model;
  b.center = box.center();
  for (const auto& p : v) b.radius = std::max(b.radius, (p - b.center).norm());
  b.kind = "mesh";
  return b;
}

// Sizes may be zero (a point, a segment, a flat box), as for cdist's own bodies.
static void nonNegative(double v, const char* what) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw Error(ErrorCode::InvalidArgument, std::string("truth body: ") + what + " must not be negative");
}

TruthBody boxBody(const Vec3& s) {
  nonNegative(s.minCoeff(), "box side");
  // The box as its 12 surface triangles: FCL then measures its distance to meshes, boxes and
  // spheres with exact triangle-pair / sphere-triangle formulas instead of GJK (libccd's GJK
  // distance can stop at a wrong witness pair on boxes, overestimating the distance). For a
  // first contact from a separated start the surface and the solid touch at the same time.
  const Vec3 h = 0.5 * s;
  std::vector<fcl::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::vector<fcl::Triangle> t;
  for (const auto& f : faces) t.emplace_back(f[0], f[1], f[2]);
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(12, 8);
  model->addSubModel(v, t);
  model->endModel();
  model->computeLocalAABB();
  TruthBody b;
  b.geometry = model;
  b.radius = 0.5 * s.norm();
  b.kind = "box";
  return b;
}
TruthBody sphereBody(double r) {
  nonNegative(r, "sphere radius");
  TruthBody b;
  b.geometry = std::make_shared<fcl::Sphered>(r);
  b.radius = r;
  b.kind = "sphere";
  return b;
}
TruthBody capsuleBody(double r, double l) {
  nonNegative(r, "capsule radius");
  nonNegative(l, "capsule length");
  TruthBody b;
  b.geometry = std::make_shared<fcl::Capsuled>(r, l);
  b.radius = r + 0.5 * l;
  b.kind = "capsule";
  return b;
}
TruthBody cylinderBody(double r, double l) {
  nonNegative(r, "cylinder radius");
  nonNegative(l, "cylinder length");
  TruthBody b;
  b.geometry = std::make_shared<fcl::Cylinderd>(r, l);
  b.radius = std::hypot(r, 0.5 * l);
  b.kind = "cylinder";
  return b;
}

TruthScene loadTruthScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::FileNotFound, path + ": cannot open scene file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(ErrorCode::UnreadableFile, path + ": not valid JSON: " + e.what());
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  TruthScene s;
  s.a = body(need(j, "a", path, ""), path, dir, "a");
  s.b = body(need(j, "b", path, ""), path, dir, "b");
  if (j.contains("tolerance")) s.tolerance = number(j.at("tolerance"), path, "tolerance");
  return s;
}

}  // namespace cdist::truth
