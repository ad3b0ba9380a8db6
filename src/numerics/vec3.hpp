#pragma once
// A plain 3-vector for the contact code: value type, inline, no allocation, so -O2 keeps it
// in registers. The native kernel stores positions structure-of-arrays (native/particles.hpp).
#include <cmath>

namespace graincal {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3& operator+=(Vec3& a, Vec3 b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
inline Vec3& operator-=(Vec3& a, Vec3 b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
// Component-wise choice: the compiler turns it into blends where `a ? b : c` on the struct
// stayed a branch and kept a loop from vectorising.
inline Vec3 select(bool pick_a, Vec3 a, Vec3 b) {
  return {pick_a ? a.x : b.x, pick_a ? a.y : b.y, pick_a ? a.z : b.z};
}

}  // namespace graincal
