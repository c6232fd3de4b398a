#pragma once
// An independent ground truth for robot CCD, and the discrete checker planners use.
//
// Both work on FCL objects built here from the model's collision shapes (meshes and boxes as
// FCL triangle models, spheres and cylinders as FCL primitives) and obstacles given as
// triangle meshes; neither uses cdist's CCD layer or its joint-space bounds.
//
// Ground truth: for a link k, every point's speed along q(τ) = q0 + τ (q1 − q0) is at most
//   L_k = Σ_{moving joints j before k} (|Δt_j| + ω_j · R_jk),
// a joint mapping a point p of its child frame to R(τ) p + t(τ): Δt_j its translation's change
// (prismatic, planar, floating), ω_j a bound on its angular speed (revolute: |Δq_j|; planar:
// |Δyaw|; floating, the normalised lerp of the quaternion ends a, b: 2 |b − a| / min |q(τ)|),
// and R_jk a bound on the distance of link k's points to joint j's origin over the segment:
// the lengths of the joint origins and translations between j and k plus link k's radius
// (triangle inequality).
// So a distance d(τ) (link to obstacles, or two links: L_a + L_b) is L-Lipschitz, and on
// [τa, τb] it stays ≥ (d(τa) + d(τb) − L (τb − τa)) / 2. The truth bisects from a coarse
// sampling until each interval is certified above `touch` or shrinks below touch / (10 L),
// left first, so it finds the first time the distance falls to about `touch`.
#include <cdist/mesh.hpp>
#include <cdist/robot/robot_model.hpp>

#include <fcl/geometry/collision_geometry.h>

#include <memory>
#include <vector>

namespace cdist::robot_ccd_test {

/// A static obstacle as a triangle mesh at a pose.
struct TruthObstacle {
  Mesh mesh;
  Pose pose = Pose::Identity();
};

/// The 12 triangles of a box of full sides `size`, centred.
Mesh boxMesh(const Vec3& size);

/// The answer of the ground truth for one edge.
struct TruthAnswer {
  bool touches = false;  ///< some checked distance falls to ≤ ~1.05 touch on [0, 1]
  double first = 1.0;    ///< touches: a time at which the distance is ≤ 1.05 touch (the first found)
  double safe_until = 1.0;  ///< the distance is certified > touch on [0, safe_until]
  /// Certified lower bound on the smallest distance over [0, safe_until] (of every checked link).
  double min_lower = 0.0;
  int link = -1;         ///< touches: the link
  int samples = 0;       ///< distance evaluations used
};

/// FCL objects of a robot and an environment.
class TruthScene {
 public:
  /// @param[in] model      the robot (links need shapes)
  /// @param[in] obstacles  the environment
  TruthScene(const robot::RobotModel& model, std::vector<TruthObstacle> obstacles);

  /// Smallest distance (FCL; 0 when FCL reports a collision) of link k to the obstacles
  /// (other < 0) or to link `other`, with the links placed by FK at q.
  double distance(const std::vector<double>& q, int link, int other = -1) const;

  /// Whether any link collides with any obstacle (FCL's discrete collision) at q.
  bool collides(const std::vector<double>& q) const;

  /// The speed bound L_k of link k along the segment (see the file comment).
  double speedBound(const std::vector<double>& q0, const std::vector<double>& q1, int link) const;

  /// Ground truth of the edge for the links with geometry against the environment, and the
  /// listed link pairs. @param[in] touch the distance that counts as contact
  TruthAnswer firstTouch(const std::vector<double>& q0, const std::vector<double>& q1, double touch,
                         const std::vector<std::pair<int, int>>& pairs = {}) const;

  /// The discrete checker: collision at any of τ = i / steps, i = 0..steps.
  bool discreteCollides(const std::vector<double>& q0, const std::vector<double>& q1, int steps) const;

  const robot::RobotModel& model() const { return model_; }

 private:
  struct Element {
    std::shared_ptr<fcl::CollisionGeometry<double>> geometry;  // what distances are measured on
    // A box is a solid in cdist: FCL's box primitive, asked whether it collides once the
    // surfaces are apart (an element inside another link's box is in contact). Null otherwise.
    std::shared_ptr<fcl::CollisionGeometry<double>> solid;
    Pose origin;
  };
  const robot::RobotModel& model_;
  std::vector<std::vector<Element>> links_;
  std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>> obstacles_;
  std::vector<Pose> obstacle_poses_;
  std::vector<double> radius_;  // per link: largest ‖p‖ of its points in the link frame
};

}  // namespace cdist::robot_ccd_test
