// Reading URDF: a scan of the XML (TinyXML, which urdfdom itself uses) for the file order of
// the joints, line numbers and the structural checks; urdfdom for the values; then the
// collision geometry of every link.
#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>
#include <cdist/text_file.hpp>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "link_geometry.hpp"
#include "xml_nesting.hpp"

namespace cdist::robot {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(ErrorCode code, const std::string& message) { throw Error(code, message); }

std::string formatVector(const Vec3& v) {
  return "(" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) + ")";
}

// What the XML scan finds about one joint.
struct ScannedJoint {
  std::string name, type, parent, child;
  int line = 0;
  int limit_line = 0;        // of its <limit>, 0 if none
  bool explicit_limits = false;  // <limit> gives both lower and upper
};

struct Scan {
  std::vector<std::string> links;
  std::map<std::string, int> link_line;
  std::map<std::string, std::vector<int>> collision_lines;  // per link: its <collision> elements
  std::vector<ScannedJoint> joints;
};

std::string attribute(const TiXmlElement* e, const char* name) {
  const char* value = e ? e->Attribute(name) : nullptr;
  return value ? value : "";
}

JointType parseJointType(const ScannedJoint& j, const std::string& where) {
  static const std::map<std::string, JointType> types = {
      {"fixed", JointType::Fixed},         {"revolute", JointType::Revolute}, {"continuous", JointType::Continuous},
      {"prismatic", JointType::Prismatic}, {"floating", JointType::Floating}, {"planar", JointType::Planar}};
  const auto it = types.find(j.type);
  if (it == types.end())
    fail(ErrorCode::InvalidModel, where + ":" + std::to_string(j.line) + ": joint '" + j.name + "' has unknown type '" +
                                      j.type + "' (expected revolute, continuous, prismatic, fixed, floating or planar)");
  return it->second;
}

Scan scanXml(const std::string& xml, const std::string& where) {
  detail::checkXmlNesting(xml, where);
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error())
    fail(ErrorCode::UnreadableFile, detail::xmlParseError(where, doc.ErrorRow(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(ErrorCode::UnreadableFile, where + ": no <robot> element (is this a URDF file?)");
  if (const TiXmlElement* second = robot->NextSiblingElement("robot"))
    fail(ErrorCode::InvalidModel, where + ":" + std::to_string(second->Row()) + ": a second <robot> element");
  Scan scan;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    const std::string at = where + ":" + std::to_string(e->Row());
    if (tag == "link") {
      const std::string name = attribute(e, "name");
      if (name.empty()) fail(ErrorCode::InvalidModel, at + ": a <link> has no name");
      if (!scan.link_line.emplace(name, e->Row()).second)
        fail(ErrorCode::InvalidModel, at + ": a second link named '" + name + "'");
      scan.links.push_back(name);
      std::vector<int>& lines = scan.collision_lines[name];
      for (const TiXmlElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision"))
        lines.push_back(c->Row());
    } else if (tag == "joint") {
      ScannedJoint j;
      j.name = attribute(e, "name");
      j.type = attribute(e, "type");
      j.line = e->Row();
      j.parent = attribute(e->FirstChildElement("parent"), "link");
      j.child = attribute(e->FirstChildElement("child"), "link");
      for (const char* only : {"parent", "child", "limit"}) {
        const TiXmlElement* first = e->FirstChildElement(only);
        if (const TiXmlElement* second = first ? first->NextSiblingElement(only) : nullptr)
          fail(ErrorCode::InvalidModel, where + ":" + std::to_string(second->Row()) + ": joint '" + j.name +
                                            "' has a second <" + only + ">");
      }
      if (const TiXmlElement* limit = e->FirstChildElement("limit")) {
        j.limit_line = limit->Row();
        j.explicit_limits = limit->Attribute("lower") && limit->Attribute("upper");
      }
      if (j.name.empty()) fail(ErrorCode::InvalidModel, at + ": a <joint> has no name");
      if (j.type.empty()) fail(ErrorCode::InvalidModel, at + ": joint '" + j.name + "' has no type");
      if (j.parent.empty() || j.child.empty())
        fail(ErrorCode::InvalidModel, at + ": joint '" + j.name + "' lacks <parent link=...> or <child link=...>");
      scan.joints.push_back(j);
    }
  }
  for (const auto& j : scan.joints) {
    parseJointType(j, where);
    for (const std::string* l : {&j.parent, &j.child})
      if (!scan.link_line.count(*l))
        fail(ErrorCode::InvalidModel, where + ":" + std::to_string(j.line) + ": joint '" + j.name +
                                          "' refers to link '" + *l + "', which is not defined");
  }
  return scan;
}

// Collects urdfdom's error messages (which it prints through console_bridge) for our own.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

// ":LINE" of the joint or link that urdfdom's message names ("... for joint [j]", "... for
// Link [b]"; its messages carry no line numbers), or "" when it names none the scan knows.
std::string lineNamedIn(const std::string& message, const Scan& scan) {
  for (const char* kind : {"joint [", "Joint [", "link [", "Link ["}) {
    const std::size_t at = message.find(kind);
    if (at == std::string::npos) continue;
    const std::size_t begin = at + std::strlen(kind), end = message.find(']', begin);
    if (end == std::string::npos) continue;
    const std::string name = message.substr(begin, end - begin);
    if (kind[0] == 'j' || kind[0] == 'J') {
      for (const ScannedJoint& j : scan.joints)
        if (j.name == name) return ":" + std::to_string(j.line);
    } else if (const auto link = scan.link_line.find(name); link != scan.link_line.end()) {
      return ":" + std::to_string(link->second);
    }
  }
  return "";
}

// urdfdom's model of the file; `messages` receives what it logged (it logs, and drops, a
// <collision> whose geometry or origin it cannot read, and still returns a model).
urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, const std::string& where, const Scan& scan,
                                               std::string& messages) {
  static std::mutex mutex;  // console_bridge's handler is global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.messages += std::string(capture.messages.empty() ? "" : "; ") + e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  messages = capture.messages;
  if (!model)
    fail(ErrorCode::UnreadableFile, where + lineNamedIn(capture.messages, scan) + ": urdfdom rejects the file: " +
                                        (capture.messages.empty() ? "no reason given" : capture.messages));
  return model;
}

Pose toPose(const urdf::Pose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  pose.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return pose;
}

void addCollision(const urdf::Collision& c, const std::string& link, const std::string& urdf_path,
                  const UrdfOptions& options, Link& out) {
  if (!c.geometry) fail(ErrorCode::InvalidModel, urdf_path + ": a collision element of link '" + link + "' has no geometry");
  CollisionShape shape;
  shape.origin = toPose(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      shape.type = ShapeType::Box;
      shape.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& y = static_cast<const urdf::Cylinder&>(*c.geometry);
      shape.type = ShapeType::Cylinder;
      shape.size = Vec3(y.radius, y.length, 0);
      break;
    }
    case urdf::Geometry::SPHERE:
      shape.type = ShapeType::Sphere;
      shape.size = Vec3(static_cast<const urdf::Sphere&>(*c.geometry).radius, 0, 0);
      break;
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*c.geometry);
      std::string file;
      try {
        file = resolveMeshPath(m.filename, urdf_path, options);
      } catch (const Error& e) {
        fail(e.code(), std::string(e.what()) + " (collision mesh of link '" + link + "')");
      }
      const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
      if (!(scale.cwiseAbs().minCoeff() > 0) || !scale.allFinite())
        fail(ErrorCode::InvalidModel, urdf_path + ": the collision mesh of link '" + link + "' has scale " +
                                          formatVector(scale) + " (every factor must be non-zero and finite)");
      detail::ElementPoints element = detail::loadMeshPoints(file, scale);
      shape.type = ShapeType::Mesh;
      shape.mesh.vertices = std::move(element.points);
      shape.mesh.triangles = std::move(element.faces);
      break;
    }
  }
  if (shape.type != ShapeType::Mesh && !(shape.size.minCoeff() >= 0))
    fail(ErrorCode::InvalidModel, urdf_path + ": a collision " +
                                      std::string(shape.type == ShapeType::Box ? "box" : shape.type == ShapeType::Sphere ? "sphere" : "cylinder") +
                                      " of link '" + link + "' has a negative or non-finite size " + formatVector(shape.size));
  const std::size_t first = out.points.size();
  addCollisionShape(out, std::move(shape), urdf_path + ": a collision element of link '" + link + "'");
  for (std::size_t i = first; i < out.points.size(); ++i)
    if (!out.points[i].allFinite())
      fail(ErrorCode::NonFiniteValue, urdf_path + ": link '" + link + "' has a non-finite collision point");
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::string resolveMeshPath(const std::string& uri, const std::string& urdf_path, const UrdfOptions& options) {
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  std::vector<fs::path> candidates;
  const std::string package = "package://", file = "file://";
  if (uri.rfind(package, 0) == 0) {
    const std::string rest_all = uri.substr(package.size());
    const auto slash = rest_all.find('/');
    const std::string name = rest_all.substr(0, slash);
    const std::string rest = slash == std::string::npos ? "" : rest_all.substr(slash + 1);
    if (name.empty()) fail(ErrorCode::InvalidModel, urdf_path + ": mesh URI '" + uri + "' names no package");
    if (auto it = options.packages.find(name); it != options.packages.end()) candidates.push_back(fs::path(it->second) / rest);
    if (const char* env = std::getenv("CDIST_PACKAGE_PATH"); options.use_environment && env) {
      std::stringstream folders(env);
      for (std::string f; std::getline(folders, f, ':');) {
        if (f.empty()) continue;
        candidates.push_back(fs::path(f) / name / rest);
        // The folder may be the package itself: its last component is NAME ("…/NAME/" too,
        // whose filename() is empty).
        fs::path folder = fs::path(f).lexically_normal();
        if (folder.filename().empty()) folder = folder.parent_path();
        if (folder.filename() == name) candidates.push_back(fs::path(f) / rest);
      }
    }
    const fs::path above = (urdf_dir.empty() ? fs::path(".") : urdf_dir).parent_path();
    candidates.push_back((above.empty() ? fs::path(".") : above) / rest);
    candidates.push_back((above.empty() ? fs::path("..") : above.parent_path()) / name / rest);
  } else if (uri.rfind(file, 0) == 0) {
    candidates.push_back(fs::path(uri.substr(file.size())));
  } else {
    const fs::path p(uri);
    candidates.push_back(p.is_absolute() ? p : urdf_dir / p);
  }
  for (const auto& c : candidates)
    if (isFile(c)) return c.lexically_normal().string();
  std::string tried;
  bool directory = false;  // a candidate exists, but as a folder: say so rather than "not found"
  for (const auto& c : candidates) {
    tried += (tried.empty() ? "" : ", ") + c.lexically_normal().string();
    std::error_code ec;
    directory = directory || fs::is_directory(c, ec);
  }
  fail(ErrorCode::FileNotFound, urdf_path + ": mesh '" + uri + (directory ? "' is a directory, not a file (tried " : "' not found (tried ") + tried +
                                    (uri.rfind(package, 0) == 0 ? "; use --package NAME=DIR or CDIST_PACKAGE_PATH" : "") + ")");
}

RobotModel loadUrdf(const std::string& path, const UrdfOptions& options) {
  return loadUrdfString(readTextFile(path, "URDF file"), path, options);
}

RobotModel loadUrdfString(const std::string& xml, const std::string& path, const UrdfOptions& options) {
  const Scan scan = scanXml(xml, path);

  // Structure first (clear messages for cycles, several roots, ...), before urdfdom, whose
  // own messages about these are terse.
  std::map<std::string, int> link_index;
  std::vector<Link> links(scan.links.size());
  for (std::size_t i = 0; i < scan.links.size(); ++i) links[i].name = scan.links[i], link_index[scan.links[i]] = int(i);
  std::vector<Joint> joints(scan.joints.size());
  std::map<std::string, int> joint_index;
  for (std::size_t j = 0; j < scan.joints.size(); ++j) {
    const ScannedJoint& s = scan.joints[j];
    joints[j].name = s.name;
    joints[j].type = parseJointType(s, path);
    joints[j].parent_link = link_index[s.parent];
    joints[j].child_link = link_index[s.child];
    if (!joint_index.emplace(s.name, int(j)).second)
      fail(ErrorCode::InvalidModel, path + ":" + std::to_string(s.line) + ": a second joint named '" + s.name + "'");
  }
  RobotModel(links, joints, path);  // throws on a structural error

  std::string urdfdom_messages;
  const urdf::ModelInterfaceSharedPtr model = parseWithUrdfdom(xml, path, scan, urdfdom_messages);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const urdf::JointConstSharedPtr u = model->getJoint(joints[j].name);
    const std::string at = path + ":" + std::to_string(scan.joints[j].line) + ": joint '" + joints[j].name + "'";
    if (!u) fail(ErrorCode::UnreadableFile, at + " was not read by urdfdom");
    joints[j].origin = toPose(u->parent_to_joint_origin_transform);
    joints[j].axis = Vec3(u->axis.x, u->axis.y, u->axis.z);
    if (joints[j].type == JointType::Planar && joints[j].axis.squaredNorm() == 0) joints[j].axis = Vec3::UnitZ();
    // Limits: lower < upper; lower = upper locks the joint when both are written (URDF's
    // defaults are 0 and 0, which older files leave out to mean "no limits"); lower > upper
    // is an error.
    const bool limited = joints[j].type == JointType::Revolute || joints[j].type == JointType::Prismatic;
    if (u->limits && limited) {
      const double lower = u->limits->lower, upper = u->limits->upper;
      if (lower > upper || std::isnan(lower) || std::isnan(upper))
        fail(ErrorCode::InvalidModel, path + ":" + std::to_string(scan.joints[j].limit_line) + ": joint '" + joints[j].name +
                                          "' has limits lower " + formatNumber(lower) + " > upper " + formatNumber(upper));
      if (lower < upper || scan.joints[j].explicit_limits) joints[j].lower = lower, joints[j].upper = upper;
    }
    if (u->mimic && joints[j].type != JointType::Fixed) {
      const auto it = joint_index.find(u->mimic->joint_name);
      if (it == joint_index.end())
        fail(ErrorCode::InvalidModel, at + " mimics joint '" + u->mimic->joint_name + "', which is not defined");
      joints[j].mimic_of = it->second;
      joints[j].mimic_multiplier = u->mimic->multiplier;
      joints[j].mimic_offset = u->mimic->offset;
    }
  }
  for (auto& link : links) {
    const urdf::LinkConstSharedPtr u = model->getLink(link.name);
    if (!u) fail(ErrorCode::UnreadableFile, path + ": link '" + link.name + "' was not read by urdfdom");
    // urdfdom drops a <collision> it cannot read (and logs why): a robot missing geometry
    // would be checked as if that part were not there.
    const std::vector<int>& lines = scan.collision_lines.at(link.name);
    std::size_t read = 0;
    for (const auto& c : u->collision_array) read += c != nullptr;
    if (read < lines.size())
      fail(ErrorCode::InvalidModel, path + ":" + std::to_string(lines[read < lines.size() ? read : 0]) + ": link '" + link.name +
                                        "': " + std::to_string(lines.size() - read) + " of its " + std::to_string(lines.size()) +
                                        " <collision> elements could not be read" +
                                        (urdfdom_messages.empty() ? std::string() : " (urdfdom: " + urdfdom_messages + ")"));
    for (const auto& c : u->collision_array)
      if (c) addCollision(*c, link.name, path, options, link);
  }
  return RobotModel(std::move(links), std::move(joints), path);
}

}  // namespace cdist::robot
