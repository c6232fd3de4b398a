#pragma once
/// @file ground_truth.hpp
/// The CCD ground truth: whether and when two moving bodies first touch on τ ∈ [0, 1],
/// found without the code under test (no motion bounds, no conservative-advancement loop of
/// ccd/), only with FCL's discrete distance and collision and a deliberately crude bound.
///
/// Method. Let S = S_A + S_B bound the speed of every point of both bodies (TruthMotion::
/// speedBound: ‖u‖ + |φ|·(distance of the bounding ball to the rotation axis + its radius)).
/// The separation d(τ) is S-Lipschitz, so an interval [a, b] with
///
///     d(a) + d(b) − 2ε > (b − a) S          (ε: the error allowed for FCL's distance)
///
/// holds no contact (d ≥ (d(a) + d(b) − (b − a)S)/2 − ε > 0 inside). The interval [0, 1] is
/// walked left to right with adaptive steps; an interval that is not certified is halved. A
/// sample in collision (fcl::collide, or a distance ≤ 0) bounds the first contact from above,
/// and the same certified walk closes in on it until the bracket [lo, hi] is narrower than
/// `toc_tolerance`. Intervals so short that nothing moves by more than ε ((b − a) S ≤ ε)
/// cannot be certified either way: they are stepped over and the answer is marked `grazing`
/// (a contact there would be at most ε deep) — the only uncertain case, and it is reported.
/// Boxes are solids, as in cdist: a body that starts inside one is in contact at τ = 0.
/// What FCL's answers are trusted for: where FCL runs GJK both of its solvers are asked; when
/// one says "in contact" and the other gives a positive distance, both collision tests decide,
/// and if they deny contact the positive distance is used (libccd's GJK answers −1 for some
/// pairs well apart). A GJK that overstated the distance while both collision tests missed a
/// contact would go unseen; an audit found no dispute at all in 400,000 poses near the surface
/// of a capsule or cylinder and a bunny or hand mesh.

#include <cstdint>

#include "truth_scene.hpp"

namespace cdist::truth {

/// Settings of the ground truth.
struct TruthOptions {
  double toc_tolerance = 1e-9;   ///< width of the final bracket [lo, hi] around the first contact
  /// ε: absolute error allowed for FCL's distance. Negative: chosen per pair of shapes —
  /// 1e-11 × size where FCL computes the distance in closed form (triangle pairs of meshes and
  /// boxes, sphere against anything, capsule–capsule), 1e-9 × size where it runs GJK (see
  /// usesGjk; size = max(1, the larger bounding radius)).
  double distance_error = -1.0;
  std::int64_t max_samples = 20'000'000;  ///< budget; when spent the result is marked `exhausted`
};

/// The answer.
struct TruthResult {
  bool collides = false;   ///< a sample in collision was found
  double toc_lo = 1.0;     ///< [0, toc_lo] is certified collision-free (1 when free)
  double toc_hi = 1.0;     ///< a time in collision (only meaningful when collides)
  /// The walk stepped over intervals it could not decide (distance within ε; a contact there
  /// would be at most ε deep) and then left that region again, or the answer is "free" with
  /// such an interval. Intervals just before the first contact (where the distance goes to
  /// 0) are not counted: they only widen [toc_lo, toc_hi].
  bool grazing = false;
  bool exhausted = false;  ///< the sample budget was spent (the result is then not a proof)
  double min_distance = 0.0;  ///< smallest sampled separation on [0, toc_hi] (an upper bound of the true minimum)
  double min_distance_lower = 0.0;  ///< certified lower bound of the separation on [0, toc_lo]
  double speed_bound = 0.0;         ///< S
  std::int64_t samples = 0;         ///< FCL distance calls made
};

/// True when FCL measures this pair's distance with GJK (capsule or cylinder against a box,
/// mesh or cylinder; capsule–cylinder); boxes are triangle meshes in the ground truth (their
/// surfaces; a body that starts inside a box is caught separately).
bool usesGjk(const TruthScene& scene);

/// The ε that `options` gives for this scene's pair of shapes.
double distanceError(const TruthScene& scene, const TruthOptions& options);

/// Separation distance of the two bodies at τ (≥ 0; 0 when in collision).
/// @param[out] in_contact  true when FCL reports a collision or a distance ≤ 0
double separationAt(const TruthScene& scene, double tau, bool* in_contact);

/// Runs the ground truth on a scene.
TruthResult groundTruth(const TruthScene& scene, const TruthOptions& options = {});

}  // namespace cdist::truth
