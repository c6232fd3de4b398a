// RobotCcd's preprocessing (a CCD body per link element, the checkers of every loop) and the
// checks of the checked query.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <cmath>

#include "impl.hpp"

namespace cdist::ccd {

namespace {

using robot::CollisionShape;
using robot::ShapeType;

Body toBody(const CollisionShape& shape) {
  switch (shape.type) {
    case ShapeType::Box: return Body::box(shape.size);
    case ShapeType::Cylinder: return Body::cylinder(shape.size.x(), shape.size.y());
    case ShapeType::Sphere: return Body::sphere(shape.size.x());
    case ShapeType::Mesh: break;
  }
  return Body::mesh(shape.mesh);
}

}  // namespace

RobotCcd::RobotCcd(robot::RobotModel model, std::vector<Obstacle> environment, const SelfCollisionSetup& self)
    : robot_(std::make_shared<const robot::RobotDisp>(std::move(model))), environment_(std::move(environment)) {
  const robot::RobotModel& m = robot_->model();
  const int n = int(m.links().size());
  shapes_.resize(n);
  for (int k = 0; k < n; ++k) {
    const robot::Link& link = m.links()[k];
    if (link.points.empty()) continue;
    if (link.shapes.empty())
      throw Error(ErrorCode::InvalidModel, m.sourceName() + ": link '" + link.name +
                                               "' has collision points but no collision shapes; CCD needs its "
                                               "triangles or primitives (build links with addCollisionShape)");
    for (std::size_t e = 0; e < link.shapes.size(); ++e) {
      try {
        shapes_[k].push_back(LinkShape{toBody(link.shapes[e]), link.shapes[e].origin});
      } catch (const Error& err) {
        throw Error(ErrorCode::InvalidModel, m.sourceName() + ": link '" + link.name + "', collision element " +
                                                 std::to_string(e + 1) + ": " + err.what());
      }
    }
  }
  if (self.enabled) self_pairs_ = selfCollisionPairs(m, self);
  // Here, naming the obstacle: a query would only say "pose of B".
  for (std::size_t o = 0; o < environment_.size(); ++o) {
    const Obstacle& obstacle = environment_[o];
    const std::string what = "obstacle '" + (obstacle.name.empty() ? std::to_string(o) : obstacle.name) + "' pose";
    requireFinitePose(obstacle.pose, what.c_str());
  }

  auto impl = std::make_shared<Impl>();
  for (const Obstacle& obstacle : environment_) {
    const Body& body = obstacle.body;
    impl->obstacle_balls.push_back({obstacle.pose * body.boundingCenter(), body.boundingRadius(),
                                    detail::PairDistance::reach(body, obstacle.pose)});
  }
  for (int k = n - 1; k >= 0; --k)
    for (std::size_t e = 0; e < shapes_[k].size(); ++e)
      for (std::size_t o = 0; o < environment_.size(); ++o)
        impl->units.emplace_back(k, int(e), -1, int(o), CcdChecker(shapes_[k][e].body, environment_[o].body));
  for (const auto& [a, b] : self_pairs_)  // the deeper link first: it usually moves more
    for (std::size_t e = 0; e < shapes_[b].size(); ++e)
      for (std::size_t f = 0; f < shapes_[a].size(); ++f)
        impl->units.emplace_back(b, int(e), a, int(f), CcdChecker(shapes_[b][e].body, shapes_[a][f].body));
  impl_ = std::move(impl);
}

void RobotCcd::checkSegment(const std::vector<double>& q0, const std::vector<double>& q1, bool check_limits,
                            const std::string& name0, const std::string& name1) const {
  const robot::RobotModel& m = model();
  for (const auto* q : {&q0, &q1}) {
    const std::string& name = q == &q0 ? name0 : name1;
    try {
      m.checkJointVector(q->data(), q->size());
    } catch (const Error& e) {
      throw Error(e.code(), name + ": " + e.what());
    }
    if (check_limits) m.checkJointLimits(q->data(), name);
  }
  // A floating joint's quaternion a + τ (b − a) must stay away from zero (antiparallel ends).
  for (int j : m.actuatedJoints()) {
    const robot::Joint& joint = m.joints()[j];
    if (joint.type != robot::JointType::Floating) continue;
    // Scaled alike (the test is scale-free), so that its squares stay in range.
    double a[4], b[4];
    for (int c = 0; c < 4; ++c) a[c] = q0[joint.value_index + 3 + c], b[c] = q1[joint.value_index + 3 + c];
    detail::scaleQuaternionPair(a, b);
    double aa = 0, ab = 0, bb = 0;
    for (int c = 0; c < 4; ++c) aa += a[c] * a[c], ab += a[c] * b[c], bb += b[c] * b[c];
    const std::string joint_between = m.sourceName() + ": the quaternions of floating joint '" + joint.name +
                                      "' at " + name0 + " and " + name1;
    // The unit ends' interpolation comes closest to zero at its midpoint, √((1 + â·b̂) / 2).
    // (A shorter end whose squares underflow here is more than 1e150 shorter: refused below.)
    if (aa > 0 && bb > 0 && !(0.5 * (1 + ab / (std::sqrt(aa) * std::sqrt(bb))) > 1e-12))
      throw Error(ErrorCode::InvalidArgument,
                  joint_between + " are antiparallel: the interpolated quaternion passes through zero (negate one)");
    // The path a + τ (b − a) itself must stay at least 1e-6 of the longer end away from zero:
    // its rounding is relative to that length, and the bounds and poses along the segment then
    // keep their directions to ~1e-10. Ends pointing alike fail this only when their lengths
    // differ by more than a factor 1e6 (the shorter end is then nearly cancelled out).
    const double dd = aa - 2 * ab + bb;  // ‖b − a‖²
    const double tau = dd > 0 ? std::clamp((aa - ab) / dd, 0.0, 1.0) : 0.0;
    double min_sq = 0;
    for (int c = 0; c < 4; ++c) {
      const double v = a[c] + tau * (b[c] - a[c]);
      min_sq += v * v;
    }
    if (!(min_sq > 1e-12 * std::max(aa, bb)))
      throw Error(ErrorCode::InvalidArgument,
                  joint_between + " differ too much in length: their interpolation comes within 1e-6 of the longer "
                                  "one's length of zero, where it loses precision (give them lengths within a factor "
                                  "1e6, e.g. both unit)");
  }
}

}  // namespace cdist::ccd
