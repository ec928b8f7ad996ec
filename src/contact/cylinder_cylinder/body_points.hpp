// Points of one posed cylinder, and of the two axis segments: the support point, membership of
// the closed body, the nearest point of the body, and the closest points of two segments. The
// overlap witnesses and the contact points are built from them.
#pragma once

#include <cmath>

#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// Support point (world) of a posed cylinder in direction u; where the support set is a face or a
// band line, its centre.
CYLPACK_HD Vec3 support_point(const Cylinder& c, Vec3 centre, Vec3 a, Vec3 u) {
    const double along = dot(u, a);
    const Vec3 radial = normalized(u - along * a);
    const double sign = along > feature_angle_tolerance    ? 1.0
                        : along < -feature_angle_tolerance ? -1.0
                                                           : 0.0;
    return centre + (sign * 0.5 * c.length) * a + c.radius * radial;
}

// Whether point q (world, relative to i's centre) lies in the closed cylinder of the given centre
// (same frame) and unit axis.
CYLPACK_HD bool contains(const Cylinder& c, Vec3 centre, Vec3 a, Vec3 q) {
    const Vec3 r = q - centre;
    const double along = dot(r, a);
    return std::fabs(along) <= 0.5 * c.length && norm_squared(r - along * a) <= c.radius * c.radius;
}

// Nearest point of the solid cylinder (centre, unit axis a) to q: the cylinder is the product of
// the segment |z| <= L/2 along a and the disk of radius R across it, so each is clamped apart.
CYLPACK_HD Vec3 nearest_point(const Cylinder& c, Vec3 centre, Vec3 a, Vec3 q) {
    const Vec3 r = q - centre;
    const double along = dot(r, a);
    const Vec3 across = r - along * a;
    const double rho_squared = norm_squared(across);
    const double half = 0.5 * c.length;
    const double z = along > half ? half : along < -half ? -half : along;
    const double shrink =
        rho_squared > c.radius * c.radius ? c.radius / std::sqrt(rho_squared) : 1.0;
    return centre + z * a + shrink * across;
}

// Closest points of segments p0 + s u (|s| <= hu) and q0 + t v (|t| <= hv), unit u, v, not parallel
// (Ericson, Real-Time Collision Detection, 5.1.9).
CYLPACK_HD void closest_points_of_segments(Vec3 p0, Vec3 u, double hu, Vec3 q0, Vec3 v, double hv,
                                           Vec3& on_p, Vec3& on_q) {
    const Vec3 r = p0 - q0;
    const double b = dot(u, v), c = dot(u, r), f = dot(v, r);
    const double denominator = 1.0 - b * b;
    double s = denominator > 1e-300 ? clamp((b * f - c) / denominator, -hu, hu) : 0.0;
    double t = b * s + f;
    if (t < -hv || t > hv) {
        t = clamp(t, -hv, hv);
        s = clamp(b * t - c, -hu, hu);
    }
    on_p = p0 + s * u;
    on_q = q0 + t * v;
}

}  // namespace cylpack::detail
