// The inside of a vertical tube (a concave cylindrical wall, axis along z): the exact contact of a
// cylinder against it, one point contact per rim.
//
// A point p of the particle is outside the tube by |p_xy - c| - R_t (c the axis, R_t the inner
// radius). |p_xy - c| is convex in p, so its maximum over the convex cylinder lies at an extreme
// point, on one of the two rim circles; each rim's maximum of it, where it exceeds R_t, is a
// point contact (a vertical cylinder against the wall touches along a line of the band and has
// two, one per rim, which share its load). The rim's projection on the xy plane is an ellipse of
// semi-axes R and R |a_z|, and the distance from c to it can have two local maxima: a face turned
// towards the wall spans it like a chord and reaches out at both ends. The contact is the rim's
// global maximum (of two equal ones, the first in the rim angle's order), so the deeper end
// carries the load and the other is not a contact of its own: a face pressed flat against the
// tube rocks between its two ends as a flat face on the point law does on the floor.
//
// The force acts at the deepest point along the horizontal radial normal, and the depth of each
// rim is a maximum over the rim angle, whose gradient (the envelope theorem) is that normal at
// that point: the contact forces and torques are the gradient of the Hertz energy of the depths,
// so the exact contact conserves energy; material.flat_smoothing does not apply to it. The
// depth stays continuous where the deepest point changes ends (a maximum of continuous
// functions); there the point jumps, a kink of the potential as where a pair's deepest point
// jumps between rims (docs/contact_point.md).
#pragma once

#include <cmath>

#include "contact/contact_geometry.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack {

struct Tube {
    double axis_x = 0.0, axis_y = 0.0;  // m, world: where the axis crosses z = 0
    double radius = 0.0;                // inner radius R_t, m
};

// Whether a particle whose centre is at `centre` (m) with bounding radius r (m) can touch the
// tube: not while its bounding sphere lies inside, within R_t - r of the axis.
CYLPACK_HD bool tube_wall_may_touch(const Tube& tube, Vec3 centre, double bounding_radius) {
    const double dx = centre.x - tube.axis_x, dy = centre.y - tube.axis_y;
    return std::sqrt(dx * dx + dy * dy) + (1.0 + 1e-9) * bounding_radius >= tube.radius;
}

namespace tube_detail {

// |h(theta)|^2 with h(theta) = q + R (u cos theta + v sin theta), 2-D vectors: the squared
// horizontal distance from the axis of the rim point at angle theta.
CYLPACK_HD double rim_distance_squared(double theta, double qx, double qy, double ux, double uy,
                                       double vx, double vy, double radius) {
    const double c = std::cos(theta), s = std::sin(theta);
    const double hx = qx + radius * (ux * c + vx * s), hy = qy + radius * (uy * c + vy * s);
    return hx * hx + hy * hy;
}

// Newton's method on d|h|^2/dtheta = 0 from theta, each step clamped to `limit`: the local
// maximum of |h| whose basin holds theta.
CYLPACK_HD double refine_rim_angle(double theta, double qx, double qy, double ux, double uy,
                                   double vx, double vy, double radius, double limit) {
    for (int iteration = 0; iteration < 30; ++iteration) {
        const double c = std::cos(theta), s = std::sin(theta);
        const double rx = radius * (ux * c + vx * s), ry = radius * (uy * c + vy * s);  // h - q
        const double hx = qx + rx, hy = qy + ry;
        const double dx = radius * (-ux * s + vx * c), dy = radius * (-uy * s + vy * c);  // h'
        const double first = hx * dx + hy * dy;                         // (|h|^2)' / 2
        const double second = dx * dx + dy * dy - (hx * rx + hy * ry);  // (|h|^2)'' / 2
        double step = second < 0.0 ? -first / second : (first > 0.0 ? limit : -limit);
        if (step > limit) step = limit;
        if (step < -limit) step = -limit;
        theta += step;
        if (std::fabs(step) <= 1e-15) break;
    }
    return theta;
}

// The rim angle of the global maximum of |h|: every local maximum of 32 samples (there are at
// most two: the distance from a point to an ellipse has at most two local maxima) refined by
// Newton's method, and the largest refined one; refining only the best sample would take the
// lower maximum where the two are within the samples' resolution, a jump of the depth.
CYLPACK_HD double deepest_rim_angle(double qx, double qy, double ux, double uy, double vx,
                                    double vy, double radius) {
    constexpr int samples = 32;
    constexpr double two_pi = 6.283185307179586476925286766559;
    constexpr double spacing = two_pi / samples;
    double value[samples];
    int best = 0;
    for (int k = 0; k < samples; ++k) {
        value[k] = rim_distance_squared(spacing * k, qx, qy, ux, uy, vx, vy, radius);
        if (value[k] > value[best]) best = k;
    }
    double theta = refine_rim_angle(spacing * best, qx, qy, ux, uy, vx, vy, radius, spacing);
    double deepest = rim_distance_squared(theta, qx, qy, ux, uy, vx, vy, radius);
    for (int k = 0; k < samples; ++k) {
        const double before = value[(k + samples - 1) % samples];
        const double after = value[(k + 1) % samples];
        if (k == best || !(value[k] >= before && value[k] > after)) continue;
        const double candidate =
            refine_rim_angle(spacing * k, qx, qy, ux, uy, vx, vy, radius, spacing);
        const double distance = rim_distance_squared(candidate, qx, qy, ux, uy, vx, vy, radius);
        if (distance > deepest) {
            deepest = distance;
            theta = candidate;
        }
    }
    return theta;
}

}  // namespace tube_detail

// The contact of one rim (rim 0 at the face -L/2 a, rim 1 at +L/2 a) with the tube: the deepest
// point of the rim outside it, overlap = |p_xy - c| - R_t > 0, normal horizontal and radial (from
// the particle into the wall), point at mid-depth (contact_geometry.hpp), label edge-plane.
CYLPACK_HD ContactGeometry collide_tube_rim(const Cylinder& cylinder, const Pose& pose,
                                            const Tube& tube, int rim) {
    ContactGeometry result;
    const Vec3 a = normalized(axis(pose));
    const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * cylinder.length) * a;
    // u horizontal and normal to the axis, v = a x u: the rim is face + R (u cos t + v sin t).
    Vec3 u{-a.y, a.x, 0.0};
    const double horizontal = std::sqrt(u.x * u.x + u.y * u.y);
    u = horizontal > 1e-300 ? (1.0 / horizontal) * u : Vec3{1.0, 0.0, 0.0};
    const Vec3 v = cross(a, u);
    const double theta = tube_detail::deepest_rim_angle(face.x - tube.axis_x, face.y - tube.axis_y,
                                                        u.x, u.y, v.x, v.y, cylinder.radius);
    const Vec3 deepest = face + cylinder.radius * (std::cos(theta) * u + std::sin(theta) * v);
    const double hx = deepest.x - tube.axis_x, hy = deepest.y - tube.axis_y;
    const double distance = std::sqrt(hx * hx + hy * hy);
    const double overlap = distance - tube.radius;
    if (!(overlap > 0.0)) return result;  // also refuses NaN input
    result.touching = true;
    result.overlap = overlap;
    result.normal = {hx / distance, hy / distance, 0.0};
    result.point = deepest - (0.5 * overlap) * result.normal;
    result.scenario = Scenario::edge_plane;
    return result;
}

}  // namespace cylpack
