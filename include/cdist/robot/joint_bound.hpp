#pragma once
/// @file joint_bound.hpp
/// Bounds on how far the points of each link move while the robot follows a straight segment
/// in joint space, q(τ) = q0 + τ (q1 − q0), τ ∈ [0, 1] (docs/robot.md, "Joint-space segment bounds") — what a
/// conservative-advancement loop needs to step along a planner's roadmap edge.
///
/// For a sub-interval [t, t + Δ], split the motion from q(t) to q(s), s ≤ t + Δ, into single-
/// joint moves taken in order from the base to the tip. When joint j moves, every joint before
/// it has already moved (which carries joint j's axis and link k rigidly and does not change
/// distances to the axis) and every joint after it is still at its value at t, so a point of
/// link k moves on a circle about joint j's axis of radius ≤ η_jk, the largest distance of
/// link k's hull, placed with the joints after j at their values at t, to that axis. By the
/// triangle inequality the point's displacement ‖p(s) − p(t)‖ is at most
///
///     chord(k, Δ)      = Σ_{j ≤ k} 2 sin(min(|Δq_j|, π)/2) η_jk   (revolute, continuous, mimic)
///                                + |Δq_j|                          (prismatic)
///     trajectory(k, Δ) = Σ_{j ≤ k} |Δq_j| η_jk + |Δq_j|           (the same, with arc lengths)
///
/// with Δq_j = Δ (q1_j − q0_j) (a mimic joint moves by its multiplier times its source). Both
/// are non-decreasing in Δ, so they bound the displacement at every s ∈ [t, t + Δ], not only at
/// the end; chord ≤ trajectory always. Planar joints add |Δ(x, y)| plus a rotation term about
/// their axis; floating joints add |Δ(x, y, z)| plus 2 sin(min(φ, π)/2) ρ (trajectory: φ ρ),
/// where φ = 2α bounds the rotation angle of the normalised linear interpolation of the
/// quaternion over the sub-interval (α = the angle between its 4-vectors at t and t + Δ) and ρ
/// the largest distance of link k to the joint's origin.

#include <vector>

#include <cdist/robot/robot_disp.hpp>

namespace cdist::robot {

/// Which of the two bounds.
enum class BoundForm {
  Chord,       ///< the displacement (chord) bound, Σ_j 2 sin(|Δq_j|/2) η_jk
  Trajectory,  ///< the trajectory-length bound Σ |Δq_j| η_jk (prior art)
};

/// Per-link displacement bounds for sub-intervals [t, t + Δ] of a joint-space segment.
/// Prepare once per sub-interval start t (it computes every η_jk at q(t)); then chord() and
/// trajectory() are cheap functions of Δ. Not thread-safe (it owns scratch memory); use one
/// per thread. Keeps a reference to the RobotDisp, which must outlive it. Like the other
/// unchecked fast paths, its members take link indices as given: each must be an index of
/// RobotModel::links() (or −1 where said), which they do not check.
class JointSegmentBound {
 public:
  /// @param[in] robot  the preprocessed robot (its per-link hulls give the η)
  explicit JointSegmentBound(const RobotDisp& robot);
  /// The robot it was made for.
  const RobotDisp& robot() const { return robot_; }

  /// Prepares the bounds for sub-intervals starting at τ = t of the segment from q0 to q1.
  /// @param[in] q0, q1  the segment's ends (RobotModel::jointVectorSize() values each, checked
  ///                    by the caller; a floating joint's quaternion may pass through zero —
  ///                    the bound then becomes its conservative maximum)
  /// @param[in] t       the sub-interval's start, in [0, 1]
  void prepare(const double* q0, const double* q1, double t);

  /// As prepare(), but computes the η of only one or two links (link_b = −1: only link_a):
  /// what a loop that advances each link (or link pair) on its own needs. The bounds of the
  /// other links keep the values of an earlier prepare and must not be used. For two links,
  /// only what pairBound needs is computed: the η of the joints both links share are left
  /// out (their Term has η = +∞), and until the next prepare, bound() and largestStep() of
  /// either link alone return +∞ resp. 0 rather than a value without those joints.
  void prepareLinks(const double* q0, const double* q1, double t, int link_a, int link_b = -1);

  /// The pose (link frame → base frame) of link k at q(t) of the last prepare, or of the last
  /// prepareLinks for its links and their ancestors (the other links' poses are not updated
  /// by prepareLinks).
  const Pose& linkPose(int link) const { return poses_[static_cast<std::size_t>(link)]; }

  /// Bound on ‖p(s) − p(t)‖ over s ∈ [t, t + delta] and every point p of link `link`.
  /// Links without geometry give 0.
  double bound(int link, double delta, BoundForm form) const;
  /// chord form: bound(link, delta, BoundForm::Chord).
  double chord(int link, double delta) const { return bound(link, delta, BoundForm::Chord); }
  /// trajectory form: bound(link, delta, BoundForm::Trajectory).
  double trajectory(int link, double delta) const { return bound(link, delta, BoundForm::Trajectory); }

  /// The largest Δ ∈ [0, max_delta] with bound(link, Δ, form) ≤ budget; the answer always
  /// satisfies the inequality as evaluated. Without floating joints the bound is concave in Δ:
  /// the trajectory form is linear (one division) and the chord form is solved by Newton's
  /// method from below (until a step gains less than 10⁻⁵ of Δ, at most 24 steps; skipped
  /// when the trajectory root is provably within 0.1 % of the chord root); with a floating
  /// joint, bisection on the monotone bound to a relative 1e-12 of max_delta. 0 if budget < 0.
  double largestStep(int link, double budget, BoundForm form, double max_delta) const;
  /// The number of moving joints at the start of both links' paths from the base: they move
  /// the two links as one rigid body, so they cannot change the links' distance.
  int sharedJoints(int link_a, int link_b) const;
  /// Bound on how much the distance of links a and b can change over [t, t + delta]: the sum
  /// of both links' bounds without the joints they share (measured in the frame the shared
  /// joints carry, where only the other joints move them; a distance is the same in any
  /// frame). link_b = −1: bound(link_a, delta, form).
  double pairBound(int link_a, int link_b, double delta, BoundForm form) const;
  /// The largest Δ ∈ [0, max_delta] with pairBound(link_a, link_b, Δ) ≤ budget: the step of
  /// two links that must stay apart (solved as above; link_b = −1: one link).
  double largestStep(int link_a, int link_b, double budget, BoundForm form, double max_delta) const;
  /// How far the rounding of the joint values at q(t) (of the last prepare) and of forward
  /// kinematics can place the points of links a and b relative to each other, away from where
  /// exact arithmetic would (link_b = −1: link a alone):
  ///  - about 4 ulps of each moving rotational joint's value times its η, over the joints the
  ///    two links do not share: a continuous joint wound to 1e11 rad turns its link by 1e-4
  ///    rad of rounding;
  ///  - about 4 ulps of each translational joint value (prismatic, planar, floating);
  ///  - 8 ulps of the distance from the base of every frame on each link's chain (forward
  ///    kinematics rounds each composed position at that magnitude): a prismatic joint at
  ///    1e14 whose travel a fixed joint's −1e14 cancels moves its link in steps of 0.016.
  /// Negligible for a robot of ordinary size and joint values. A loop adds it to its distance
  /// margin, and refuses a tolerance that it does not leave room for.
  double pairValueRounding(int link_a, int link_b) const;

  /// η_jk of the last prepare(): for link k, one entry per moving joint on its path from the
  /// base (base first), with the joint's index into RobotModel::joints().
  struct Term {
    int joint = -1;          ///< index into RobotModel::joints()
    double rotation_rate = 0;   ///< |dθ/dτ| (revolute/continuous/mimic/planar yaw)
    double translation_rate = 0;  ///< ‖d(translation)/dτ‖ (prismatic, planar, floating)
    double eta = 0;          ///< distance of link k to the axis (or to the origin for floating);
                             ///< +∞: not computed (a shared joint of the last prepareLinks pair)
    double value_rounding = 0;  ///< how far the rounding of the joint's value moves link k (see pairValueRounding)
    bool floating = false;   ///< rotation given by the quaternion below instead of rotation_rate
    double quat[4] = {0, 0, 0, 0};   ///< floating: quaternion 4-vector at t
    double dquat[4] = {0, 0, 0, 0};  ///< floating: its rate d/dτ
  };
  /// The terms of link k (empty for links without geometry).
  const std::vector<Term>& terms(int link) const { return terms_[static_cast<std::size_t>(link)]; }

 private:
  double sumTerms(int link, int first, double delta, BoundForm form) const;  // terms first.. of a link

  const RobotDisp& robot_;
  std::vector<std::vector<int>> path_;     // per link: moving joints root → link
  std::vector<std::vector<int>> chain_;    // per link: every joint root → link (fixed ones too)
  std::vector<double> placement_rounding_;  // per link: its frames' rounding (pairValueRounding)
  std::vector<std::vector<Term>> terms_;   // per link
  std::vector<Pose> poses_;
  std::vector<double> qt_;

  // q(t) and forward kinematics there: of every link, or (link_a or link_b ≥ 0) of those two
  // and their ancestors only.
  void placeAt(const double* q0, const double* q1, double t, int link_a, int link_b);
  std::vector<int> prepared_from_;          // per link: the first term the last prepare computed
  bool prepared(int link, int first) const {
    const auto k = static_cast<std::size_t>(link);
    return terms_[k].empty() || first >= prepared_from_[k];
  }
  void prepareTerms(int link, const double* q0, const double* q1, int first);
};

}  // namespace cdist::robot
