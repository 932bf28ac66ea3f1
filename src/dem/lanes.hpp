// Lanes: a pack of kLanes doubles that arithmetic treats lane by lane (GCC/Clang vector
// extensions), so that the contact law, written once as a template, runs on one contact
// (double) or on kLanes contacts per instruction (Lanes). The compiler maps it onto the machine's
// SIMD registers (one AVX-512 register, two AVX2 ones, ...). Only the helpers that differ
// between the two cases live here: select, magnitude, square root, broadcast.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

// Without AVX-512 the compiler notes that passing a 64-byte vector by value has its own calling
// convention; every function here is inline in one translation unit's build flags, so no two
// conventions ever meet.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace dem {

inline constexpr int kLanes = 8;
using Lanes = double __attribute__((vector_size(8 * kLanes)));
using LaneMask = std::int64_t __attribute__((vector_size(8 * kLanes)));  // all ones: true

// Every lane v (a negative zero stays negative, as it would not through Lanes{} + v).
inline Lanes broadcast(double v) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l) r[l] = v;
  return r;
}

// c ? a : b, per lane.
inline double select(bool c, double a, double b) {
  return c ? a : b;
}
inline Lanes select(LaneMask c, Lanes a, Lanes b) {
  return c ? a : b;
}

// |x|, per lane.
inline double magnitude(double x) {
  return std::abs(x);
}
inline Lanes magnitude(Lanes x) {
  return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(x) &
                                 ~(LaneMask{} + std::numeric_limits<std::int64_t>::min()));
}

// Correctly rounded square root, per lane (one SIMD instruction where the target has it).
inline double root(double x) {
  return std::sqrt(x);
}
inline Lanes root(Lanes x) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);
  return r;
}

// Two packs side by side: every operation is two independent SIMD instructions, issued
// together, so that one pack's long square-root and division latencies overlap the other's work
// (three or four packs would spill registers).
struct Lanes2 {
  Lanes a, b;
};
struct LaneMask2 {
  LaneMask a, b;
};
inline Lanes2 operator+(const Lanes2& x, const Lanes2& y) {
  return {x.a + y.a, x.b + y.b};
}
inline Lanes2 operator-(const Lanes2& x, const Lanes2& y) {
  return {x.a - y.a, x.b - y.b};
}
inline Lanes2 operator*(const Lanes2& x, const Lanes2& y) {
  return {x.a * y.a, x.b * y.b};
}
inline Lanes2 operator/(const Lanes2& x, const Lanes2& y) {
  return {x.a / y.a, x.b / y.b};
}
inline Lanes2 operator+(const Lanes2& x, double s) {
  return {x.a + s, x.b + s};
}
inline Lanes2 operator*(const Lanes2& x, double s) {
  return {x.a * s, x.b * s};
}
inline Lanes2 operator*(double s, const Lanes2& x) {
  return {s * x.a, s * x.b};
}
inline Lanes2 operator/(double s, const Lanes2& x) {
  return {s / x.a, s / x.b};
}
inline Lanes2 operator-(double s, const Lanes2& x) {
  return {s - x.a, s - x.b};
}
inline LaneMask2 operator<(const Lanes2& x, const Lanes2& y) {
  return {x.a < y.a, x.b < y.b};
}
inline LaneMask2 operator>(const Lanes2& x, const Lanes2& y) {
  return {x.a > y.a, x.b > y.b};
}
inline LaneMask2 operator>(const Lanes2& x, double s) {
  return {x.a > s, x.b > s};
}
inline LaneMask2 operator&(const LaneMask2& x, const LaneMask2& y) {
  return {x.a & y.a, x.b & y.b};
}
inline Lanes2 select(const LaneMask2& c, const Lanes2& x, const Lanes2& y) {
  return {c.a ? x.a : y.a, c.b ? x.b : y.b};
}
inline Lanes2 root(const Lanes2& x) {
  return {root(x.a), root(x.b)};
}
inline Lanes2 magnitude(const Lanes2& x) {
  return {magnitude(x.a), magnitude(x.b)};
}
inline Lanes2 operator-(const Lanes2& x, double s) {
  return {x.a - s, x.b - s};
}
inline LaneMask2 operator<(const Lanes2& x, double s) {
  return {x.a < s, x.b < s};
}
inline LaneMask2 operator==(const Lanes2& x, double s) {
  return {x.a == s, x.b == s};
}
inline LaneMask2 operator|(const LaneMask2& x, const LaneMask2& y) {
  return {x.a | y.a, x.b | y.b};
}

// A number as R: itself for double, in every lane for Lanes and Lanes2 (for code written once
// over the number type, as the walls' contact geometry).
template <class R>
inline R splat(double v) {
  if constexpr (std::is_same_v<R, double>) {
    return v;
  } else if constexpr (std::is_same_v<R, Lanes>) {
    return broadcast(v);
  } else {
    return Lanes2{broadcast(v), broadcast(v)};
  }
}

// A 3-vector of either kind, for the templated law.
template <class R>
struct Vector3 {
  R x, y, z;
};
template <class R>
inline Vector3<R> operator+(const Vector3<R>& a, const Vector3<R>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class R>
inline Vector3<R> operator-(const Vector3<R>& a, const Vector3<R>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class R, class S>
inline Vector3<R> operator*(const Vector3<R>& a, S s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class R>
inline R dot(const Vector3<R>& a, const Vector3<R>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class R>
inline Vector3<R> cross(const Vector3<R>& a, const Vector3<R>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class R, class M>
inline Vector3<R> select(M c, const Vector3<R>& a, const Vector3<R>& b) {
  return {select(c, a.x, b.x), select(c, a.y, b.y), select(c, a.z, b.z)};
}

}  // namespace dem

#pragma GCC diagnostic pop
