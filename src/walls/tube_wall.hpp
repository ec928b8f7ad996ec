// The inside of a vertical tube (a concave cylindrical wall, axis along z): the exact contact of a
// cylinder against it, a point contact at each local maximum of a rim's distance from the axis.
//
// A point p of the particle is outside the tube by d(p) = |p_xy - c| - R_t (c the axis, R_t the
// inner radius). |p_xy - c| is convex in p, so its maximum over the convex cylinder lies at an
// extreme point, on one of the two rim circles. Along a rim, d(theta) is the distance from c to an
// ellipse (the rim's projection, semi-axes R and R |a_z|), which has one or two local maxima: a
// vertical cylinder against the wall touches along a line of its band, one maximum per rim, and a
// face turned towards the wall spans it like a chord and reaches out at both ends, two maxima of
// that rim, each a point contact of its own.
//
// Energy (Hertz, U(D) = (8/15) E* sqrt(R) D^(5/2) per contact): the energy of a rim is the integral
// over the level t of U'(t) times the number of arcs of the rim outside the tube by more than t,
// which is continuous and once differentiable in the pose however the arcs appear, merge and split.
// On a circle that number is the count of maxima above t less the count of minima above t, so the
// rim's energy is U(d_1) + U(d_2) - U(d_s) with d_s the higher of the two minima between two maxima
// (the saddle where their arcs join), and U(d_1) alone with one maximum. Each term's gradient is a
// point force at its own critical point along the horizontal radial normal (the envelope theorem):
// each maximum pushes the particle away from the wall, and the saddle, where it lies outside the
// tube, pulls it towards the wall with the elastic force of its depth. Without the saddle's term
// the energy would jump by U where a second maximum appears outside the tube; with only the
// deepest point of each rim the force would jump between the two ends of a face, a kink across
// which a face rocks (tests/tube_wall_test.cpp measures both).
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
// maximum of |h| (sense = +1) or minimum (sense = -1) whose basin holds theta.
CYLPACK_HD double refine_rim_angle(double theta, double sense, double qx, double qy, double ux,
                                   double uy, double vx, double vy, double radius, double limit) {
    for (int iteration = 0; iteration < 30; ++iteration) {
        const double c = std::cos(theta), s = std::sin(theta);
        const double rx = radius * (ux * c + vx * s), ry = radius * (uy * c + vy * s);  // h - q
        const double hx = qx + rx, hy = qy + ry;
        const double dx = radius * (-ux * s + vx * c), dy = radius * (-uy * s + vy * c);  // h'
        const double first = sense * (hx * dx + hy * dy);                                 // G' / 2
        const double second = sense * (dx * dx + dy * dy - (hx * rx + hy * ry));          // G'' / 2
        double step = second < 0.0 ? -first / second : (first > 0.0 ? limit : -limit);
        if (step > limit) step = limit;
        if (step < -limit) step = -limit;
        theta += step;
        if (std::fabs(step) <= 1e-15) break;
    }
    return theta;
}

// The critical points of |h| along a rim that its contacts need: the one or two local maxima,
// deepest first, and with two the higher of the minima between them.
struct RimExtrema {
    int maxima = 0;
    double maximum[2] = {0.0, 0.0};  // angles
    double saddle = 0.0;             // angle, where maxima == 2
};

// Samples at 64 angles; each sampled local maximum (minimum) refined by Newton's method, equal
// ones merged. Deterministic. Two maxima closer than the samples' spacing are seen as one; their
// energy then differs from one maximum's by U(d_2) - U(d_s), which vanishes as they merge.
CYLPACK_HD RimExtrema rim_extrema(double qx, double qy, double ux, double uy, double vx, double vy,
                                  double radius) {
    constexpr int samples = 64;
    constexpr double two_pi = 6.283185307179586476925286766559;
    constexpr double spacing = two_pi / samples;
    double value[samples];
    int best = 0;
    for (int k = 0; k < samples; ++k) {
        value[k] = rim_distance_squared(spacing * k, qx, qy, ux, uy, vx, vy, radius);
        if (value[k] > value[best]) best = k;
    }
    const auto distance = [&](double theta) {
        return rim_distance_squared(theta, qx, qy, ux, uy, vx, vy, radius);
    };
    // The same point of the rim: angles equal modulo 2 pi to well within the refinement.
    const auto same = [&](double a, double b) {
        const double d = std::remainder(a - b, two_pi);
        return std::fabs(d) < 1e-7;
    };
    RimExtrema result;
    result.maxima = 1;
    result.maximum[0] =
        refine_rim_angle(spacing * best, 1.0, qx, qy, ux, uy, vx, vy, radius, spacing);
    double first_value = distance(result.maximum[0]);
    double second_value = -1.0;
    for (int k = 0; k < samples; ++k) {
        const double before = value[(k + samples - 1) % samples];
        const double after = value[(k + 1) % samples];
        if (k == best || !(value[k] >= before && value[k] > after)) continue;
        const double theta =
            refine_rim_angle(spacing * k, 1.0, qx, qy, ux, uy, vx, vy, radius, spacing);
        if (same(theta, result.maximum[0]) ||
            (result.maxima == 2 && same(theta, result.maximum[1])))
            continue;
        const double v = distance(theta);
        if (v > first_value) {  // refinement found a deeper one: it becomes the first
            result.maximum[1] = result.maximum[0];
            second_value = first_value;
            result.maximum[0] = theta;
            first_value = v;
            result.maxima = 2;
        } else if (v > second_value) {
            result.maximum[1] = theta;
            second_value = v;
            result.maxima = 2;
        }
    }
    if (result.maxima < 2) return result;
    double saddle_value = -1.0;
    for (int k = 0; k < samples; ++k) {
        const double before = value[(k + samples - 1) % samples];
        const double after = value[(k + 1) % samples];
        if (!(value[k] <= before && value[k] < after)) continue;
        const double theta =
            refine_rim_angle(spacing * k, -1.0, qx, qy, ux, uy, vx, vy, radius, spacing);
        const double v = distance(theta);
        if (v > saddle_value) {
            saddle_value = v;
            result.saddle = theta;
        }
    }
    if (saddle_value < 0.0) result.maxima = 1;  // no minimum resolved: one maximum
    return result;
}

}  // namespace tube_detail

// The contacts of one rim (rim 0 at the face -L/2 a, rim 1 at +L/2 a) with the tube: at each
// local maximum of its distance from the axis that lies outside the tube, deepest first:
// overlap = |p_xy - c| - R_t > 0, normal horizontal and radial (from the particle into the wall),
// point at mid-depth (contact_geometry.hpp), label edge-plane. With two contacts, `saddle` is the
// geometry of the saddle between them (normal radial at its point, into the wall), touching where
// it lies outside the tube: the rim's energy is U(contact[0]) + U(contact[1]) - U(saddle), so the
// saddle's elastic force acts at its point towards the wall. The contacts are numbered by depth:
// where the two ends of a face trade depths they trade numbers, and so tangential histories.
struct TubeRimContacts {
    int count = 0;
    ContactGeometry contact[2];
    ContactGeometry saddle;  // of contact[1], touching where it matters
};

CYLPACK_HD TubeRimContacts collide_tube_rim(const Cylinder& cylinder, const Pose& pose,
                                            const Tube& tube, int rim) {
    TubeRimContacts result;
    const Vec3 a = normalized(axis(pose));
    const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * cylinder.length) * a;
    // u horizontal and normal to the axis, v = a x u: the rim is face + R (u cos t + v sin t).
    Vec3 u{-a.y, a.x, 0.0};
    const double horizontal = std::sqrt(u.x * u.x + u.y * u.y);
    u = horizontal > 1e-300 ? (1.0 / horizontal) * u : Vec3{1.0, 0.0, 0.0};
    const Vec3 v = cross(a, u);
    const tube_detail::RimExtrema extrema = tube_detail::rim_extrema(
        face.x - tube.axis_x, face.y - tube.axis_y, u.x, u.y, v.x, v.y, cylinder.radius);
    const auto at = [&](double theta) {
        ContactGeometry g;
        const Vec3 p = face + cylinder.radius * (std::cos(theta) * u + std::sin(theta) * v);
        const double hx = p.x - tube.axis_x, hy = p.y - tube.axis_y;
        const double distance = std::sqrt(hx * hx + hy * hy);
        const double overlap = distance - tube.radius;
        if (!(overlap > 0.0)) return g;  // also refuses NaN input
        g.touching = true;
        g.overlap = overlap;
        g.normal = {hx / distance, hy / distance, 0.0};
        g.point = p - (0.5 * overlap) * g.normal;
        g.scenario = Scenario::edge_plane;
        return g;
    };
    for (int k = 0; k < extrema.maxima; ++k) {
        const ContactGeometry g = at(extrema.maximum[k]);
        if (g.touching) result.contact[result.count++] = g;
    }
    if (result.count == 2) result.saddle = at(extrema.saddle);
    return result;
}

}  // namespace cylpack
