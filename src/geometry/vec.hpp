// Small 3-vector and unit-quaternion value types shared by host and (later) device code.
#pragma once

#include <cmath>

#if defined(__CUDACC__)
#define CYLPACK_HD __host__ __device__ inline
#else
#define CYLPACK_HD inline
#endif

namespace cylpack {

struct Vec3 {
    double x = 0.0, y = 0.0, z = 0.0;
};

CYLPACK_HD Vec3 operator+(Vec3 a, Vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
CYLPACK_HD Vec3 operator-(Vec3 a, Vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
CYLPACK_HD Vec3 operator-(Vec3 a) {
    return {-a.x, -a.y, -a.z};
}
CYLPACK_HD Vec3 operator*(double s, Vec3 a) {
    return {s * a.x, s * a.y, s * a.z};
}
CYLPACK_HD Vec3 operator*(Vec3 a, double s) {
    return {s * a.x, s * a.y, s * a.z};
}
CYLPACK_HD Vec3 operator/(Vec3 a, double s) {
    return {a.x / s, a.y / s, a.z / s};
}
CYLPACK_HD Vec3& operator+=(Vec3& a, Vec3 b) {
    return a = a + b;
}
CYLPACK_HD Vec3& operator-=(Vec3& a, Vec3 b) {
    return a = a - b;
}
CYLPACK_HD Vec3& operator*=(Vec3& a, double s) {
    return a = s * a;
}

CYLPACK_HD double dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
CYLPACK_HD Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
CYLPACK_HD double norm_squared(Vec3 a) {
    return dot(a, a);
}
CYLPACK_HD double norm(Vec3 a) {
    return std::sqrt(dot(a, a));
}

// Unit vector along a; the zero vector stays zero rather than becoming NaN.
CYLPACK_HD Vec3 normalized(Vec3 a) {
    const double length = norm(a);
    return length > 0.0 ? a / length : Vec3{};
}

// Component of a perpendicular to the unit vector axis.
CYLPACK_HD Vec3 reject(Vec3 a, Vec3 axis) {
    return a - dot(a, axis) * axis;
}

// A unit vector perpendicular to the unit vector a, continuous except where a flips hemisphere
// of its largest component (Duff et al. 2017, "Building an orthonormal basis, revisited").
CYLPACK_HD void orthonormal_basis(Vec3 a, Vec3& u, Vec3& v) {
    const double sign = std::copysign(1.0, a.z);
    const double p = -1.0 / (sign + a.z);
    const double q = a.x * a.y * p;
    u = {1.0 + sign * a.x * a.x * p, sign * q, -sign * a.x};
    v = {q, sign + a.y * a.y * p, -a.y};
}

// Unit quaternion q = w + x i + y j + z k; rotate(q, v) takes body-frame v to the world frame.
struct Quat {
    double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

CYLPACK_HD Quat operator*(Quat a, Quat b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
CYLPACK_HD Quat conjugate(Quat q) {
    return {q.w, -q.x, -q.y, -q.z};
}
CYLPACK_HD double norm(Quat q) {
    return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}
CYLPACK_HD Quat normalized(Quat q) {
    const double length = norm(q);
    return {q.w / length, q.x / length, q.y / length, q.z / length};
}

// Rotation by angle (rad) about a unit axis.
CYLPACK_HD Quat quat_from_axis_angle(Vec3 axis, double angle) {
    const double s = std::sin(0.5 * angle);
    return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
}

// World-frame image of body-frame v: q v q*, expanded (v + 2w (r x v) + 2 r x (r x v)).
CYLPACK_HD Vec3 rotate(Quat q, Vec3 v) {
    const Vec3 r{q.x, q.y, q.z};
    const Vec3 t = 2.0 * cross(r, v);
    return v + q.w * t + cross(r, t);
}
// Body-frame image of world-frame v: q* v q.
CYLPACK_HD Vec3 rotate_inverse(Quat q, Vec3 v) {
    return rotate(conjugate(q), v);
}

// The world-frame direction of the body z axis, which is the cylinder axis.
CYLPACK_HD Vec3 body_z(Quat q) {
    return {2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
            1.0 - 2.0 * (q.x * q.x + q.y * q.y)};
}

// The shortest-arc unit quaternion that turns the body z axis onto the unit vector axis.
CYLPACK_HD Quat quat_from_z_to(Vec3 axis) {
    const double w = 1.0 + axis.z;
    if (w < 1e-12) return {0.0, 1.0, 0.0, 0.0};  // axis = -z: half turn about x
    return normalized(Quat{w, -axis.y, axis.x, 0.0});
}

}  // namespace cylpack
