#pragma once
// Exact closest points between points, segments and triangles (after Ericson, "Real-Time
// Collision Detection", §5.1). Every function returns the squared distance of two points it
// actually constructs (one on each primitive), so its value is never below the true minimum
// by more than rounding; the minimum over the candidates is the exact minimum.
#include <cdist/pose.hpp>

#include <algorithm>
#include <cmath>

namespace cdist::ccd::detail {

/// The point of segment uv closest to p.
inline Vec3 closestOnSegment(const Vec3& p, const Vec3& u, const Vec3& v) {
  const Vec3 e = v - u;
  const double len = e.squaredNorm();
  const double s = len > 0 ? std::clamp(e.dot(p - u) / len, 0.0, 1.0) : 0.0;
  return u + s * e;
}

/// The point of a thin triangle (a, b, c) closest to p: the nearest of its three edges' points
/// and, where p's foot lies inside, the foot. The foot is found in the frame of the longest
/// edge and the third corner's offset from it, where the triangle's coordinates are known to
/// rounding of its size however thin it is (Ericson's regions are not: see closestOnTriangle).
inline Vec3 closestOnThinTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 best = closestOnSegment(p, a, b);
  double best_d = (p - best).squaredNorm();
  for (const Vec3& q : {closestOnSegment(p, b, c), closestOnSegment(p, c, a)}) {
    const double d = (p - q).squaredNorm();
    if (d < best_d) best_d = d, best = q;
  }
  // The longest edge u→v and the third corner w: w's foot on uv lies between u and v.
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  const Vec3 &u = bc >= ab && bc >= ca ? b : ca >= ab ? c : a;
  const Vec3 &v = &u == &a ? b : &u == &b ? c : a;
  const Vec3 &w = &u == &a ? c : &u == &b ? a : b;
  const double length = (v - u).norm();
  if (!(length > 0)) return best;
  const Vec3 along = (v - u) / length;
  const double wx = along.dot(w - u);
  const Vec3 offset = (w - u) - wx * along;
  const double height = offset.norm();
  if (!(height > 0)) return best;
  const Vec3 across = offset / height;
  // The triangle is (0, 0), (length, 0), (wx, height) in that frame, counter-clockwise.
  const double x = along.dot(p - u), y = across.dot(p - u);
  if (y >= 0 && (wx - length) * y - height * (x - length) >= 0 && height * x - wx * y >= 0) {
    const Vec3 foot = u + x * along + y * across;
    if ((p - foot).squaredNorm() < best_d) best = foot;
  }
  return best;
}

/// The point of triangle (a, b, c) closest to p (Ericson 5.1.5). Ericson's region tests lose
/// precision on a sliver whose smallest height is sin × its longest edge: measured, 2e-13 of
/// the triangle's size at sin = 1e-4, 4.6e-11 at 1e-5, 1.5e-8 at 1e-6 and the whole size at
/// 1e-13 (rounding only, 3e-16, at 1e-3). Triangles thinner than 1e-3 go to
/// closestOnThinTriangle, exact to rounding of the size.
inline Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const double longest = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(ab.cross(ac).squaredNorm() > 1e-6 * longest * longest)) return closestOnThinTriangle(p, a, b, c);
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Vec3(a + (d1 / den) * ab) : a;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Vec3(a + (d2 / den) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Vec3(b + ((d4 - d3) / den) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  const double v = vb / sum, w = vc / sum;
  return a + v * ab + w * ac;
}

/// Closest points of segments p1q1 and p2q2 (Ericson 5.1.9); returns the squared distance.
/// For nearly parallel segments (under 0.01 rad) the unclamped parameter of the first one is
/// written with cross products, s = (d1 × d2)·(d2 × r) / |d1 × d2|² (Lagrange's identity for
/// Ericson's (bf − ce) / (ae − b²)): there ae − b² cancels (two long edges 3e-8 rad apart: 20 %
/// off), and a wrong s put the points far from the crossing, overstating the distance.
inline double segmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1, Vec3& c2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) {
    s = t = 0;
  } else if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), classic = a * e - b * b;
      if (classic > 1e-4 * a * e) {
        // Over 0.01 rad apart: ae − b² is off by at most ulps / 1e-4, well within 1e-11.
        s = std::clamp((b * f - c * e) / classic, 0.0, 1.0);
      } else {
        const Vec3 n = d1.cross(d2);
        const double denom = n.squaredNorm();
        s = denom > 0 ? std::clamp(n.dot(d2.cross(r)) / denom, 0.0, 1.0) : 0.0;
      }
      t = d2.dot(r + s * d1) / e;
      if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
  return (c1 - c2).squaredNorm();
}

/// Whether segment pq crosses the plane through `a` with normal n (n need not be unit), its
/// ends strictly on opposite sides; the crossing point in x.
inline bool crossesPlane(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& n, Vec3& x) {
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (!((dp < 0 && dq > 0) || (dp > 0 && dq < 0))) return false;
  x = p + (dp / (dp - dq)) * (q - p);
  return true;
}

/// Closest points of segment pq and triangle (a, b, c); returns the squared distance.
/// cs is on the segment, ct on the triangle.
inline double segmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& cs,
                              Vec3& ct) {
  double best = 1e300;
  auto consider = [&](const Vec3& s_point, const Vec3& t_point) {
    const double d = (s_point - t_point).squaredNorm();
    if (d < best) best = d, cs = s_point, ct = t_point;
  };
  consider(p, closestOnTriangle(p, a, b, c));
  consider(q, closestOnTriangle(q, a, b, c));
  Vec3 u, v;
  const Vec3* corners[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    segmentSegment(p, q, *corners[i], *corners[(i + 1) % 3], u, v);
    consider(u, v);
  }
  // A segment crossing the triangle's plane: its crossing point (distance 0 if inside).
  if (Vec3 x; crossesPlane(p, q, a, (b - a).cross(c - a), x)) consider(x, closestOnTriangle(x, a, b, c));
  return best;
}

/// Squared distance of point p to the rectangle [0, l0] × [0, l1] in the plane z = 0 (its own
/// coordinates): a clamp.
inline double pointRectangle(const Vec3& p, double l0, double l1) {
  const double dx = p.x() - std::clamp(p.x(), 0.0, l0), dy = p.y() - std::clamp(p.y(), 0.0, l1);
  return dx * dx + dy * dy + p.z() * p.z();
}

/// Squared distance of segment pq to the same rectangle: the least of the endpoints' distances
/// (pointRectangle), the segment's distances to the four edges, and 0 where it crosses the
/// plane inside the rectangle. A segment–convex polygon pair is closest at one of these, so
/// this equals the distance to the rectangle's two triangles at two thirds of the cost or less.
inline double segmentRectangle(const Vec3& p, const Vec3& q, double l0, double l1) {
  double best = std::min(pointRectangle(p, l0, l1), pointRectangle(q, l0, l1));
  if ((p.z() < 0 && q.z() > 0) || (p.z() > 0 && q.z() < 0)) {
    const Vec3 x = p + (p.z() / (p.z() - q.z())) * (q - p);
    best = std::min(best, pointRectangle(Vec3(x.x(), x.y(), 0.0), l0, l1));
  }
  const Vec3 corner[4] = {Vec3(0, 0, 0), Vec3(l0, 0, 0), Vec3(l0, l1, 0), Vec3(0, l1, 0)};
  Vec3 u, v;
  for (int i = 0; i < 4; ++i) best = std::min(best, segmentSegment(p, q, corner[i], corner[(i + 1) % 4], u, v));
  return best;
}

}  // namespace cdist::ccd::detail
