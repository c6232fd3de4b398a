// RobotModel: checking the tree of links and joints, ordering it parent before child,
// resolving mimic joints, and forward kinematics.
#include <cdist/error.hpp>
#include <cdist/robot/robot_model.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace cdist::robot {

const char* toString(JointType type) noexcept {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Floating: return "floating";
    case JointType::Planar: return "planar";
  }
  return "unknown";
}

int jointValueCount(JointType type) noexcept {
  switch (type) {
    case JointType::Fixed: return 0;
    case JointType::Floating: return 7;
    case JointType::Planar: return 3;
    default: return 1;
  }
}

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& message) {
  throw Error(ErrorCode::InvalidModel, what + ": " + message);
}

bool isScalar(JointType type) { return jointValueCount(type) == 1; }

// An in-plane unit vector for the plane normal to n: the frame's x axis projected onto the
// plane (the URDF convention for the default axis z), or y when x is (nearly) along n.
Vec3 planeDirection(const Vec3& n) {
  Vec3 u = Vec3::UnitX() - n * n.x();
  if (u.norm() < 1e-6) u = Vec3::UnitY() - n * n.y();
  return u.normalized();
}

}  // namespace

RobotModel::RobotModel(std::vector<Link> links, std::vector<Joint> joints, const std::string& what) : what_(what) {
  if (links.empty()) fail(what, "the model has no links");
  std::map<std::string, int> link_by_name, joint_by_name;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (!link_by_name.emplace(links[i].name, int(i)).second) fail(what, "two links are named '" + links[i].name + "'");
    links[i].parent_joint = -1;
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    Joint& joint = joints[j];
    if (!joint_by_name.emplace(joint.name, int(j)).second) fail(what, "two joints are named '" + joint.name + "'");
    const int n = int(links.size());
    if (joint.parent_link < 0 || joint.parent_link >= n || joint.child_link < 0 || joint.child_link >= n)
      fail(what, "joint '" + joint.name + "' refers to a link that does not exist");
    if (joint.parent_link == joint.child_link)
      fail(what, "joint '" + joint.name + "' connects link '" + links[joint.child_link].name + "' to itself");
    Link& child = links[joint.child_link];
    if (child.parent_joint >= 0)
      fail(what, "link '" + child.name + "' is the child of two joints, '" + joints[child.parent_joint].name +
                     "' and '" + joint.name + "' (a robot is a tree; closed chains are not supported)");
    child.parent_joint = int(j);
    if (!joint.origin.matrix().allFinite()) fail(what, "joint '" + joint.name + "' has a non-finite origin");
    // NaN limits let every value pass checkJointLimits; crossed ones refuse every value.
    if (std::isnan(joint.lower) || std::isnan(joint.upper))
      fail(what, "joint '" + joint.name + "' has a NaN limit");
    if (joint.lower > joint.upper)
      fail(what, "joint '" + joint.name + "' has its lower limit " + formatNumber(joint.lower) + " above its upper limit " +
                     formatNumber(joint.upper));
    if (joint.type != JointType::Fixed && joint.type != JointType::Floating) {
      const double norm = joint.axis.norm();
      if (!std::isfinite(norm) || norm < 1e-12)
        fail(what, "joint '" + joint.name + "' has a zero or non-finite axis");
      joint.axis /= norm;
    }
    if (joint.type == JointType::Planar) {
      joint.plane_u = planeDirection(joint.axis);
      joint.plane_v = joint.axis.cross(joint.plane_u);
    }
  }

  // Cycles: following parents from any link must reach a root. Each link is walked once:
  // a walk stops at a link an earlier walk has already traced to a root.
  enum : char { kUnvisited, kOnPath, kReachesRoot };
  std::vector<char> state(links.size(), kUnvisited);
  std::vector<int> path;
  for (std::size_t start = 0; start < links.size(); ++start) {
    path.clear();
    for (int k = int(start); k >= 0 && state[k] != kReachesRoot; k = links[k].parent_joint >= 0 ? joints[links[k].parent_joint].parent_link : -1) {
      if (state[k] == kOnPath) {
        std::string cycle;
        bool in = false;
        for (int p : path) {
          if (p == k) in = true;
          if (in) cycle += "'" + links[p].name + "' → ";
        }
        fail(what, "the links " + cycle + "'" + links[k].name + "' form a cycle (a robot is a tree)");
      }
      state[k] = kOnPath;
      path.push_back(k);
    }
    for (int p : path) state[p] = kReachesRoot;
  }
  std::vector<int> roots;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].parent_joint < 0) roots.push_back(int(i));
  if (roots.size() != 1) {
    std::string names;
    for (std::size_t i = 0; i < roots.size() && i < 5; ++i) names += (i ? ", '" : "'") + links[roots[i]].name + "'";
    fail(what, "the links are not connected: " + std::to_string(roots.size()) + " links have no parent joint (" + names +
                   (roots.size() > 5 ? ", ..." : "") + "); a robot has exactly one root link");
  }

  // Mimic chains, resolved to an actuated one-value joint (indices still into the input order).
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].mimic_of < 0 || joints[j].type == JointType::Fixed) continue;
    if (!isScalar(joints[j].type))
      fail(what, "joint '" + joints[j].name + "' is a " + toString(joints[j].type) + " joint and cannot mimic another");
    double m = joints[j].mimic_multiplier, o = joints[j].mimic_offset;
    int s = joints[j].mimic_of;
    for (std::size_t steps = 0;; ++steps) {
      if (s < 0 || s >= int(joints.size())) fail(what, "joint '" + joints[j].name + "' mimics a joint that does not exist");
      if (steps > joints.size()) fail(what, "the mimic joints starting at '" + joints[j].name + "' form a cycle");
      if (!isScalar(joints[s].type))
        fail(what, "joint '" + joints[j].name + "' mimics '" + joints[s].name + "', a " + toString(joints[s].type) +
                       " joint (only revolute, continuous and prismatic joints can be mimicked)");
      if (joints[s].mimic_of < 0) break;
      o = m * joints[s].mimic_offset + o;  // v_j = m (m_s v + o_s) + o
      m = m * joints[s].mimic_multiplier;
      s = joints[s].mimic_of;
    }
    if (!std::isfinite(m) || !std::isfinite(o)) fail(what, "joint '" + joints[j].name + "' has a non-finite mimic factor");
    joints[j].mimic_multiplier = m, joints[j].mimic_offset = o;
    joints[j].mimic_of = s;
  }

  // Joint-vector layout in the given order.
  std::vector<int> value_index(joints.size(), -1);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].type == JointType::Fixed) joints[j].mimic_of = -1;
    if (joints[j].type == JointType::Fixed || joints[j].mimic_of >= 0) continue;
    value_index[j] = int(dof_);
    dof_ += std::size_t(jointValueCount(joints[j].type));
  }

  // Depth-first order from the root, children in the given joint order.
  std::vector<std::vector<int>> children(links.size());
  for (std::size_t j = 0; j < joints.size(); ++j) children[joints[j].parent_link].push_back(int(j));
  std::vector<int> link_order, joint_order, stack{roots[0]};
  std::vector<int> new_link(links.size(), -1), new_joint(joints.size(), -1);
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    new_link[k] = int(link_order.size());
    link_order.push_back(k);
    if (links[k].parent_joint >= 0) {
      new_joint[links[k].parent_joint] = int(joint_order.size());
      joint_order.push_back(links[k].parent_joint);
    }
    for (auto it = children[k].rbegin(); it != children[k].rend(); ++it) stack.push_back(joints[*it].child_link);
  }
  for (int k : link_order) {
    links_.push_back(std::move(links[k]));
    if (links_.back().parent_joint >= 0) links_.back().parent_joint = new_joint[links_.back().parent_joint];
  }
  for (int j : joint_order) {
    Joint joint = joints[j];
    joint.parent_link = new_link[joint.parent_link];
    joint.child_link = new_link[joint.child_link];
    joint.value_index = value_index[j];
    if (joint.mimic_of >= 0) joint.mimic_of = new_joint[joint.mimic_of];
    joints_.push_back(std::move(joint));
  }
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (value_index[j] >= 0) actuated_.push_back(new_joint[j]);
  // In depth-first order a link's subtree is the links k … subtree_end_[k] − 1.
  std::vector<int> subtree_size(links_.size(), 1);
  for (std::size_t k = links_.size() - 1; k >= 1; --k) subtree_size[joints_[k - 1].parent_link] += subtree_size[k];
  subtree_end_.resize(links_.size());
  for (std::size_t k = 0; k < links_.size(); ++k) subtree_end_[k] = int(k) + subtree_size[k];
}

std::size_t RobotModel::degreesOfFreedom() const {
  std::size_t n = 0;
  for (int j : actuated_) n += joints_[j].type == JointType::Floating ? 6 : std::size_t(jointValueCount(joints_[j].type));
  return n;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t k = 0; k < links_.size(); ++k)
    if (links_[k].name == name) return int(k);
  return -1;
}

void RobotModel::checkJointVector(const double* q, std::size_t size) const {
  if (size != dof_) {
    std::string names;
    for (int j : actuated_) names += (names.empty() ? "" : ", ") + joints_[j].name;
    throw Error(ErrorCode::InvalidArgument, what_ + ": a joint vector has " + std::to_string(size) +
                                                " values but the robot takes " + std::to_string(dof_) + " (" + names + ")");
  }
  for (int j : actuated_) {
    const Joint& joint = joints_[j];
    for (int i = 0; i < jointValueCount(joint.type); ++i)
      if (!std::isfinite(q[joint.value_index + i]))
        throw Error(ErrorCode::NonFiniteValue, what_ + ": the value of joint '" + joint.name + "' is NaN or infinite");
    if (joint.type == JointType::Floating) {
      const double* v = q + joint.value_index;
      if (!(Eigen::Vector4d(v[3], v[4], v[5], v[6]).stableNorm() > 0))
        throw Error(ErrorCode::InvalidArgument, what_ + ": the quaternion of floating joint '" + joint.name + "' is zero");
    }
  }
}

void RobotModel::checkJointLimits(const double* q, const std::string& what) const {
  for (int j : actuated_) {
    const Joint& joint = joints_[j];
    if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic) continue;
    const double v = q[joint.value_index];
    const double lo = joint.lower - 1e-9 * std::max(1.0, std::abs(joint.lower));
    const double hi = joint.upper + 1e-9 * std::max(1.0, std::abs(joint.upper));
    if (v < lo || v > hi) {
      std::ostringstream m;
      m.precision(17);
      m << what_ << ": " << what << ": joint '" << joint.name << "' = " << v << " is outside its limits [" << joint.lower
        << ", " << joint.upper << "]";
      throw Error(ErrorCode::InvalidArgument, m.str());
    }
  }
}

Pose RobotModel::jointMotion(int index, const double* q) const {
  if (index < 0 || static_cast<std::size_t>(index) >= joints_.size())
    throw Error(ErrorCode::InvalidArgument, "joint index " + std::to_string(index) + " is out of range (the robot has " +
                                                std::to_string(joints_.size()) + " joints)");
  const Joint& joint = joints_[index];
  Pose motion = Pose::Identity();
  if (joint.type == JointType::Fixed) return motion;
  if (joint.type == JointType::Floating) {
    const double* v = q + joint.value_index;
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    // Any finite non-zero length (normalized() squares). Zero, where a segment between
    // antipodal quaternions passes (the checked queries refuse those), is no rotation: the
    // identity stands in, so that distances to the joint's origin and the axes after it, all
    // that a segment bound takes at such a point (joint_bound.hpp), stay right.
    q.coeffs() = q.coeffs().isZero(0.0) ? Eigen::Vector4d(0, 0, 0, 1) : unitVector(q.coeffs());
    motion.linear() = q.toRotationMatrix();
    motion.translation() = Vec3(v[0], v[1], v[2]);
    return motion;
  }
  if (joint.type == JointType::Planar) {
    const double* v = q + joint.value_index;
    motion.linear() = Eigen::AngleAxisd(v[2], joint.axis).toRotationMatrix();
    motion.translation() = v[0] * joint.plane_u + v[1] * joint.plane_v;
    return motion;
  }
  const double value = joint.mimic_of >= 0
                           ? joint.mimic_multiplier * q[joints_[joint.mimic_of].value_index] + joint.mimic_offset
                           : q[joint.value_index];
  if (joint.type == JointType::Prismatic)
    motion.translation() = value * joint.axis;
  else
    motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
  return motion;
}

namespace {

// Rotation by `angle` about the unit vector a (Rodrigues).
Mat3 axisRotation(const Vec3& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), C = 1 - c;
  Mat3 R;
  R << c + a.x() * a.x() * C, a.x() * a.y() * C - a.z() * s, a.x() * a.z() * C + a.y() * s,  //
      a.y() * a.x() * C + a.z() * s, c + a.y() * a.y() * C, a.y() * a.z() * C - a.x() * s,   //
      a.z() * a.x() * C - a.y() * s, a.z() * a.y() * C + a.x() * s, c + a.z() * a.z() * C;
  return R;
}

}  // namespace

void RobotModel::placeLink(std::size_t k, const double* q, Pose* poses) const {
  const Joint& joint = joints_[k - 1];
  const Pose& parent = poses[joint.parent_link];
  Pose& pose = poses[k];
  // parent · origin, then the joint's motion; the one-value joints without a Pose product.
  const Mat3 R = parent.linear() * joint.origin.linear();
  const Vec3 t = parent.translation() + parent.linear() * joint.origin.translation();
  switch (joint.type) {
    case JointType::Fixed:
      pose.linear() = R, pose.translation() = t;
      break;
    case JointType::Revolute:
    case JointType::Continuous:
    case JointType::Prismatic: {
      const double value = joint.mimic_of >= 0
                               ? joint.mimic_multiplier * q[joints_[joint.mimic_of].value_index] + joint.mimic_offset
                               : q[joint.value_index];
      if (joint.type == JointType::Prismatic) {
        pose.linear() = R, pose.translation() = t + R * (value * joint.axis);
      } else {
        pose.linear() = R * axisRotation(joint.axis, value), pose.translation() = t;
      }
      break;
    }
    default: {
      const Pose m = jointMotion(int(k - 1), q);
      pose.linear() = R * m.linear(), pose.translation() = t + R * m.translation();
    }
  }
}

void RobotModel::forwardKinematics(const double* q, Pose* poses) const {
  poses[0] = Pose::Identity();
  for (std::size_t k = 1; k < links_.size(); ++k) placeLink(k, q, poses);
}

void RobotModel::forwardKinematics(const double* q, Pose* poses, int link_a, int link_b) const {
  poses[0] = Pose::Identity();
  // The links on the two root paths, in order, each after its parent; a link on neither
  // path skips its whole subtree.
  auto on_path = [&](int k, int link) { return link >= k && link < subtree_end_[std::size_t(k)]; };
  const int last = std::max(link_a, link_b);
  for (int k = 1; k <= last;) {
    if (on_path(k, link_a) || on_path(k, link_b)) {
      placeLink(std::size_t(k), q, poses);
      ++k;
    } else {
      k = subtree_end_[std::size_t(k)];
    }
  }
}

std::vector<Pose> RobotModel::forwardKinematics(const std::vector<double>& q) const {
  checkJointVector(q.data(), q.size());
  std::vector<Pose> poses(links_.size());
  forwardKinematics(q.data(), poses.data());
  return poses;
}

}  // namespace cdist::robot
