#pragma once
/// @file robot_disp.hpp
/// DISP of an articulated model between two joint vectors q0, q1 (paper §5): the largest
/// distance that any point of any link travels, i.e. the maximum over the links k of
/// DISP_k(T_k(q0), T_k(q1)), where T_k is link k's pose from forward kinematics and DISP_k the
/// rigid DISP of the link's collision points (cdist::RigidModel, one per link).
///
/// The accelerations of §5: a conservative bound per link from its bounding box (the exact
/// DISP of the box's 8 corners, which is ≥ the link's DISP since the box contains it) or its
/// bounding sphere (‖(R − I) c + t‖ + 2 sin(θ/2) ρ), used to skip ("cull") every link
/// whose bound cannot beat the largest DISP found so far, and an order of visiting the links
/// that finds a large DISP early (far from the base first, or by decreasing bound). Every
/// method returns the same value (to rounding).

#include <cstdint>
#include <vector>

#include <cdist/disp.hpp>
#include <cdist/robot/robot_model.hpp>

namespace cdist::robot {

/// How an articulated DISP query is answered.
enum class RobotDispMethod {
  Auto,   ///< Cull with the default options
  Brute,  ///< every vertex of every link (the reference)
  Hull,   ///< every link's convex-hull scan, no culling (the paper's t_ch)
  Cull,   ///< link culling with per-link bounds (the paper's t_cull), exact method per link
};

/// In which order Cull visits the links.
enum class CullOrder {
  ByBound,    ///< all bounds first, then links by decreasing bound, stopping at the first that cannot win
  FarFirst,   ///< links farthest from the base (most joints between) first — the paper's order
  BaseFirst,  ///< links nearest the base first (the worst order, for comparison)
};

/// Which bounding volume Cull uses.
enum class CullBound {
  Box,        ///< an oriented bounding box per link (the smaller of the link-frame and principal-axes boxes)
  Sphere,     ///< a bounding sphere per link
  SphereBox,  ///< the sphere's bound to order and stop, then the box's to skip a link before its exact DISP
};

/// Names as used on the command line.
const char* toString(RobotDispMethod method) noexcept;
const char* toString(CullOrder order) noexcept;
const char* toString(CullBound bound) noexcept;
/// Parses "auto", "brute", "hull", "cull". @throws Error InvalidArgument listing the names.
RobotDispMethod parseRobotDispMethod(const std::string& name);

/// Options of Cull.
struct CullOptions {
  CullOrder order = CullOrder::ByBound;  ///< visiting order
  CullBound bound = CullBound::Box;  ///< bounding volume(s) (the fastest in bench/robot: docs/robot_benchmarks.md)
};

/// The answer of one articulated DISP query.
struct RobotDispResult {
  /// The DISP, ≥ 0; +∞ when it exceeds the double range (finite joint values or link
  /// coordinates beyond about 1e154, e.g. a prismatic joint at ±1e308): a status to test for,
  /// which `cdist disp-robot` reports as an error.
  double disp = 0.0;
  int link = -1;              ///< index into RobotModel::links() of a link realising it, the first in that order on a tie
  std::uint32_t vertex = 0;   ///< index into that link's points of a vertex realising it
  int links_evaluated = 0;    ///< links whose exact DISP was computed (the rest were culled)
};

/// An articulated model preprocessed for DISP queries. Immutable; const members may be
/// called from many threads at once, each with its own Workspace.
class RobotDisp {
 public:
  /// Preprocesses every link that has collision geometry (hull, SSV tree, bounding volumes);
  /// links without are ignored.
  /// @throws Error InvalidModel if no link has collision geometry (every DISP would be 0);
  ///         a link's rigid-model error (e.g. a vertex beyond 1e150), prefixed with the model's
  ///         source and the link's name.
  explicit RobotDisp(RobotModel model, const RigidModelOptions& options = {});

  /// Per-query scratch memory (link poses, bounds), so that queries do not allocate. Sized for
  /// the model of the RobotDisp that made it (makeWorkspace); one thread at a time.
  struct Workspace {
    std::vector<Pose> poses0, poses1;
    std::vector<double> bounds;
    std::vector<int> order;
  };
  /// A workspace sized for this model.
  Workspace makeWorkspace() const;

  /// DISP between two joint vectors, without checking them and without allocating.
  /// @param[in] q0, q1  joint vectors of model().jointVectorSize() values
  /// @param[in,out] ws  scratch from makeWorkspace()
  RobotDispResult disp(const double* q0, const double* q1, Workspace& ws, RobotDispMethod method = RobotDispMethod::Auto,
                       const CullOptions& cull = {}) const;
  /// DISP between two joint vectors, checked (length, finiteness). Allocates a workspace.
  /// @throws Error as RobotModel::checkJointVector.
  RobotDispResult disp(const std::vector<double>& q0, const std::vector<double>& q1,
                       RobotDispMethod method = RobotDispMethod::Auto, const CullOptions& cull = {}) const;
  /// DISP between two sets of link poses (from forwardKinematics), e.g. when the caller has them.
  RobotDispResult dispAtPoses(const Pose* poses0, const Pose* poses1, Workspace& ws,
                              RobotDispMethod method = RobotDispMethod::Auto, const CullOptions& cull = {}) const;

  /// The robot.
  const RobotModel& model() const { return model_; }
  /// Whether link k has collision geometry (and so a RigidModel).
  bool hasGeometry(int link) const { return link_model_[static_cast<std::size_t>(link)] >= 0; }
  /// The rigid model of link k (only if hasGeometry(k)).
  const RigidModel& linkModel(int link) const {
    return rigid_[static_cast<std::size_t>(link_model_[static_cast<std::size_t>(link)])];
  }
  /// Total convex-hull vertices over all links.
  std::size_t hullVertices() const;
  /// Total collision triangles over all links.
  std::size_t triangles() const;

 private:
  struct LinkBound {
    int link;
    Vec3 corners[8];   // bounding box corners, link frame
    Vec3 box_centre;   // the box as centre ± half_axes[0] ± half_axes[1] ± half_axes[2]
    Vec3 half_axes[3];
    Vec3 centre;       // bounding sphere, link frame
    double radius;
  };
  RobotModel model_;
  std::vector<RigidModel> rigid_;
  std::vector<int> link_model_;     // link → index into rigid_ / bounds_, or -1
  std::vector<LinkBound> bounds_;   // one per link with geometry
  std::vector<int> far_first_, base_first_;  // indices into bounds_

  double bound(const LinkBound& b, const Pose& p0, const Pose& p1, CullBound kind) const;
  static double boxBound(const LinkBound& b, const Mat3& M, const Vec3& t);
};

}  // namespace cdist::robot
