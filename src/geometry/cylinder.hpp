// Shape of a flat-ended circular cylinder (radius R, length L) and its pose in the world.
#pragma once

#include <numbers>

#include "geometry/vec.hpp"

namespace cylpack {

// Radius R (m) of the two flat faces and band; length L (m) from face to face.
struct Cylinder {
    double radius = 0.0;
    double length = 0.0;
};

// Centre of mass (world, m) and orientation; the cylinder axis is body z.
struct Pose {
    Vec3 position;
    Quat orientation;
};

CYLPACK_HD double volume(Cylinder c) {
    return std::numbers::pi * c.radius * c.radius * c.length;
}
CYLPACK_HD double surface_area(Cylinder c) {
    return 2.0 * std::numbers::pi * c.radius * (c.radius + c.length);
}
CYLPACK_HD double aspect_ratio(Cylinder c) {
    return c.length / (2.0 * c.radius);
}

// The smaller of diameter and length, m: the thickness of a disk, the width of a rod.
CYLPACK_HD double smallest_dimension(Cylinder c) {
    return std::fmin(2.0 * c.radius, c.length);
}

// Radius of the smallest sphere about the centre that holds the cylinder.
CYLPACK_HD double bounding_radius(Cylinder c) {
    return std::sqrt(c.radius * c.radius + 0.25 * c.length * c.length);
}

// Diameter of the sphere of equal volume, d_p = (6 V / pi)^(1/3).
CYLPACK_HD double equivalent_sphere_diameter(Cylinder c) {
    return std::cbrt(6.0 * volume(c) / std::numbers::pi);
}

// The paper's volume-equivalent size d_p = (4 V / pi)^(1/3), so that V = pi d_p^3 / 4 (section 3;
// at L = D it equals D). Not the equal-volume sphere diameter above.
CYLPACK_HD double volume_equivalent_diameter(Cylinder c) {
    return std::cbrt(4.0 * volume(c) / std::numbers::pi);
}

// Wadell sphericity: surface of the equal-volume sphere over the cylinder's surface.
CYLPACK_HD double sphericity(Cylinder c) {
    const double d = equivalent_sphere_diameter(c);
    return std::numbers::pi * d * d / surface_area(c);
}

// Principal moments of inertia (kg m^2) about the centre, body frame, for density rho (kg/m^3):
// I_xx = I_yy = m (3R^2 + L^2) / 12 and I_zz = m R^2 / 2.
CYLPACK_HD Vec3 principal_inertia(Cylinder c, double density) {
    const double mass = density * volume(c);
    const double transverse = mass * (3.0 * c.radius * c.radius + c.length * c.length) / 12.0;
    return {transverse, transverse, 0.5 * mass * c.radius * c.radius};
}

// The cylinder of aspect ratio L/D whose volume equals pi d_p^3 / 4 (the paper's convention,
// DESIGN.md): D = d_p (L/D)^(-1/3), L = D (L/D). At L/D = 1, D = L = d_p.
CYLPACK_HD Cylinder equal_volume_cylinder(double volume_diameter, double length_over_diameter) {
    const double diameter = volume_diameter / std::cbrt(length_over_diameter);
    return {0.5 * diameter, diameter * length_over_diameter};
}

// World-frame axis of a posed cylinder (unit vector along body z).
CYLPACK_HD Vec3 axis(const Pose& pose) {
    return body_z(pose.orientation);
}

CYLPACK_HD Vec3 body_to_world(const Pose& pose, Vec3 body_point) {
    return pose.position + rotate(pose.orientation, body_point);
}
CYLPACK_HD Vec3 world_to_body(const Pose& pose, Vec3 world_point) {
    return rotate_inverse(pose.orientation, world_point - pose.position);
}

// Support function h(n) = max over the cylinder of n . (x - centre) for a unit direction n:
// (L/2)|n.a| + R sqrt(1 - (n.a)^2), with the root written as |n x a|, which keeps its digits
// next to a face normal where 1 - (n.a)^2 cancels.
CYLPACK_HD double support_extent(Cylinder c, Vec3 cylinder_axis, Vec3 n) {
    return 0.5 * c.length * std::fabs(dot(n, cylinder_axis)) +
           c.radius * norm(cross(n, cylinder_axis));
}

}  // namespace cylpack
