// RigidModel: preprocessing (hull, SSV tree, Gauss map, method selection) and the DISP
// methods. All methods work in coordinates centred on the hull's bounding box, so that a
// small model far from the origin loses no precision.
#include <cdist/disp.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <thread>

#include "body_screw.hpp"
#include "candidate.hpp"
#include "centre_offset.hpp"
#include "convex_polytope.hpp"
#include "gauss_walk.hpp"
#include "point_scan.hpp"
#include "ssv_tree.hpp"

namespace cdist {

using detail::Candidate;
using detail::PointArrays;

namespace {

// Squared displacements below this (DISP below 1e-140) have lost digits to underflow, and
// below 1e-308 they are 0: such queries go to a rescaled scan (dispBruteForce).
constexpr double kSquaresUnderflow = 1e-280;

// DISP works with squared lengths, which must stay within double range: coordinates up to
// 1e150 and, for a model that is not a single point, a size of at least 1e-150.
void checkRange(const std::vector<Vec3>& points) {
  constexpr double kLargest = 1e150, kSmallest = 1e-150;
  Vec3 lo = points[0], hi = points[0];
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].cwiseAbs().maxCoeff() > kLargest)
      throw Error(ErrorCode::InvalidArgument, "rigid model: vertex " + std::to_string(i) +
                                                  " has a coordinate beyond 1e150 in magnitude (squared distances would overflow)");
    lo = lo.cwiseMin(points[i]), hi = hi.cwiseMax(points[i]);
  }
  const double size = (hi - lo).cwiseAbs().maxCoeff();  // no squares: they would underflow
  if (size > 0 && size < kSmallest)
    throw Error(ErrorCode::InvalidArgument, "rigid model: the model's size is below 1e-150 (squared distances would underflow); "
                                            "express it in larger units");
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* toString(DispMethod method) noexcept {
  switch (method) {
    case DispMethod::Auto: return "auto";
    case DispMethod::Brute: return "brute";
    case DispMethod::Hull: return "hull";
    case DispMethod::Axis: return "axis";
    case DispMethod::Walk: return "walk";
    case DispMethod::Ssv: return "ssv";
  }
  return "unknown";
}

DispMethod parseDispMethod(const std::string& name) {
  for (auto m : {DispMethod::Auto, DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk,
                 DispMethod::Ssv})
    if (name == toString(m)) return m;
  throw Error(ErrorCode::InvalidArgument,
              "unknown DISP method '" + name + "' (expected auto, brute, hull, axis, walk or ssv)");
}

struct RigidModel::Impl {
  std::vector<Vec3> vertices;   // as given
  Vec3 centre = Vec3::Zero();   // subtracted from every point below
  double size = 0.0;            // the hull's largest bounding-box side (for centreOffset)
  PointArrays all;              // centred model vertices
  ConvexHull hull;              // as given (uncentred)
  PointArrays hull_points;      // centred hull vertices
  detail::SsvTree tree;         // over centred hull vertices
  detail::GaussMapWalk walk;    // over centred hull
  DispMethod auto_method = DispMethod::Hull;
  PreprocessStats stats;

  // DISP² (by the chosen method) of the motion with M = R1 − R0, b = t1 − t0 + M·centre;
  // the index returned is a hull vertex (or a model vertex for Brute).
  Candidate run(const Pose& q0, const Pose& q1, DispMethod method) const;
  // Fills everything but `vertices` and `hull` (and the hull's time), which are set.
  void prepare(const RigidModelOptions& options);
};

Candidate RigidModel::Impl::run(const Pose& q0, const Pose& q1, DispMethod method) const {
  if (method == DispMethod::Brute || method == DispMethod::Hull || method == DispMethod::Auto) {
    const Mat3 M = q1.linear() - q0.linear();
    const Vec3 b = detail::centreOffset(q0, q1, M, centre, size);
    return (method == DispMethod::Brute ? all : hull_points).maxDisplacementSq(M, b);
  }
  // Axis, Walk, Ssv: the vertex farthest from the screw axis (Eq. 3), in body coordinates.
  const detail::BodyScrew screw(q0, q1, centre, size);
  const Mat3& M = screw.D;
  if (!screw.usable_axis) {
    // No rotation (every point moves by tb), or one so small that the axis is out of
    // floating-point range: the displacement form is the stable one.
    return hull_points.maxDisplacementSq(M, screw.tb);
  }
  const Vec3& a = screw.axis_point;
  const Vec3& w = screw.axis_direction;
  Candidate c = method == DispMethod::Axis   ? hull_points.maxDistanceToLineSq(a, w)
                : method == DispMethod::Walk ? walk.maxDistanceToLineSq(a, w)
                                             : tree.farthestFromLine(a, w);
  // A squared distance to the axis is |r|² − (r·w)² (or ‖r − w(w·r)‖²), r = p − a, rounded by
  // about ε|r|², |r| ≤ size + |a|. Where the farthest vertex is closer to the axis than 5 % of
  // that — a needle turning about its own length — that rounding is more than 1e-13 of the
  // distances compared, and the wrong vertex could win (a needle's DISP came out 48 % low by
  // `axis`): the displacement scan decides instead. (A far axis, ρ ≈ |a|, needs no such care:
  // a vertex chosen within ε|a|² of ρ² loses only (2 sin(θ/2))² ε|a|² ≈ ε|t⊥|² of DISP².)
  const double reach = size + a.norm();
  if (c.value < 0.0025 * reach * reach) return hull_points.maxDisplacementSq(M, screw.tb);
  // The value in the displacement-vector form, exactly as Hull computes it, not Eq. 3's
  // (2 sin(θ/2) r)² + d²: 2 sin(θ/2) comes from the antisymmetric part of R0ᵀ(R1 − R0), whose
  // absolute rounding of ~1e-16 is a relative 1e-16/θ (3e-10 at θ = 1e-8).
  c.value = (M * hull_points.point(c.index) + screw.tb).squaredNorm();
  return c;
}

RigidModel::RigidModel(const Mesh& mesh, const RigidModelOptions& options) : RigidModel(mesh.vertices, options) {}

RigidModel::RigidModel(std::vector<Vec3> points, const RigidModelOptions& options) {
  auto impl = std::make_shared<Impl>();
  validateMesh(Mesh{points, {}}, "rigid model");
  checkRange(points);
  impl->vertices = std::move(points);
  const auto start = std::chrono::steady_clock::now();
  impl->hull = computeConvexHull(impl->vertices);
  impl->stats.hull_seconds = secondsSince(start);
  impl->prepare(options);
  impl_ = std::move(impl);
}

RigidModel RigidModel::fromConvexPolytope(std::vector<Vec3> vertices,
                                          const std::vector<std::array<std::uint32_t, 3>>& facets,
                                          const RigidModelOptions& options) {
  auto impl = std::make_shared<Impl>();
  validateMesh(Mesh{vertices, facets}, "convex polytope");
  checkRange(vertices);
  const auto start = std::chrono::steady_clock::now();
  impl->hull = detail::hullOfConvexPolytope(vertices, facets);
  impl->stats.hull_seconds = secondsSince(start);
  impl->vertices = std::move(vertices);
  impl->prepare(options);
  return RigidModel(std::move(impl));
}

RigidModel::RigidModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

// Everything after the hull: centring, the point arrays, the SSV tree, the Gauss map and
// the choice of Auto's method.
void RigidModel::Impl::prepare(const RigidModelOptions& options) {
  Vec3 lo = hull.vertices[0], hi = lo;
  for (const auto& p : hull.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  centre = 0.5 * (lo + hi);
  size = (hi - lo).cwiseAbs().maxCoeff();
  std::vector<Vec3> centred(hull.vertices.size());
  for (std::size_t i = 0; i < centred.size(); ++i) centred[i] = hull.vertices[i] - centre;
  hull_points = PointArrays(centred);
  std::vector<Vec3> all_centred(vertices.size());
  for (std::size_t i = 0; i < all_centred.size(); ++i) all_centred[i] = vertices[i] - centre;
  all = PointArrays(all_centred);

  auto start = std::chrono::steady_clock::now();
  tree = detail::SsvTree(centred);
  stats.tree_seconds = secondsSince(start);

  start = std::chrono::steady_clock::now();
  ConvexHull centred_hull = hull;
  centred_hull.vertices = centred;
  walk = detail::GaussMapWalk(centred_hull);
  stats.walk_seconds = secondsSince(start);

  stats.vertices = vertices.size();
  stats.hull_vertices = hull.vertices.size();

  start = std::chrono::steady_clock::now();
  const std::size_t h = hull.vertices.size();
  if (h < 64) {
    auto_method = DispMethod::Hull;
  } else if (!options.select_auto_by_timing) {
    auto_method = DispMethod::Ssv;
  } else {
    // Time the candidates on the same random queries (interleaved, best of several rounds,
    // which is robust to a noisy machine) and keep the fastest.
    const double extent = std::max(modelSize(hull.vertices), 1e-300);
    std::mt19937_64 rng(12345);
    std::normal_distribution<double> normal;
    std::vector<Pose> poses(64);
    for (auto& q : poses) q = makePose(Vec3(normal(rng), normal(rng), normal(rng)) * extent, normal(rng),
                                       normal(rng), normal(rng), normal(rng));
    const DispMethod candidates[] = {DispMethod::Hull, DispMethod::Ssv, DispMethod::Walk};
    double best_time[3] = {1e300, 1e300, 1e300};
    volatile double sink = 0;
    for (int round = 0; round < 5; ++round)
      for (int k = 0; k < 3; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i + 1 < poses.size(); ++i) sink = sink + run(poses[i], poses[i + 1], candidates[k]).value;
        best_time[k] = std::min(best_time[k], secondsSince(t0));
      }
    // The hull scan stays unless another method is clearly faster: at a near-tie (hand,
    // 228 hull vertices: ssv within 5% of hull) 64 timed queries cannot tell which is
    // faster, and the scan's cost does not depend on the pose, so Auto never loses to it.
    constexpr double kRequiredGain = 0.9;
    const int fastest = int(std::min_element(best_time, best_time + 3) - best_time);
    auto_method = best_time[fastest] < kRequiredGain * best_time[0] ? candidates[fastest] : DispMethod::Hull;
  }
  stats.select_seconds = secondsSince(start);
}

DispResult RigidModel::disp(const Pose& q0, const Pose& q1, DispMethod method) const {
  // A NaN pose would drop out of every comparison and come out as DISP 0.
  requireFinitePose(q0, "q0");
  requireFinitePose(q1, "q1");
  const DispMethod m = method == DispMethod::Auto ? impl_->auto_method : method;
  // Identical placements: exactly 0 by every method (the axis forms would otherwise see the
  // rounding of R0ᵀR0 as a tiny rotation and answer ~1e-16).
  if (q0.matrix() == q1.matrix()) return DispResult{0.0, impl_->hull.source_index[0]};
  // Translations whose difference overflows: so does every point's displacement (model
  // coordinates are within 1e150), and DISP is +∞. Caught here because the axis forms would
  // multiply that ∞ by a rotation's zero entries, and the NaN would lose every comparison (0).
  if (!(q1.translation() - q0.translation()).allFinite())
    return DispResult{std::numeric_limits<double>::infinity(), impl_->hull.source_index[0]};
  const Candidate c = impl_->run(q0, q1, m);
  if (c.value < kSquaresUnderflow) {
    // A tiny motion: the methods compare squares, which underflow; the hull scan rescales.
    DispResult tiny = dispBruteForce(impl_->hull.vertices, q0, q1);
    tiny.vertex = impl_->hull.source_index[tiny.vertex];
    return tiny;
  }
  DispResult result;
  result.disp = std::sqrt(std::max(0.0, c.value));
  result.vertex = m == DispMethod::Brute ? c.index : impl_->hull.source_index[c.index];
  return result;
}

void RigidModel::dispBatch(const Pose& q0, const Pose* q1, std::size_t count, DispResult* out,
                           DispMethod method, unsigned max_threads) const {
  auto range = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) out[i] = disp(q0, q1[i], method);
  };
  // Large batches are split over the hardware threads (queries are const and independent);
  // below a few thousand queries starting threads would cost more than it saves.
  // (Asked once: glibc reads /sys to answer, which costs as much as ~20 queries.)
  static const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const unsigned available = max_threads > 0 ? max_threads : hardware;
  const std::size_t threads = std::min<std::size_t>(available, count / 2048);
  if (threads <= 1) return range(0, count);
  // Chunk t's error is kept until every thread has joined (an exception leaving a thread, or
  // unwinding past a joinable one, would terminate the process); the first chunk's is thrown.
  const std::size_t chunk = (count + threads - 1) / threads;
  std::vector<std::exception_ptr> errors(threads);
  auto guarded = [&](std::size_t t) {
    try {
      range(std::min(count, t * chunk), std::min(count, (t + 1) * chunk));
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  std::size_t started = 1;
  try {
    for (; started < threads; ++started) workers.emplace_back(guarded, started);
  } catch (...) {  // no more threads to be had: this one does the chunks not started
  }
  guarded(0);
  for (std::size_t t = started; t < threads; ++t) guarded(t);
  for (auto& worker : workers) worker.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
}

double RigidModel::maxDistanceToLine(const Vec3& point, const Vec3& direction, std::uint32_t* vertex) const {
  if (!point.allFinite()) throw Error(ErrorCode::NonFiniteValue, "the line's point is not finite");
  if (!direction.allFinite()) throw Error(ErrorCode::NonFiniteValue, "the line's direction is not finite");
  const Vec3 a = point - impl_->centre;
  // unitVector: any finite length, 1e308 and subnormal components too.
  const Candidate c = direction.isZero(0.0) ? impl_->tree.farthestFromPoint(a)
                                            : impl_->tree.farthestFromLine(a, unitVector(direction));
  if (vertex) *vertex = impl_->hull.source_index[c.index];
  return std::sqrt(std::max(0.0, c.value));
}

double RigidModel::maxDistanceToPoint(const Vec3& point) const {
  if (!point.allFinite()) throw Error(ErrorCode::NonFiniteValue, "the point is not finite");
  return maxDistanceToLine(point, Vec3::Zero());
}

const std::vector<Vec3>& RigidModel::vertices() const { return impl_->vertices; }
const ConvexHull& RigidModel::hull() const { return impl_->hull; }
DispMethod RigidModel::autoMethod() const { return impl_->auto_method; }
const PreprocessStats& RigidModel::stats() const { return impl_->stats; }

DispResult dispBruteForce(const std::vector<Vec3>& points, const Pose& q0, const Pose& q1) {
  requireFinitePose(q0, "q0");
  requireFinitePose(q1, "q1");
  DispResult result;
  if (points.empty()) throw Error(ErrorCode::EmptyModel, "DISP by brute force: no points");
  // q1 p − q0 p = (R1 − R0)(p − c) + (q1(c) − q0(c)) about the bounding box's centre c, the
  // second term compensated (centre_offset.hpp): for a model far from its frame's origin the
  // plain q1 p − q0 p lost ~1e-16 of the distance from the origin.
  Vec3 lo = points[0], hi = lo;
  for (const auto& p : points) {
    if (!p.allFinite()) throw Error(ErrorCode::NonFiniteValue, "DISP by brute force: a point is not finite");
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const Vec3 c = 0.5 * (lo + hi);
  const Mat3 M = q1.linear() - q0.linear();
  const Vec3 b = detail::centreOffset(q0, q1, M, c, (hi - lo).cwiseAbs().maxCoeff());
  auto scan = [&](const Mat3& m, const Vec3& offset) {
    double best = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = (m * (points[i] - c) + offset).squaredNorm();
      if (d > best) best = d, result.vertex = static_cast<std::uint32_t>(i);
    }
    return std::max(0.0, best);
  };
  const double best = scan(M, b);
  if (best >= kSquaresUnderflow) {
    result.disp = std::sqrt(best);
    return result;
  }
  // Displacements below 1e-140: their squares lose digits and, below 1e-154, vanish (a
  // translation of 1e-165 gave DISP 0). Each displacement is linear in (R1 − R0, b): scaled by
  // a power of two that brings the largest term near 1, the scan is exact, and so is scaling back.
  const double largest = std::max(M.cwiseAbs().maxCoeff() * (hi - lo).cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  if (!(largest > 0)) {
    result.disp = 0.0;
    return result;
  }
  // Entry by entry: below 2^-1022 the factor 2^-exponent itself would overflow.
  const int exponent = std::ilogb(largest);
  auto scaled = [exponent](double x) { return std::ldexp(x, -exponent); };
  result.disp = std::ldexp(std::sqrt(scan(M.unaryExpr(scaled), b.unaryExpr(scaled))), exponent);
  return result;
}

}  // namespace cdist
