#pragma once
// Internal: the screw axis of a DISP query in the model's own (centred) coordinates.
//
// With y a centred body point, its displacement between the placements q0 and q1 is
//     q1(y + c) − q0(y + c) = R0 [(Rb − I) y + tb],   Rb = R0ᵀ R1,
//     tb = R0ᵀ (t1 − t0) + (Rb − I) c = R0ᵀ (q1(c) − q0(c)),
// so ‖displacement‖ is that of the body-frame motion y ↦ Rb y + tb, whose screw axis lies in
// body coordinates: the hull vertex farthest from it realises DISP (Eq. 3). This is
// decomposeScrew without the angle itself (only sin(θ/2) is needed), so no trigonometry.

#include <cmath>

#include <cdist/pose.hpp>

#include "centre_offset.hpp"

namespace cdist::detail {

struct BodyScrew {
  Mat3 D;                    // Rb − I, Rb = R0ᵀ R1 the body-frame relative rotation
  Vec3 tb;                   // body-frame translation (centred coordinates)
  Vec3 axis_point;           // point of the axis closest to the centre
  Vec3 axis_direction;       // unit
  double two_sin_half = 0;   // 2 sin(θ/2) = ‖Rb − I‖ (spectral norm)
  double translation = 0;    // d, along the axis
  bool usable_axis = false;  // false: no rotation, or the axis is beyond floating range

  // `size`: the model's size (centreOffset decides from it whether to compensate).
  BodyScrew(const Pose& q0, const Pose& q1, const Vec3& centre, double size) {
    const Mat3 R0t = q0.linear().transpose();
    // Rb − I = R0ᵀ (R1 − R0) and tb = R0ᵀ (q1(c) − q0(c)): formed from the differences, whose
    // rounding shrinks with the motion, not as R0ᵀ R1 − I, which carries ~1e-16 whatever
    // the motion (a model 1e6 from its frame's origin translated by 1 was 1.5e-11 off).
    const Mat3 dR = q1.linear() - q0.linear();
    D = R0t * dR;
    tb = R0t * centreOffset(q0, q1, dR, centre, size);
    // The quaternion (w, v) of Rb up to a positive scale: v ∥ axis, w/|v| = cot(θ/2), w ≥ 0.
    // Away from θ = π it is (1 + trace, antisymmetric part) = 4 w_unit (w_unit, v_unit) with
    // no square root or division (the query waits for this); near π (1 + trace = 4 w_unit²
    // small) that form loses precision and Eigen's conversion, which works from the largest
    // diagonal entry there, takes over.
    double w = 4.0 + D.trace();  // 1 + trace(Rb)
    Vec3 v(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));  // I's part cancels
    if (!(w > 0.25)) {  // θ beyond ~151°
      const Eigen::Quaterniond q(Mat3(Mat3::Identity() + D));
      w = std::abs(q.w());
      v = q.w() < 0 ? Vec3(-q.vec()) : Vec3(q.vec());
    }
    const double vv = v.squaredNorm();
    two_sin_half = 2.0 * std::sqrt(vv / (vv + w * w));
    if (!(vv > 0)) return;
    // The axis point from v and 1/‖v‖² alone, so that its chain of dependent operations
    // (which the query waits for) holds one division and no square root; the unit
    // direction, which needs the square root, is computed alongside.
    const double inv_vv = 1.0 / vv, inv_v = std::sqrt(inv_vv);
    axis_direction = v * inv_v;
    const double v_tb = v.dot(tb);
    translation = v_tb * inv_v;
    const Vec3 t_perp = tb - (v_tb * inv_vv) * v;
    axis_point = 0.5 * (t_perp + (w * inv_vv) * v.cross(t_perp));
    usable_axis = axis_point.allFinite() && axis_point.squaredNorm() < 1e200;
  }
};

}  // namespace cdist::detail
