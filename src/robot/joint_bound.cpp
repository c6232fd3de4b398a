// Joint-space segment bounds (ARCHITECTURE fact 8): η_jk at the sub-interval's start and the
// chord and trajectory-length sums over the joints on each link's path from the base.
#include <cdist/robot/joint_bound.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdist::robot {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The step solver evaluates the chord and its slope for every joint at every Newton iteration;
// libm's sin and cos were the largest single cost in a profile of long robot edges (removing
// them made those edges 10–14 % faster). Both come from the
// Taylor series of sin y and cos y instead, y = x/2 ≤ π/2, cut after a positive term (y¹⁷ and
// y¹⁶): for y ≥ 0 the partial sums of either series alternate about it, so such a cut bounds
// it from above, here within y¹⁹/19! ≤ 5e-14 of it (1e-17 for y ≤ 1). The factor 1 + 16 ε
// covers the rounding of the evaluation and of the coefficients 1/(k (k + 1)) (about 4 ε),
// so the value is never below the exact chord.
constexpr double kRoundUp = 1 + 16 * std::numeric_limits<double>::epsilon();

// ≥ 2 sin(min(x, π)/2) for x ≥ 0 (the chord of a unit circle turned by x), within 5e-14 of it.
double chordOfAngle(double x) {
  x = std::min(x, kPi);
  const double s = 0.25 * x * x;  // y²
  // sin y / y = 1 − y²/(2·3) (1 − y²/(4·5) (1 − … (1 − y²/(16·17))))
  double h = 1 - s * (1.0 / (16 * 17));
  for (double c : {1.0 / (14 * 15), 1.0 / (12 * 13), 1.0 / (10 * 11), 1.0 / (8 * 9), 1.0 / (6 * 7), 1.0 / (4 * 5),
                   1.0 / (2 * 3)})
    h = 1 - s * c * h;
  return std::min(x, x * h * kRoundUp);  // the exact chord is below the arc x: keep chord ≤ trajectory
}

// ≥ the slope of chordOfAngle at x < π, cos(x/2), within 6e-13 of it (absolute; relative to
// cos(x/2) the excess grows as x nears π, where cos vanishes): the series
// cos y = 1 − y²/(1·2) (1 − y²/(3·4) (1 − … (1 − y²/(15·16)))).
double chordSlope(double x) {
  const double s = 0.25 * x * x;
  double h = 1 - s * (1.0 / (15 * 16));
  for (double c : {1.0 / (13 * 14), 1.0 / (11 * 12), 1.0 / (9 * 10), 1.0 / (7 * 8), 1.0 / (5 * 6), 1.0 / (3 * 4),
                   1.0 / (1 * 2)})
    h = 1 - s * c * h;
  return h * kRoundUp;
}

// The chord of a half turn as chordOfAngle evaluates it (2 (1 + 5e-14)): no chord exceeds it.
const double kHalfTurnChord = chordOfAngle(kPi);

// How far the joint value (angle or travel) that forward kinematics uses at q(t) can be from
// the exact one, for a value of magnitude up to `value`: q0 + t (q1 − q0) rounds its
// difference, product and sum, a mimic its product and offset, and a rotation's sine and
// cosine are of the rounded angle — about 4 ulps of the value. Around 1e11 rad that is 1e-4
// rad: a point 100 from the axis lands 1e-2 from where the exact motion puts it, beyond any
// clearance the bound keeps.
double valueRounding(double value) { return 4 * std::numeric_limits<double>::epsilon() * value; }

// The angle α between the 4-vectors a and b (π if b is zero), stably.
double angleBetween(const double a[4], const double b[4]) {
  double na = 0, nb = 0;
  for (int i = 0; i < 4; ++i) na += a[i] * a[i], nb += b[i] * b[i];
  na = std::sqrt(na), nb = std::sqrt(nb);
  if (!(nb > 0) || !(na > 0)) return kPi;
  double diff = 0, sum = 0;
  for (int i = 0; i < 4; ++i) {
    const double u = a[i] / na, v = b[i] / nb;
    diff += (u - v) * (u - v), sum += (u + v) * (u + v);
  }
  return 2 * std::atan2(std::sqrt(diff), std::sqrt(sum));
}

}  // namespace

JointSegmentBound::JointSegmentBound(const RobotDisp& robot) : robot_(robot) {
  const RobotModel& m = robot.model();
  const std::size_t n = m.links().size();
  path_.resize(n);
  chain_.resize(n);
  terms_.resize(n);
  for (std::size_t k = 1; k < n; ++k) {
    const int j = m.links()[k].parent_joint;
    path_[k] = path_[m.joints()[j].parent_link];
    if (m.joints()[j].type != JointType::Fixed) path_[k].push_back(j);
    chain_[k] = chain_[m.joints()[j].parent_link];
    chain_[k].push_back(j);
  }
  placement_rounding_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    if (robot.hasGeometry(int(k))) terms_[k].resize(path_[k].size());
  prepared_from_.assign(n, 0);
  poses_.resize(n);
  qt_.resize(m.jointVectorSize());
}

void JointSegmentBound::prepare(const double* q0, const double* q1, double t) {
  placeAt(q0, q1, t, -1, -1);
  for (std::size_t k = 0; k < terms_.size(); ++k) prepareTerms(int(k), q0, q1, 0);
}

void JointSegmentBound::prepareLinks(const double* q0, const double* q1, double t, int link_a, int link_b) {
  placeAt(q0, q1, t, link_a, link_b);
  if (link_b < 0 || link_b == link_a) {
    prepareTerms(link_a, q0, q1, 0);
    return;
  }
  // A pair's bound leaves out the joints both links share (pairBound): their η are not needed.
  const int shared = sharedJoints(link_a, link_b);
  prepareTerms(link_a, q0, q1, shared);
  prepareTerms(link_b, q0, q1, shared);
}

void JointSegmentBound::placeAt(const double* q0, const double* q1, double t, int link_a, int link_b) {
  for (std::size_t i = 0; i < qt_.size(); ++i) qt_[i] = q0[i] + t * (q1[i] - q0[i]);
  if (link_a < 0 && link_b < 0)
    robot_.model().forwardKinematics(qt_.data(), poses_.data());
  else  // only the links on their root paths: the terms of link_a and link_b read nothing else
    robot_.model().forwardKinematics(qt_.data(), poses_.data(), link_a, link_b);
}

void JointSegmentBound::prepareTerms(int k, const double* q0, const double* q1, int first) {
  const RobotModel& m = robot_.model();
  if (terms_[k].empty()) return;
  prepared_from_[k] = first;
  // Forward kinematics composes each frame's position at its distance from the base: the
  // rounding there stays in every frame after it, however near the base the link ends up.
  double frames = 0;
  for (int j : chain_[k]) frames += poses_[m.joints()[j].child_link].translation().norm();
  placement_rounding_[k] = 2 * valueRounding(frames);
  {
    const RigidModel& link = robot_.linkModel(int(k));
    const Pose to_link = poses_[k].inverse(Eigen::Isometry);
    for (std::size_t i = 0; i < path_[k].size(); ++i) {
      const int j = path_[k][i];
      const Joint& joint = m.joints()[j];
      Term& term = terms_[k][i];
      term = Term{};
      term.joint = j;
      if (int(i) < first) {  // not prepared: marked, and sumTerms refuses to use it
        term.eta = std::numeric_limits<double>::infinity();
        continue;
      }
      // Joint j's child frame at q(t), in link k's coordinates: the axis passes through its
      // origin along joint.axis (the joint's own motion leaves that line in place).
      const Pose frame = to_link * poses_[joint.child_link];
      const Vec3 origin = frame.translation(), axis = frame.linear() * joint.axis;
      const double* d = nullptr;
      // A one-value joint (revolute, continuous, prismatic; a mimic of one): its rate over the
      // segment, and how far rounding moves its value q0 + t (q1 − q0) (and a mimic's
      // multiplier and offset) — about 4 ulps, for an angle and a travel alike.
      const int source = joint.mimic_of >= 0 ? m.joints()[joint.mimic_of].value_index : joint.value_index;
      const double scale = joint.mimic_of >= 0 ? joint.mimic_multiplier : 1.0;
      const double offset = joint.mimic_of >= 0 ? joint.mimic_offset : 0.0;
      auto oneValueRounding = [&] {
        return valueRounding(std::abs(scale) * std::max(std::abs(q0[source]), std::abs(q1[source])) + std::abs(offset));
      };
      switch (joint.type) {
        case JointType::Revolute:
        case JointType::Continuous: {
          const double rate = scale * (q1[source] - q0[source]);
          term.rotation_rate = std::abs(rate);
          term.eta = link.maxDistanceToLine(origin, axis);
          if (rate != 0) term.value_rounding = oneValueRounding() * term.eta;
          break;
        }
        case JointType::Prismatic: {
          const double rate = scale * (q1[source] - q0[source]);
          term.translation_rate = std::abs(rate);
          if (rate != 0) term.value_rounding = oneValueRounding();
          break;
        }
        case JointType::Planar:
          d = q1 + joint.value_index;
          term.translation_rate = std::hypot(d[0] - q0[joint.value_index], d[1] - q0[joint.value_index + 1]);
          term.rotation_rate = std::abs(d[2] - q0[joint.value_index + 2]);
          term.eta = link.maxDistanceToLine(origin, axis);
          if (term.rotation_rate != 0)
            term.value_rounding = valueRounding(std::max(std::abs(d[2]), std::abs(q0[joint.value_index + 2]))) * term.eta;
          if (term.translation_rate != 0)
            for (int c = 0; c < 2; ++c)
              term.value_rounding += valueRounding(std::max(std::abs(d[c]), std::abs(q0[joint.value_index + c])));
          break;
        case JointType::Floating: {
          const double* a = q0 + joint.value_index;
          const double* b = q1 + joint.value_index;
          term.translation_rate = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                            (b[2] - a[2]) * (b[2] - a[2]));
          term.floating = true;
          for (int c = 0; c < 4; ++c) term.quat[c] = qt_[joint.value_index + 3 + c], term.dquat[c] = b[3 + c] - a[3 + c];
          term.eta = link.maxDistanceToPoint(origin);
          if (term.translation_rate != 0)
            for (int c = 0; c < 3; ++c) term.value_rounding += valueRounding(std::max(std::abs(a[c]), std::abs(b[c])));
          break;
        }
        case JointType::Fixed: break;
      }
    }
  }
}

namespace {

// Where Newton's method on the chord form starts: the root in [lo, end] of the quintic model
// q(Δ) = slope Δ − cubic Δ³ + quintic Δ⁵ = budget, from lo = budget / slope (q(lo) ≤ budget).
// While no joint turns by more than π (Δ ≤ end), every chord 2 sin(x/2) ≤ x − x³/24 + x⁵/1920
// (the series of sin cut after a positive term), so q bounds the chord form from above and
// its root is feasible; it is within 10⁻⁵ of the chord form's root while the turns stay
// below about a radian, where Newton's method on the chord form then stops after one
// evaluation instead of three or four. q is concave and increasing on x ≤ π (per joint,
// 1 − x²/8 + x⁴/384 > 0 and −x/4 + x³/96 ≤ 0), so its own Newton iteration started below the
// root stays below it.
double quinticRoot(double lo, double budget, double slope, double cubic, double quintic, double end) {
  double d = lo;
  for (int iteration = 0; iteration < 8 && d < end; ++iteration) {
    const double d2 = d * d;
    const double model = d * (slope - d2 * (cubic - d2 * quintic));
    const double model_slope = slope - d2 * (3 * cubic - 5 * quintic * d2);
    if (!(model_slope > 0) || !(budget > model)) break;
    const double next = std::min(end, d + (budget - model) / model_slope);
    if (!(next > d * (1 + 1e-9))) break;
    d = next;
  }
  return d;
}

}  // namespace

int JointSegmentBound::sharedJoints(int link_a, int link_b) const {
  if (link_a < 0 || link_b < 0) return 0;
  const std::vector<int>& a = path_[link_a];
  const std::vector<int>& b = path_[link_b];
  std::size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  return static_cast<int>(n);
}

double JointSegmentBound::bound(int link, double delta, BoundForm form) const { return sumTerms(link, 0, delta, form); }

double JointSegmentBound::pairValueRounding(int link_a, int link_b) const {
  const int first = sharedJoints(link_a, link_b);
  double sum = 0;
  for (int k : {link_a, link_b}) {
    if (k < 0) continue;
    if (!prepared(k, first)) return std::numeric_limits<double>::infinity();
    const std::vector<Term>& terms = terms_[static_cast<std::size_t>(k)];
    for (std::size_t i = static_cast<std::size_t>(first); i < terms.size(); ++i) sum += terms[i].value_rounding;
    sum += placement_rounding_[static_cast<std::size_t>(k)];
  }
  return sum;
}

double JointSegmentBound::pairBound(int link_a, int link_b, double delta, BoundForm form) const {
  if (link_b < 0) return bound(link_a, delta, form);
  const int shared = sharedJoints(link_a, link_b);
  return sumTerms(link_a, shared, delta, form) + sumTerms(link_b, shared, delta, form);
}

double JointSegmentBound::sumTerms(int link, int first, double delta, BoundForm form) const {
  // Terms that the last prepareLinks left out (a pair's shared joints): no finite bound.
  if (!prepared(link, first)) return std::numeric_limits<double>::infinity();
  double sum = 0;
  delta = std::max(0.0, delta);
  const std::vector<Term>& terms = terms_[link];
  for (std::size_t i = static_cast<std::size_t>(first); i < terms.size(); ++i) {
    const Term& term = terms[i];
    sum += delta * term.translation_rate;
    double angle = delta * term.rotation_rate;
    if (term.floating) {
      double end[4];
      for (int c = 0; c < 4; ++c) end[c] = term.quat[c] + delta * term.dquat[c];
      angle = 2 * angleBetween(term.quat, end);  // the rotation turns by at most twice the quaternion arc
    }
    sum += (form == BoundForm::Chord ? chordOfAngle(angle) : angle) * term.eta;
  }
  return sum;
}

double JointSegmentBound::largestStep(int link, double budget, BoundForm form, double max_delta) const {
  return largestStep(link, -1, budget, form, max_delta);
}

double JointSegmentBound::largestStep(int link_a, int link_b, double budget, BoundForm form, double max_delta) const {
  if (!(max_delta > 0) || !(budget >= 0)) return 0;
  const auto sum = [&](double d) { return pairBound(link_a, link_b, d, form); };
  // The terms that count: all of a single link's; of a pair, those after the joints they share.
  const int first = sharedJoints(link_a, link_b);
  if (!prepared(link_a, first) || (link_b >= 0 && !prepared(link_b, first))) return 0;  // bound +∞
  const auto each_term = [&](auto&& visit) {
    for (int k : {link_a, link_b}) {
      if (k < 0) continue;
      const std::vector<Term>& terms = terms_[k];
      for (std::size_t i = static_cast<std::size_t>(first); i < terms.size(); ++i) visit(terms[i]);
    }
  };
  // Without floating joints every term is concave in Δ (linear, or a chord 2 sin(min(Δr, π)/2) η),
  // so Newton's method started below the root stays below it (the tangent lies above the
  // curve) and climbs to it: a few evaluations instead of bisection's forty. The start is the
  // root of the linear trajectory form, which is never above the chord form's root.
  bool concave = true;
  double slope = 0;  // d bound / dΔ at Δ = 0 (the trajectory form's constant slope)
  double cubic = 0;  // Σ η r³ / 24: chord(rΔ) ≥ rΔ − (rΔ)³/24 for every Δ ≥ 0
  double quintic = 0;  // Σ η r⁵ / 1920: chord(rΔ) ≤ rΔ − (rΔ)³/24 + (rΔ)⁵/1920 while rΔ ≤ π
  double max_rate = 0;  // the fastest joint's turning rate
  double ceiling = 0;  // Σ (translation over max_delta + chord(π) η): no chord exceeds chord(π) η ≈ 2η
  each_term([&](const Term& term) {
    concave = concave && !term.floating;
    slope += term.translation_rate + term.rotation_rate * term.eta;
    const double r2 = term.rotation_rate * term.rotation_rate;
    cubic += term.eta * term.rotation_rate * r2 / 24;
    quintic += term.eta * term.rotation_rate * r2 * r2 / 1920;
    max_rate = std::max(max_rate, term.rotation_rate);
    ceiling += term.translation_rate * max_delta + (term.rotation_rate > 0 ? kHalfTurnChord * term.eta : 0.0);
  });
  if (concave) {
    if (!(slope * max_delta > budget)) return max_delta;  // even the trajectory form fits
    // A budget of chord(π) η ≈ 2η (1 + 5e-14) or more for every turning joint: the chord form allows the whole step
    // however far they turn (Newton's method below would stop where the chords saturate, at
    // Δr = π, where its derivative vanishes: a joint turning several times crept by π/r).
    if (form == BoundForm::Chord && !(ceiling > budget) && sum(max_delta) <= budget) return max_delta;
    double lo = budget / slope;
    // Near an obstacle the steps are small and chord ≈ arc: when the cubic lower bound of the
    // chord form already exceeds the budget at lo (1 + 10⁻³), the chord root is below that,
    // and the trajectory root lo (feasible for both forms) is within 0.1 % of it: no
    // Newton step is needed.
    const double reach = lo * (1 + 1e-3);
    if (form == BoundForm::Trajectory || slope * reach - cubic * reach * reach * reach > budget) {
      while (lo > 0 && sum(lo) > budget) lo *= 1 - 1e-12;  // rounding: back off to a step that holds
      return lo;
    }
    // The chord bound and its derivative at Δ (a chord term's derivative is r η cos(Δr/2)
    // before it saturates at Δr = π, 0 after).
    const auto evaluate = [&](double d, double& value, double& derivative) {
      value = 0, derivative = 0;
      each_term([&](const Term& term) {
        const double angle = d * term.rotation_rate;
        value += d * term.translation_rate + chordOfAngle(angle) * term.eta;
        derivative += term.translation_rate + (angle < kPi ? term.rotation_rate * term.eta * chordSlope(angle) : 0.0);
      });
    };
    double value, derivative;
    const double start = quinticRoot(lo, budget, slope, cubic, quintic, std::min(max_delta, kPi / max_rate));
    evaluate(start, value, derivative);
    if (value <= budget) {
      lo = start;
    } else {  // the model's root lost to rounding: start from the trajectory root
      evaluate(lo, value, derivative);
    }
    while (lo > 0 && value > budget) lo *= 1 - 1e-12, evaluate(lo, value, derivative);  // rounding
    // Up to 24 steps: where several fast joints' chords saturate one after another the bound
    // is nearly flat and the steps creep (an audit found multi-turn UR5 steps 5 % short of the
    // root after 8); each step is one evaluation of the series above.
    for (int iteration = 0; iteration < 24; ++iteration) {
      if (!(derivative > 0) || !(budget > value)) break;
      const double next = std::min(max_delta, lo + (budget - value) / derivative);
      if (!(next > lo * (1 + 1e-5))) break;  // converged: the next step would gain < 10⁻⁵
      double next_value, next_derivative;
      evaluate(next, next_value, next_derivative);
      if (next_value > budget) break;  // rounding at the root: keep the last step that holds
      lo = next, value = next_value, derivative = next_derivative;
    }
    return lo;
  }
  if (sum(max_delta) <= budget) return max_delta;
  double lo = 0, hi = max_delta;  // sum(lo) ≤ budget < sum(hi)
  while (hi - lo > 1e-12 * max_delta) {
    const double mid = 0.5 * (lo + hi);
    (sum(mid) <= budget ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace cdist::robot
