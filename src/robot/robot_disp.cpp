// Articulated DISP: per-link rigid DISP, per-link bounding volumes and link culling (§5).
#include <cdist/error.hpp>
#include <cdist/robot/robot_disp.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace cdist::robot {

const char* toString(RobotDispMethod method) noexcept {
  switch (method) {
    case RobotDispMethod::Auto: return "auto";
    case RobotDispMethod::Brute: return "brute";
    case RobotDispMethod::Hull: return "hull";
    case RobotDispMethod::Cull: return "cull";
  }
  return "unknown";
}

const char* toString(CullOrder order) noexcept {
  switch (order) {
    case CullOrder::ByBound: return "by_bound";
    case CullOrder::FarFirst: return "far_first";
    case CullOrder::BaseFirst: return "base_first";
  }
  return "unknown";
}

const char* toString(CullBound bound) noexcept {
  switch (bound) {
    case CullBound::Box: return "box";
    case CullBound::Sphere: return "sphere";
    case CullBound::SphereBox: return "sphere_box";
  }
  return "unknown";
}

RobotDispMethod parseRobotDispMethod(const std::string& name) {
  for (auto m : {RobotDispMethod::Auto, RobotDispMethod::Brute, RobotDispMethod::Hull, RobotDispMethod::Cull})
    if (name == toString(m)) return m;
  throw Error(ErrorCode::InvalidArgument, "unknown robot DISP method '" + name + "' (expected auto, brute, hull or cull)");
}

namespace {

// The box of the points along the columns of `axes` (orthonormal): its 8 corners and volume.
double fitBox(const std::vector<Vec3>& pts, const Mat3& axes, Vec3 corners[8]) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& p : pts) {
    const Vec3 y = axes.transpose() * p;
    lo = lo.cwiseMin(y), hi = hi.cwiseMax(y);
  }
  // A margin of a few ulps of the model's size keeps every point inside despite rounding.
  const double margin = 1e-12 * std::max({1.0, lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()});
  lo.array() -= margin, hi.array() += margin;
  for (int i = 0; i < 8; ++i)
    corners[i] = axes * Vec3((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  const Vec3 e = hi - lo;
  return e.x() * e.y() * e.z();
}

}  // namespace

RobotDisp::RobotDisp(RobotModel model, const RigidModelOptions& options) : model_(std::move(model)) {
  const auto& links = model_.links();
  link_model_.assign(links.size(), -1);
  std::vector<double> zero(model_.jointVectorSize(), 0.0);
  for (int j : model_.actuatedJoints())
    if (model_.joints()[j].type == JointType::Floating) zero[model_.joints()[j].value_index + 3] = 1.0;
  std::vector<Pose> rest(links.size());
  model_.forwardKinematics(zero.data(), rest.data());
  std::vector<double> depth(links.size(), 0.0), reach(links.size(), 0.0);
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (k > 0) {
      const Joint& joint = model_.joints()[links[k].parent_joint];
      depth[k] = depth[joint.parent_link] + (joint.type == JointType::Fixed ? 0 : 1);
    }
    if (links[k].points.empty()) continue;
    link_model_[k] = int(rigid_.size());
    try {
      rigid_.emplace_back(links[k].points, options);
    } catch (const Error& e) {  // e.g. a vertex beyond 1e150: name the file and the link
      throw Error(e.code(), model_.sourceName() + ": link '" + links[k].name + "': " + e.what());
    }
    const auto& hull = rigid_.back().hull().vertices;
    LinkBound b;
    b.link = int(k);
    Vec3 aligned[8];
    const double v_aligned = fitBox(hull, Mat3::Identity(), aligned);
    Vec3 mean = Vec3::Zero();
    for (const auto& p : hull) mean += p;
    mean /= double(hull.size());
    Mat3 cov = Mat3::Zero();
    for (const auto& p : hull) cov += (p - mean) * (p - mean).transpose();
    Mat3 axes = Eigen::SelfAdjointEigenSolver<Mat3>(cov).eigenvectors();
    if (!axes.allFinite() || std::abs(std::abs(axes.determinant()) - 1) > 1e-9) axes = Mat3::Identity();
    const double v_pca = fitBox(hull, axes, b.corners);
    if (v_aligned <= v_pca) std::copy(aligned, aligned + 8, b.corners);
    b.centre = Vec3::Zero();
    for (const auto& c : b.corners) b.centre += c / 8.0;
    b.box_centre = b.centre;
    for (int a = 0; a < 3; ++a) b.half_axes[a] = 0.5 * (b.corners[1 << a] - b.corners[0]);
    b.radius = rigid_.back().maxDistanceToPoint(b.centre) * (1 + 1e-12) + 1e-300;
    bounds_.push_back(b);
    reach[k] = (rest[k] * b.centre).norm() + b.radius;
  }
  // Links without collision geometry are ignored (FORMATS.md); with none left, every DISP would
  // be 0 and every motion collision-free — a model loaded from the wrong file, or with visual
  // elements only, not a robot to answer for.
  if (rigid_.empty())
    throw Error(ErrorCode::InvalidModel, model_.sourceName() +
                                             ": no link has collision geometry (<collision> elements), so there is "
                                             "nothing to measure DISP or collisions of");
  for (std::size_t i = 0; i < bounds_.size(); ++i) far_first_.push_back(int(i));
  std::stable_sort(far_first_.begin(), far_first_.end(), [&](int a, int b) {
    const int la = bounds_[a].link, lb = bounds_[b].link;
    return depth[la] != depth[lb] ? depth[la] > depth[lb] : reach[la] > reach[lb];
  });
  base_first_.assign(far_first_.rbegin(), far_first_.rend());
}

RobotDisp::Workspace RobotDisp::makeWorkspace() const {
  Workspace ws;
  ws.poses0.resize(model_.links().size());
  ws.poses1.resize(model_.links().size());
  ws.bounds.resize(bounds_.size());
  ws.order.resize(bounds_.size());
  return ws;
}

double RobotDisp::boxBound(const LinkBound& b, const Mat3& M, const Vec3& t) {
  // The corners move by M c ± M h0 ± M h1 ± M h2 + t: three products instead of eight.
  const Vec3 m = M * b.box_centre + t, h0 = M * b.half_axes[0], h1 = M * b.half_axes[1], h2 = M * b.half_axes[2];
  double best = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 d = m + ((i & 1) ? h0 : -h0) + ((i & 2) ? h1 : -h1) + ((i & 4) ? h2 : -h2);
    best = std::max(best, d.squaredNorm());
  }
  return std::sqrt(best);
}

double RobotDisp::bound(const LinkBound& b, const Pose& p0, const Pose& p1, CullBound kind) const {
  // A point p of the link moves by (R1 − R0) p + (t1 − t0).
  const Mat3 M = p1.linear() - p0.linear();
  const Vec3 t = p1.translation() - p0.translation();
  if (kind == CullBound::Box) return boxBound(b, M, t);
  // ‖R1 − R0‖₂ = ‖R1 R0ᵀ − I‖₂ = 2 sin(θ/2) = sqrt(3 − tr(R0ᵀ R1)) (fact 3).
  const double trace = (p0.linear().array() * p1.linear().array()).sum();
  return (M * b.centre + t).norm() + std::sqrt(std::max(0.0, 3.0 - trace)) * b.radius;
}

RobotDispResult RobotDisp::dispAtPoses(const Pose* p0, const Pose* p1, Workspace& ws, RobotDispMethod method,
                                       const CullOptions& cull) const {
  RobotDispResult result;
  // On a tie the link that comes first in the model's order wins, whatever the order of
  // evaluation (so every method and cull order names the same link); a link whose bound only
  // ties the best is skipped only if it comes later.
  auto evaluate = [&](int i, DispMethod m) {
    const int k = bounds_[i].link;
    // An unmoved link gives exactly 0: RigidModel::disp guarantees it for identical placements.
    const DispResult r = rigid_[i].disp(p0[k], p1[k], m);
    ++result.links_evaluated;
    if (result.link < 0 || r.disp > result.disp || (r.disp == result.disp && k < result.link))
      result.disp = r.disp, result.link = k, result.vertex = r.vertex;
  };
  auto cannotWin = [&](int i, double bound_of_i) {
    return result.link >= 0 && (bound_of_i < result.disp || (bound_of_i == result.disp && bounds_[i].link > result.link));
  };
  if (method == RobotDispMethod::Brute || method == RobotDispMethod::Hull) {
    const DispMethod m = method == RobotDispMethod::Brute ? DispMethod::Brute : DispMethod::Hull;
    for (std::size_t i = 0; i < bounds_.size(); ++i) evaluate(int(i), m);
    return result;
  }
  const std::size_t n = bounds_.size();
  if (cull.order == CullOrder::ByBound) {
    const bool two_stage = cull.bound == CullBound::SphereBox;
    const CullBound first = two_stage ? CullBound::Sphere : cull.bound;
    for (std::size_t i = 0; i < n; ++i) {
      ws.bounds[i] = bound(bounds_[i], p0[bounds_[i].link], p1[bounds_[i].link], first);
      ws.order[i] = int(i);
    }
    std::sort(ws.order.begin(), ws.order.begin() + long(n), [&](int a, int b) { return ws.bounds[a] > ws.bounds[b]; });
    for (std::size_t r = 0; r < n; ++r) {
      const int i = ws.order[r];
      if (result.link >= 0 && ws.bounds[i] < result.disp) break;  // no later link can win either
      if (cannotWin(i, ws.bounds[i])) continue;
      if (two_stage && cannotWin(i, bound(bounds_[i], p0[bounds_[i].link], p1[bounds_[i].link], CullBound::Box)))
        continue;
      evaluate(i, DispMethod::Auto);
    }
    return result;
  }
  const std::vector<int>& order = cull.order == CullOrder::FarFirst ? far_first_ : base_first_;
  for (int i : order) {
    const Pose &a = p0[bounds_[i].link], &b = p1[bounds_[i].link];
    if (result.link >= 0 && cull.bound != CullBound::Box && cannotWin(i, bound(bounds_[i], a, b, CullBound::Sphere)))
      continue;
    if (result.link >= 0 && cull.bound != CullBound::Sphere && cannotWin(i, bound(bounds_[i], a, b, CullBound::Box)))
      continue;
    evaluate(i, DispMethod::Auto);
  }
  return result;
}

RobotDispResult RobotDisp::disp(const double* q0, const double* q1, Workspace& ws, RobotDispMethod method,
                                const CullOptions& cull) const {
  model_.forwardKinematics(q0, ws.poses0.data());
  model_.forwardKinematics(q1, ws.poses1.data());
  return dispAtPoses(ws.poses0.data(), ws.poses1.data(), ws, method, cull);
}

RobotDispResult RobotDisp::disp(const std::vector<double>& q0, const std::vector<double>& q1, RobotDispMethod method,
                                const CullOptions& cull) const {
  model_.checkJointVector(q0.data(), q0.size());
  model_.checkJointVector(q1.data(), q1.size());
  Workspace ws = makeWorkspace();
  return disp(q0.data(), q1.data(), ws, method, cull);
}

std::size_t RobotDisp::hullVertices() const {
  std::size_t n = 0;
  for (const auto& r : rigid_) n += r.hull().vertices.size();
  return n;
}

std::size_t RobotDisp::triangles() const {
  std::size_t n = 0;
  for (const auto& l : model_.links()) n += l.triangles;
  return n;
}

}  // namespace cdist::robot
