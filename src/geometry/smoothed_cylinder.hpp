// The cylinder as the contact law sees it: the same rims, with each face a shallow spherical dome
// and the band a shallow barrel, so that its support function is smooth (docs/contact_point.md).
//
// A flat face or band makes the support point jump across the whole face (2R) or band (L) as the
// direction tilts through the face or band normal, and the depth of a contact a kinked function of
// the poses. Within an angle epsilon of those directions the smoothed body replaces the face by
// the sphere through its rim that meets the band at the angle epsilon (radius R / sin epsilon,
// height R tan(epsilon/2) above the face) and the band by the arc through both rims that meets the
// face at that angle (radius (L/2) / sin epsilon, bulge (L/2) tan(epsilon/2)). Outside those cones
// the support point is a rim point and the support function is the cylinder's own, exactly.
#pragma once

#include <cmath>

#include "geometry/cylinder.hpp"

namespace cylpack {

// A smoothing angle epsilon as its sine, cosine and 1 - cosine (kept to full precision).
struct SmoothingAngle {
    double angle = 0.0;
    double sine = 0.0;
    double cosine = 1.0;
    double one_minus_cosine = 0.0;
};

// The angles stay below 0.5 rad (contact/smoothed_contact.hpp caps them there): from the Taylor
// series of sin(angle / 2), whose first omitted term is below 1e-17 of it at 0.25, and
// sin = 2 sin(a/2) cos(a/2), 1 - cos = 2 sin^2(a/2); three libm calls elsewhere.
CYLPACK_HD SmoothingAngle smoothing_angle(double angle) {
    double half_sine, half_cosine;
    if (std::fabs(angle) <= 0.5) {
        const double x = 0.5 * angle, x2 = x * x;
        half_sine =
            x *
            (1.0 +
             x2 * (-1.0 / 6.0 +
                   x2 * (1.0 / 120.0 +
                         x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0 + x2 * (-1.0 / 39916800.0))))));
        half_cosine = std::sqrt(1.0 - half_sine * half_sine);
    } else {
        half_sine = std::sin(0.5 * angle);
        half_cosine = std::cos(0.5 * angle);
    }
    const double one_minus_cosine = 2.0 * half_sine * half_sine;
    return {angle, 2.0 * half_sine * half_cosine, 1.0 - one_minus_cosine, one_minus_cosine};
}

// The angles of one body: of its faces' domes and of its band's barrel.
struct FlatSmoothing {
    SmoothingAngle face, band;
};

CYLPACK_HD FlatSmoothing flat_smoothing(double angle) {
    return {smoothing_angle(angle), smoothing_angle(angle)};
}

// Where the support point lies for a direction: on a dome, on the barrel or on a rim.
enum class SupportZone : unsigned char { dome, barrel, rim };

// The support of the smoothed cylinder in a unit direction n, about its centre (body at the
// origin, unit axis a; m). `point` is the support point, `extent` = n . point the support function;
// along = n . a, across = |n x a|, radial the unit part of n across the axis (where across > 0).
struct SmoothedSupport {
    double extent = 0.0;
    Vec3 point;
    SupportZone zone = SupportZone::rim;
    double along = 0.0, across = 0.0;
    Vec3 radial;
};

CYLPACK_HD SmoothedSupport smoothed_support(const Cylinder& c, Vec3 a, Vec3 n,
                                            const FlatSmoothing& s) {
    SmoothedSupport out;
    const double half_length = 0.5 * c.length;
    const double along = dot(n, a);
    const Vec3 across_vector = n - along * a;
    const double across = norm(cross(n, a));
    const double abs_along = std::fabs(along);
    const double sign = along >= 0.0 ? 1.0 : -1.0;
    out.along = along;
    out.across = across;
    if (across > 0.0) out.radial = across_vector / across;
    if (across <= s.face.sine) {
        // Dome: the sphere of radius R / sin(eps) through the rim, centred on the axis.
        const double rho = c.radius / s.face.sine;
        const double one_minus_along = across * across / (1.0 + abs_along);
        // 1 - |along| cos(eps) and |along| - cos(eps), without cancellation.
        const double gap = one_minus_along + abs_along * s.face.one_minus_cosine;
        const double lift = s.face.one_minus_cosine - one_minus_along;
        out.zone = SupportZone::dome;
        out.extent = half_length * abs_along + rho * gap;
        out.point = (sign * half_length) * a + rho * (across_vector + (sign * lift) * a);
    } else if (abs_along <= s.band.sine) {
        // Barrel: the arc of radius (L/2) / sin(eps) through both rims, revolved about the axis.
        const double rho = half_length / s.band.sine;
        const double one_minus_across = along * along / (1.0 + across);
        const double gap = one_minus_across + across * s.band.one_minus_cosine;
        const double bulge = s.band.one_minus_cosine - one_minus_across;  // across - cos(eps)
        out.zone = SupportZone::barrel;
        out.extent = c.radius * across + rho * gap;
        out.point = c.radius * out.radial + rho * (bulge * out.radial + along * a);
    } else {
        out.zone = SupportZone::rim;
        out.extent = half_length * abs_along + c.radius * across;
        out.point = (sign * half_length) * a + c.radius * out.radial;
    }
    return out;
}

// The derivative of the support point with respect to the direction (the radii of curvature of
// the support surface there, m) as a quadratic form on two unit tangent vectors e, f of the unit
// sphere at n: e . (d point / d n) f. A rim point has curvature radius R / across around the axis
// only; a dome R / sin(eps) in every direction; a barrel (L/2) / sin(eps) along the axis and
// R / across + rho (1 - cos(eps) / across) around it.
CYLPACK_HD double support_curvature(const Cylinder& c, Vec3 a, Vec3 n, const SmoothedSupport& sp,
                                    const FlatSmoothing& s, Vec3 e, Vec3 f) {
    if (sp.zone == SupportZone::dome) return (c.radius / s.face.sine) * dot(e, f);
    const Vec3 around = cross(a, sp.radial);  // unit: radial is across the axis
    const double around_e = dot(around, e), around_f = dot(around, f);
    if (sp.zone == SupportZone::rim) return (c.radius / sp.across) * around_e * around_f;
    const double rho = 0.5 * c.length / s.band.sine;
    const Vec3 meridian = cross(n, around);
    const double one_minus_across = sp.along * sp.along / (1.0 + sp.across);
    const double bulge = s.band.one_minus_cosine - one_minus_across;  // across - cos(eps)
    return rho * dot(meridian, e) * dot(meridian, f) +
           (c.radius / sp.across + rho * bulge / sp.across) * around_e * around_f;
}

// d extent / d epsilon at a fixed direction (m per rad) for the dome or barrel that holds the
// support point; zero on a rim. Dome: R (|along| - cos eps) / sin^2 eps; barrel: the same with
// L/2 and across. Both are R / 2 or L / 4 at the dome's top or the barrel's middle.
CYLPACK_HD double extent_angle_derivative(const Cylinder& c, const SmoothedSupport& sp,
                                          const FlatSmoothing& s) {
    if (sp.zone == SupportZone::dome) {
        const double one_minus_along = sp.across * sp.across / (1.0 + std::fabs(sp.along));
        return c.radius * (s.face.one_minus_cosine - one_minus_along) / (s.face.sine * s.face.sine);
    }
    if (sp.zone == SupportZone::barrel) {
        const double one_minus_across = sp.along * sp.along / (1.0 + sp.across);
        return 0.5 * c.length * (s.band.one_minus_cosine - one_minus_across) /
               (s.band.sine * s.band.sine);
    }
    return 0.0;
}

}  // namespace cylpack
