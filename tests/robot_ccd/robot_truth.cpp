// The ground truth and the discrete checker of robot_truth.hpp, on FCL directly.
#include "robot_truth.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace cdist::robot_ccd_test {

namespace {

using robot::JointType;

std::shared_ptr<fcl::CollisionGeometry<double>> bvh(const Mesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
  std::vector<fcl::Vector3<double>> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel();
  model->addSubModel(points, triangles);
  model->endModel();
  return model;
}

std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double s) {
  std::vector<double> q(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) q[i] = a[i] + s * (b[i] - a[i]);
  return q;
}

bool fclCollide(const fcl::CollisionGeometry<double>* a, const Pose& pa, const fcl::CollisionGeometry<double>* b,
                const Pose& pb) {
  fcl::CollisionRequest<double> creq;
  fcl::CollisionResult<double> cres;
  return fcl::collide(a, pa, b, pb, creq, cres) > 0;
}

double fclDistance(const fcl::CollisionGeometry<double>* a, const Pose& pa, const fcl::CollisionGeometry<double>* b,
                   const Pose& pb) {
  fcl::DistanceRequest<double> request(false);
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-12;  // GJK (primitives against meshes) to near rounding
  fcl::DistanceResult<double> result;
  fcl::distance(a, pa, b, pb, request, result);
  if (result.min_distance <= 0) return 0.0;
  // FCL's distance of overlapping triangle models is not always 0; its collision test is.
  if (result.min_distance < 1e-3 && fclCollide(a, pa, b, pb)) return 0.0;
  return result.min_distance;
}

// The distance of two elements' surfaces, or 0 where a solid box holds (part of) the other.
double elementDistance(const fcl::CollisionGeometry<double>* a, const fcl::CollisionGeometry<double>* solid_a,
                       const Pose& pa, const fcl::CollisionGeometry<double>* b,
                       const fcl::CollisionGeometry<double>* solid_b, const Pose& pb) {
  const double d = fclDistance(a, pa, b, pb);
  if (d > 0 && (solid_a || solid_b) && fclCollide(solid_a ? solid_a : a, pa, solid_b ? solid_b : b, pb)) return 0.0;
  return d;
}

// A box's surface as triangles; a flat box (a zero side) without the faces of no area, on
// which FCL's triangle distance returned garbage (6.9e-310).
Mesh boxSurface(const Vec3& size) {
  Mesh m = boxMesh(size), kept;
  kept.vertices = m.vertices;
  for (const auto& t : m.triangles)
    if ((m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm() > 0) kept.triangles.push_back(t);
  return kept.triangles.empty() ? m : kept;
}

}  // namespace

Mesh boxMesh(const Vec3& size) {
  Mesh m;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Two triangles per face; corner index bits are (x, y, z).
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TruthScene::TruthScene(const robot::RobotModel& model, std::vector<TruthObstacle> obstacles) : model_(model) {
  const std::size_t n = model.links().size();
  links_.resize(n);
  radius_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const robot::Link& link = model.links()[k];
    for (const auto& p : link.points) radius_[k] = std::max(radius_[k], p.norm());
    for (const auto& s : link.shapes) {
      Element e;
      e.origin = s.origin;
      switch (s.type) {
        case robot::ShapeType::Mesh: e.geometry = bvh(s.mesh); break;
        case robot::ShapeType::Box:
          e.geometry = bvh(boxSurface(s.size));
          if (s.size.minCoeff() > 0) e.solid = std::make_shared<fcl::Box<double>>(s.size.x(), s.size.y(), s.size.z());
          break;
        case robot::ShapeType::Sphere: e.geometry = std::make_shared<fcl::Sphere<double>>(s.size.x()); break;
        case robot::ShapeType::Cylinder:
          e.geometry = std::make_shared<fcl::Cylinder<double>>(s.size.x(), s.size.y());
          break;
      }
      links_[k].push_back(e);
    }
  }
  for (auto& o : obstacles) {
    obstacles_.push_back(bvh(o.mesh));
    obstacle_poses_.push_back(o.pose);
  }
}

double TruthScene::distance(const std::vector<double>& q, int link, int other) const {
  const std::vector<Pose> poses = model_.forwardKinematics(q);
  double best = std::numeric_limits<double>::infinity();
  for (const Element& e : links_[link]) {
    const Pose pa = poses[link] * e.origin;
    if (other >= 0) {
      for (const Element& f : links_[other])
        best = std::min(best, elementDistance(e.geometry.get(), e.solid.get(), pa, f.geometry.get(), f.solid.get(),
                                              poses[other] * f.origin));
    } else {
      for (std::size_t o = 0; o < obstacles_.size(); ++o)
        best = std::min(best, elementDistance(e.geometry.get(), e.solid.get(), pa, obstacles_[o].get(), nullptr,
                                              obstacle_poses_[o]));
    }
  }
  return best;
}

bool TruthScene::collides(const std::vector<double>& q) const {
  const std::vector<Pose> poses = model_.forwardKinematics(q);
  for (std::size_t k = 0; k < links_.size(); ++k)
    for (const Element& e : links_[k])
      for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        fcl::CollisionRequest<double> request;
        fcl::CollisionResult<double> result;
        if (fcl::collide(e.geometry.get(), poses[k] * e.origin, obstacles_[o].get(), obstacle_poses_[o], request,
                         result) > 0)
          return true;
      }
  return false;
}

double TruthScene::speedBound(const std::vector<double>& q0, const std::vector<double>& q1, int link) const {
  // The joints from the root to the link, root first.
  std::vector<int> path;
  for (int k = link; model_.links()[k].parent_joint >= 0; k = model_.joints()[model_.links()[k].parent_joint].parent_link)
    path.push_back(model_.links()[k].parent_joint);
  std::reverse(path.begin(), path.end());
  auto rate = [&](const robot::Joint& j) {
    const robot::Joint& source = j.mimic_of >= 0 ? model_.joints()[j.mimic_of] : j;
    return std::abs((j.mimic_of >= 0 ? j.mimic_multiplier : 1.0) * (q1[source.value_index] - q0[source.value_index]));
  };
  // A joint's motion maps a point p of its child frame to R(τ) p + t(τ) (robot_model.cpp), so
  // the point moves at most |dt/dτ| + ω |p|, ω the rotation's angular speed; |p| ≤ the reach
  // of the link's points from the joint's frame over the segment.
  auto norm2 = [](double x, double y) { return std::sqrt(x * x + y * y); };
  auto translationAtEnds = [&](const robot::Joint& a) {  // max |t| over the segment: |t| is convex in τ
    const double* u = q0.data() + a.value_index;
    const double* v = q1.data() + a.value_index;
    if (a.type == JointType::Planar) return std::max(norm2(u[0], u[1]), norm2(v[0], v[1]));
    return std::max(Vec3(u[0], u[1], u[2]).norm(), Vec3(v[0], v[1], v[2]).norm());
  };
  double speed = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const robot::Joint& j = model_.joints()[path[i]];
    if (j.type == JointType::Fixed) continue;
    if (j.type == JointType::Prismatic) {
      speed += rate(j);
      continue;
    }
    double omega = 0;  // the joint's angular speed, constant or a bound over the segment
    const double* u = q0.data() + j.value_index;
    const double* v = q1.data() + j.value_index;
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Continuous: omega = rate(j); break;
      case JointType::Planar:
        speed += norm2(v[0] - u[0], v[1] - u[1]);
        omega = std::abs(v[2] - u[2]);
        break;
      case JointType::Floating: {
        speed += Vec3(v[0] - u[0], v[1] - u[1], v[2] - u[2]).norm();
        // q(τ) = a + τ (b − a) in R⁴, normalised: the unit quaternion moves at most at
        // |b − a| / |q(τ)|, the rotation at twice that; |q(τ)| ≥ the distance of 0 to the segment.
        const Eigen::Vector4d a(u[3], u[4], u[5], u[6]), b(v[3], v[4], v[5], v[6]);
        const Eigen::Vector4d d = b - a;
        const double s = d.squaredNorm() > 0 ? std::clamp(-a.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        const double closest = (a + s * d).norm();
        if (!(closest > 1e-12)) throw std::invalid_argument("ground truth: a floating joint's quaternion passes near zero");
        omega = 2 * d.norm() / closest;
        break;
      }
      default: throw std::invalid_argument("ground truth: unknown joint type");
    }
    // Distance of link points to joint j's origin, in any configuration of the segment.
    double reach = radius_[link];
    for (std::size_t after = i + 1; after < path.size(); ++after) {
      const robot::Joint& a = model_.joints()[path[after]];
      reach += a.origin.translation().norm();
      if (a.type == JointType::Prismatic) {
        const robot::Joint& s = a.mimic_of >= 0 ? model_.joints()[a.mimic_of] : a;
        const double m = a.mimic_of >= 0 ? a.mimic_multiplier : 1.0;
        reach += std::max(std::abs(m * q0[s.value_index] + a.mimic_offset), std::abs(m * q1[s.value_index] + a.mimic_offset));
      }
      if (a.type == JointType::Planar || a.type == JointType::Floating) reach += translationAtEnds(a);
    }
    speed += omega * reach;
  }
  return speed;
}

TruthAnswer TruthScene::firstTouch(const std::vector<double>& q0, const std::vector<double>& q1, double touch,
                                   const std::vector<std::pair<int, int>>& pairs) const {
  TruthAnswer answer;
  answer.min_lower = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, int>> units;
  for (std::size_t k = 0; k < links_.size(); ++k)
    if (!links_[k].empty() && !obstacles_.empty()) units.emplace_back(int(k), -1);
  units.insert(units.end(), pairs.begin(), pairs.end());
  for (const auto& [link, other] : units) {
    const double L = speedBound(q0, q1, link) + (other >= 0 ? speedBound(q0, q1, other) : 0.0);
    const double h_min = touch / (10 * std::max(L, 1e-300));
    const double end = answer.touches ? answer.first : 1.0;
    auto d = [&](double s) {
      ++answer.samples;
      if (answer.samples > 2000000) throw std::runtime_error("ground truth: sample budget exhausted");
      return distance(lerp(q0, q1, s), link, other);
    };
    double hit = -1, safe = end;
    double lowest = std::numeric_limits<double>::infinity();
    // Left-first bisection; returns true when a time with distance ≤ 1.05 touch is found.
    std::function<bool(double, double, double, double)> search = [&](double a, double da, double b, double db) {
      // FCL's exact triangle distances are rounded; 1e-9 covers that (and GJK on primitives).
      const double lower = 0.5 * (da + db - L * (b - a)) - 1e-9;
      if (lower > touch) {
        lowest = std::min(lowest, lower);
        return false;
      }
      if (b - a <= h_min) {
        hit = da <= 1.05 * touch ? a : b;
        safe = a;
        return true;
      }
      const double m = 0.5 * (a + b), dm = d(m);
      return search(a, da, m, dm) || search(m, dm, b, db);
    };
    const double d0 = d(0.0);
    if (d0 <= touch) {
      hit = 0, safe = 0;
    } else {
      const int coarse = 16;
      double a = 0, da = d0;
      for (int i = 1; i <= coarse && hit < 0; ++i) {
        const double b = end * i / coarse, db = d(b);
        if (search(a, da, b, db)) break;
        a = b, da = db;
      }
    }
    answer.min_lower = std::min(answer.min_lower, lowest);
    if (hit >= 0 && (!answer.touches || hit < answer.first)) {
      answer.touches = true;
      answer.first = hit;
      answer.safe_until = safe;
      answer.link = link;
    }
  }
  return answer;
}

bool TruthScene::discreteCollides(const std::vector<double>& q0, const std::vector<double>& q1, int steps) const {
  for (int i = 0; i <= steps; ++i)
    if (collides(lerp(q0, q1, double(i) / steps))) return true;
  return false;
}

}  // namespace cdist::robot_ccd_test
