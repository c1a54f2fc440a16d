#pragma once
// The little quaternion algebra the gimbal driver needs: unit quaternions (x, y, z, w) in double,
// shortest-path slerp and the angle between two orientations.
#include <cmath>

namespace strata::drivers::gimbal {

struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

inline double dot(const Quaternion& a, const Quaternion& b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
inline double norm(const Quaternion& q) { return std::sqrt(dot(q, q)); }
inline Quaternion normalized(const Quaternion& q) {
  const double n = norm(q);
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}
// Rotation angle (rad, 0..pi) taking a to b; q and -q are the same orientation.
inline double angle_between(const Quaternion& a, const Quaternion& b) {
  const double d = std::fabs(dot(normalized(a), normalized(b)));
  return 2.0 * std::acos(d > 1.0 ? 1.0 : d);
}
// Spherical interpolation of unit quaternions along the shorter arc, u in [0, 1].
inline Quaternion slerp(const Quaternion& a, Quaternion b, double u) {
  double d = dot(a, b);
  if (d < 0.0) {
    b = {-b.x, -b.y, -b.z, -b.w};
    d = -d;
  }
  double ka = 1.0 - u, kb = u;
  if (d < 0.9995) {  // otherwise the arc is so short that the linear blend (renormalised) is exact enough
    const double theta = std::acos(d);
    const double s = std::sin(theta);
    ka = std::sin((1.0 - u) * theta) / s;
    kb = std::sin(u * theta) / s;
  }
  return normalized({ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z, ka * a.w + kb * b.w});
}
// Pitch (rad, about body y) of a camera orientation: -pi/2 looks straight down (nadir) in FRD.
inline Quaternion from_pitch(double pitch_rad) { return {0.0, std::sin(pitch_rad / 2), 0.0, std::cos(pitch_rad / 2)}; }
// Yaw (rad, about z down: clockwise seen from above), then pitch: Rz(yaw) * Ry(pitch).
inline Quaternion from_yaw_pitch(double yaw_rad, double pitch_rad) {
  const double sy = std::sin(yaw_rad / 2), cy = std::cos(yaw_rad / 2), sp = std::sin(pitch_rad / 2), cp = std::cos(pitch_rad / 2);
  return {-sy * sp, cy * sp, sy * cp, cy * cp};
}

}  // namespace strata::drivers::gimbal
