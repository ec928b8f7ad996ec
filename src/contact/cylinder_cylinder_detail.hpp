// Internals of the cylinder-cylinder narrow phase: directional overlap, its minimisation on each
// normal-cone stratum of the unit sphere, scenario labels and contact points.
//
// Notation (world frame, m): d = x_j - x_i, a_i and a_j the unit axes, h(C, a, n) the support
// extent (geometry/cylinder.hpp). For a unit n the directional overlap
//     f(n) = h_i(n) + h_j(n) - n.d
// is the distance j must move along n to separate (a cylinder is centrally symmetric, so its
// support in -n equals that in n). f(n) < 0 for any n proves separation (separating axis), and
// the penetration depth is min over the sphere of f, attained at the minimum-translation normal.
// Every direction evaluated is therefore an upper bound on the depth; the narrow phase is the
// minimum over candidates from each stratum where that minimum can lie.
#pragma once

#include <cmath>

#include "contact/contact_geometry.hpp"
#include "contact/near_minima.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// The smaller and the larger of two finite numbers, inline: std::fmin and std::fmax are calls into
// libm here (their NaN rules keep GCC from using minsd/maxsd), ~6 % of a bed step's time.
CYLPACK_HD constexpr double lesser(double a, double b) { return b < a ? b : a; }
CYLPACK_HD constexpr double greater(double a, double b) { return a < b ? b : a; }

// Angle (rad) under which a normal counts as along an axis (face) or across it (band), and two
// axes as parallel. It only absorbs rounding, so that exactly parallel or perpendicular
// configurations built from rotated quaternions get their intended label; a physical tilt of
// 1e-9 rad moves a 5 mm rim by 5e-12 m, far below any overlap a DEM run resolves.
inline constexpr double feature_angle_tolerance = 1e-9;

// Samples on a band great circle; a multiple of 4 so that the kinks of f (n.a_other = 0) and the
// narrow valley next to the other body's face (n along the projection of a_other) are samples.
inline constexpr int band_circle_samples = 32;
// Samples on a rim circle where the rim-rim critical points are bracketed (a multiple of 4); the
// intervals between them are then resolved by proof or halving (search_rim_branch), so the count
// trades first samples against halvings. On the default bed 8 took 4 % fewer instructions per
// touching pair than 16 (24: 6 % more), with the same contacts to 16 digits, and left fewer
// intervals to the halving budget (983 against 1,554 of 6,775 searched branches per pass: the
// near-coaxial rims of bodies lying face on face).
inline constexpr int rim_samples = 8;

inline constexpr double two_pi = 6.283185307179586476925286766559;

// The pair in the frame of i's centre: everything the searches need.
struct PairFrame {
    Cylinder cylinder_i, cylinder_j;
    Vec3 axis_i, axis_j;
    Vec3 offset;        // d = x_j - x_i (m)
    double tie_margin;  // a later candidate replaces the best only when lower by this (m)
};

// The lowest directional overlap found so far and its normal (oriented so that n.d >= 0).
// With near_minima set, the searches also keep the directions within its margin, and prune only
// what cannot come within it (the lowest value and normal are the same either way).
struct BestDirection {
    double value = HUGE_VAL;
    Vec3 normal{};
    bool separated = false;  // some f < 0 was seen: a proof of separation
    Vec3 separating{};       // the first direction with f < 0
    NearMinima* near_minima = nullptr;

    // The level above which a region of directions can be skipped.
    CYLPACK_HD double prune_level() const {
        return near_minima ? near_minima->level(value) : value;
    }
};

CYLPACK_HD double directional_overlap(const PairFrame& pair, Vec3 n) {
    return support_extent(pair.cylinder_i, pair.axis_i, n) +
           support_extent(pair.cylinder_j, pair.axis_j, n) - dot(n, pair.offset);
}

// Evaluates f at unit n (after orienting it towards j: f(-n) = f(n) + 2 n.d, so the minimiser has
// n.d >= 0) and keeps it if lower. Returns f(n).
CYLPACK_HD double consider(const PairFrame& pair, Vec3 n, BestDirection& best) {
    if (dot(n, pair.offset) < 0.0) n = -n;
    const double value = directional_overlap(pair, n);
    if (value < 0.0 && !best.separated) {
        best.separated = true;
        best.separating = n;
    }
    if (value < best.value - pair.tie_margin) {
        best.value = value;
        best.normal = n;
    }
    if (best.near_minima) best.near_minima->record(n, value, best.value);
    return value;
}

// ---------------------------------------------------------------------------------------------
// Band circle: n perpendicular to the axis of body b (its band), the other body o contributing
// its edge. With n = cos(psi) e1 + sin(psi) e2, e1 along the projection w of a_o (|w| = s),
//   f(psi) = R_b + (L_o/2) s |cos psi| + R_o sqrt(1 - s^2 cos^2 psi) - (d1 cos psi + d2 sin psi),
// R_b minus the signed 2-D distance from b's axis to the projection of o (the hull of the two
// projected rim ellipses). The kinks at cos psi = 0 are band-band crossings, handled in closed form.
struct BandCircle {
    double band_radius, half_extent, other_radius, s_squared, d1, d2;

    CYLPACK_HD double value(double c, double sn) const {
        const double q_squared = 1.0 - s_squared * c * c;
        return band_radius + half_extent * std::fabs(c) +
               other_radius * std::sqrt(q_squared > 0.0 ? q_squared : 0.0) - (d1 * c + d2 * sn);
    }
    CYLPACK_HD double value(double psi) const { return value(std::cos(psi), std::sin(psi)); }

    // First and second derivative in psi on the smooth piece where sign(cos psi) = piece (given,
    // not computed, so that one-sided derivatives at a kink are well defined).
    CYLPACK_HD void derivatives(double psi, double piece, double& first, double& second) const {
        const double c = std::cos(psi), sn = std::sin(psi);
        // q >= |sin psi| > 0 except at the face valley psi = 0, pi with s = 1 (a face candidate).
        const double q = greater(std::sqrt(greater(1.0 - s_squared * c * c, 0.0)), 1e-12);
        first = -piece * half_extent * sn + other_radius * s_squared * c * sn / q + d1 * sn - d2 * c;
        second = -piece * half_extent * c +
                 other_radius * s_squared *
                     ((c * c - sn * sn) / q - s_squared * c * c * sn * sn / (q * q * q)) +
                 d1 * c + d2 * sn;
    }
};

// Zero of f' inside (lo, hi) on one smooth piece, given f'(lo) < 0 < f'(hi): Newton on f' kept
// inside a shrinking sign bracket, bisection where Newton would leave it (rtsafe, Numerical
// Recipes 9.4). The bracket guarantees convergence to a local minimum of f.
CYLPACK_HD double minimise_in_bracket(const BandCircle& circle, double lo, double hi, double piece) {
    double x = 0.5 * (lo + hi);
    for (int iteration = 0; iteration < 60; ++iteration) {
        double first = 0.0, second = 0.0;
        circle.derivatives(x, piece, first, second);
        if (first < 0.0) lo = x; else hi = x;
        double trial = second > 0.0 ? x - first / second : 0.5 * (lo + hi);
        if (!(trial > lo && trial < hi)) trial = 0.5 * (lo + hi);
        const double step = trial - x;
        x = trial;
        if (std::fabs(step) < 1e-11 || hi - lo < 1e-12) break;
    }
    return x;
}

// Lower bound (m) on f over the whole band circle n perpendicular to band_axis, valid for every
// sign of f. On that circle h_b(n) = R_b, so f(n) = R_b - min over x in K of n.x, K the projection
// of the other body onto the plane perpendicular to band_axis (centred at the projection of d),
// and min over the circle of f = R_b - dist(0, K) (0 outside K) or R_b + the depth of 0 in K.
// Either way min f >= R_b - dist(0, S) for any S inside K. Two such S, both exact in the common
// DEM cases: the rectangle {d + t a_o + r e2 : |t| <= L_o/2, |r| <= R_o} (e2 perpendicular to both
// axes; it lies in the other body and projects to half-sides s L_o/2 along w, R_o along e2: exact
// for crossed and for parallel bands), and the disks of radius R_o |a_b.a_o| (the minor semi-axis)
// inscribed in the projected rim ellipses centred at d +- (L_o/2) w.
CYLPACK_HD double band_circle_lower_bound(const PairFrame& pair, Vec3 band_axis, double band_radius,
                                          Vec3 other_axis, const Cylinder& other) {
    const Vec3 w = reject(other_axis, band_axis);
    const double s = norm(w);
    const Vec3 d = reject(pair.offset, band_axis);
    const double cosine = std::fabs(dot(band_axis, other_axis));
    const Vec3 half_axis = (0.5 * other.length) * w;
    const double minor = other.radius * cosine;
    double distance = greater(0.0, lesser(norm(d + half_axis), norm(d - half_axis)) - minor);
    if (s > 1e-12) {
        const Vec3 e1 = w / s;
        const double along = std::fabs(dot(d, e1));
        const double across = norm(d - dot(d, e1) * e1);
        const double out1 = greater(along - 0.5 * other.length * s, 0.0);
        const double out2 = greater(across - other.radius, 0.0);
        distance = lesser(distance, std::sqrt(out1 * out1 + out2 * out2));
    }
    return band_radius - distance;
}

// The frame of the band circle n . band_axis = 0: e1 along the part of other_axis across the band
// axis, e2 = band_axis x e1; returns that part's length s = |other_axis x band_axis|. w carries a
// rounding error of ~1e-16 in any direction: below 1e-12 its direction is noise (parallel axes,
// where any in-plane reference will do); above, it is re-projected onto the plane so that the
// circle is exactly perpendicular to the band axis.
CYLPACK_HD double band_circle_frame(Vec3 band_axis, Vec3 other_axis, Vec3& e1, Vec3& e2) {
    const Vec3 w = reject(other_axis, band_axis);
    const double s = norm(w);
    if (s > 1e-12) {
        e1 = normalized(reject(w / s, band_axis));
    } else {
        orthonormal_basis(band_axis, e1, e2);
    }
    e2 = cross(band_axis, e1);
    return s;
}

// Minimises f over the great circle n perpendicular to band_axis; body "other" gives its edge.
CYLPACK_HD void search_band_circle(const PairFrame& pair, Vec3 band_axis, double band_radius,
                                   Vec3 other_axis, const Cylinder& other, BestDirection& best) {
    Vec3 e1, e2;
    const double s = band_circle_frame(band_axis, other_axis, e1, e2);
    const BandCircle circle{band_radius, 0.5 * other.length * s, other.radius, s * s,
                            dot(pair.offset, e1), dot(pair.offset, e2)};

    constexpr int count = band_circle_samples;
    constexpr double spacing = two_pi / count;
    double values[count];
    {
        // Exact quarter points (kinks, face valleys), rotation recurrence in between.
        const double cos_step = std::cos(spacing), sin_step = std::sin(spacing);
        double c = 1.0, sn = 0.0;
        for (int k = 0; k < count; ++k) {
            if (k % (count / 4) == 0) {
                const int quarter = k / (count / 4);
                c = quarter == 0 ? 1.0 : quarter == 2 ? -1.0 : 0.0;
                sn = quarter == 1 ? 1.0 : quarter == 3 ? -1.0 : 0.0;
            }
            values[k] = circle.value(c, sn);
            const double next_c = c * cos_step - sn * sin_step;
            sn = sn * cos_step + c * sin_step;
            c = next_c;
        }
    }
    // Look for a local minimum in the sample intervals next to every discrete local minimum and
    // next to every kink sample (a restricted minimum hugging a band-band crossing sits there):
    // where the one-sided derivatives change sign across an interval, a minimum lies inside.
    constexpr int quarter = count / 4;
    bool examined[count] = {};
    for (int k = 0; k < count; ++k) {
        const bool is_kink = s > 0.0 && k % quarter == 0 && (k / quarter) % 2 == 1;
        const bool is_local_minimum =
            values[k] <= values[(k + count - 1) % count] && values[k] <= values[(k + 1) % count];
        if (!is_kink && !is_local_minimum) continue;
        // The sample itself: the minimum may sit exactly on it (a symmetric configuration).
        if (is_local_minimum) {
            const double psi = k * spacing;
            consider(pair, std::cos(psi) * e1 + std::sin(psi) * e2, best);
            if (best.separated) return;
        }
        examined[(k + count - 1) % count] = true;  // interval [k-1, k]
        examined[k] = true;                        // interval [k, k+1]
    }
    for (int k = 0; k < count; ++k) {
        if (!examined[k]) continue;
        const double lo = k * spacing, hi = (k + 1) * spacing;
        const double piece = std::cos(0.5 * (lo + hi)) >= 0.0 ? 1.0 : -1.0;
        double first_lo = 0.0, first_hi = 0.0, second = 0.0;
        circle.derivatives(lo, piece, first_lo, second);
        circle.derivatives(hi, piece, first_hi, second);
        if (!(first_lo < 0.0 && first_hi > 0.0)) continue;
        const double psi = minimise_in_bracket(circle, lo, hi, piece);
        consider(pair, std::cos(psi) * e1 + std::sin(psi) * e2, best);
        if (best.separated) return;
    }
}

// Nearest point to the query point y (semi-axis frame, both coordinates >= 0) of the ellipse with
// semi-axes e0 >= e1 > 0, for y outside it (Eberly, "Distance from a point to an ellipse, an
// ellipsoid, or a hyperellipsoid", 2013). With z = y / e and r0 = (e0/e1)^2 the nearest point is
// x = (r0 y0 / (s + r0), y1 / (s + 1)), s > 0 the root of T(s) = (r0 z0/(s+r0))^2 + (z1/(s+1))^2 = 1;
// solved on 1/sqrt(T) - 1, which is nearly linear in s (one term dominates at either end), by
// Newton kept inside the bracket [max(z1 - 1, r0 z0 - r0, 0), |(r0 z0, z1)| - 1], bisection where a
// step would leave it. Returns false if y is on or inside the ellipse.
CYLPACK_HD bool nearest_on_ellipse_outside(double e0, double e1, double y0, double y1, double& x0,
                                           double& x1) {
    const double z0 = y0 / e0, z1 = y1 / e1;
    if (z0 * z0 + z1 * z1 <= 1.0) return false;
    if (y1 == 0.0) { x0 = e0; x1 = 0.0; return true; }
    if (y0 == 0.0) { x0 = 0.0; x1 = e1; return true; }
    const double ratio = e0 / e1, r0 = ratio * ratio, n0 = r0 * z0;
    double lo = greater(greater(z1 - 1.0, n0 - r0), 0.0);
    double hi = std::sqrt(n0 * n0 + z1 * z1) - 1.0;
    double root = lo;
    for (int iteration = 0; iteration < 40; ++iteration) {
        const double a = n0 / (root + r0), b = z1 / (root + 1.0);
        const double t = a * a + b * b;
        const double inverse_root_t = 1.0 / std::sqrt(t);
        const double phi = inverse_root_t - 1.0;
        // phi exactly 0: the root to rounding. (Without this exit the next Newton step, landing on
        // the bracket's end, was refused and the rest of the loop bisected down to 1e-15: 10
        // iterations per call on average, up to 40, on the default bed.)
        if (phi == 0.0) break;
        if (phi < 0.0) lo = root; else hi = root;
        // phi' = -T'/(2 T^(3/2)), T' = -2 (a^2/(s+r0) + b^2/(s+1)).
        const double slope = (a * a / (root + r0) + b * b / (root + 1.0)) * inverse_root_t / t;
        double next = slope > 0.0 ? root - phi / slope : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const double step = next - root;
        root = next;
        if (std::fabs(step) <= 1e-15 * (root + 1.0) || !(hi > lo)) break;
    }
    x0 = r0 * y0 / (root + r0);
    x1 = y1 / (root + 1.0);
    return true;
}

// Exact minimum of f over the band circle n perpendicular to band_axis (body "other" gives its
// edge), as a candidate. With K the projection of the other body onto the circle's plane (see
// band_circle_lower_bound), min f = R_b - dist(0, K) when the band axis misses K, attained at n
// towards the nearest point of K. K is the rectangle |x1 - d1| <= s L_o/2, |x2 - d2| <= R_o
// together with the two projected rim ellipses centred at (d1 +- s L_o/2, d2), semi-axes R_o
// along e2 and R_o |a_b.a_o| along e1 (the hull of two translated ellipses along their minor
// axis), so dist(0, K) is the least of three exact distances. Returns false, evaluating nothing,
// where the band axis meets K (there min f >= R_b; the caller decides).
CYLPACK_HD bool solve_band_circle(const PairFrame& pair, Vec3 band_axis, Vec3 other_axis,
                                  const Cylinder& other, BestDirection& best) {
    Vec3 e1, e2;
    const double s = band_circle_frame(band_axis, other_axis, e1, e2);
    const double d1 = dot(pair.offset, e1), d2 = dot(pair.offset, e2);
    const double half = 0.5 * other.length * s;
    const double major = other.radius;
    const double minor = other.radius * std::fabs(dot(band_axis, other_axis));

    // Rectangle: nearest point by clamping.
    double p1 = lesser(greater(0.0, d1 - half), d1 + half);
    double p2 = lesser(greater(0.0, d2 - major), d2 + major);
    if (p1 == 0.0 && p2 == 0.0) return false;
    double nearest_squared = p1 * p1 + p2 * p2;
    // Ellipses: query point -centre, reflected into the first quadrant of the semi-axis frame
    // (major along e2, minor along e1).
    // The nearer rim ellipse first; the other is skipped when its bounding circle (radius R_o
    // about its centre) lies beyond the nearest point so far, as it then cannot be nearer (nor
    // hold the band axis, whose distance 0 is below that bound).
    const double near_sign = d1 * half > 0.0 ? -1.0 : 1.0;
    for (int side = 0; side < 2; ++side) {
        const double c1 = d1 + (side == 0 ? near_sign : -near_sign) * half;
        const double reach = std::sqrt(c1 * c1 + d2 * d2) - major;
        if (reach > 0.0 && reach * reach > nearest_squared * (1.0 + 1e-9)) continue;
        double x0, x1;
        if (minor > 1e-9 * major) {
            if (!nearest_on_ellipse_outside(major, minor, std::fabs(d2), std::fabs(c1), x0, x1))
                return false;
        } else {
            // Degenerate ellipse (perpendicular axes): the segment |x2| <= R_o.
            x0 = lesser(std::fabs(d2), major);
            x1 = 0.0;
            if (c1 == 0.0 && std::fabs(d2) <= major) return false;
        }
        const double q1 = c1 - std::copysign(x1, c1), q2 = d2 - std::copysign(x0, d2);
        const double q_squared = q1 * q1 + q2 * q2;
        if (q_squared < nearest_squared) {
            nearest_squared = q_squared;
            p1 = q1;
            p2 = q2;
        }
    }
    if (!(nearest_squared > 0.0)) return false;
    const double inverse = 1.0 / std::sqrt(nearest_squared);
    consider(pair, (p1 * inverse) * e1 + (p2 * inverse) * e2, best);
    return true;
}

// ---------------------------------------------------------------------------------------------
// Edge-edge, exactly. In the open region where n lies in the normal cone of rim sigma_i of i and -n
// in that of rim sigma_j of j, f(n) = n.(P_i - P_j) with P_i, P_j the rim support points, and its
// gradient on the sphere is the tangential part of P_i - P_j. So every critical point of f there
// has P_i - P_j parallel to n, i.e. perpendicular to both rim tangents: it is a critical point of
// the squared distance D = |P_a(theta) - P_b(phi)|^2 between the two rim circles, and f there is
// +-|P_i - P_j| along n = +-(P_i - P_j)/|P_i - P_j| (consider() keeps the orientation towards j,
// the lower of the two). Which circle is a (parametrised) and which b does not matter; a is the
// smaller one, which makes the bounds below tighter.
//
// For fixed theta, dD/dphi = 0 exactly where P_b is the nearest ("near" branch) or the farthest
// ("far" branch) point of circle b to P_a(theta), both closed form; so the critical points of D
// are the zeros of the one-variable slope
//     G(theta) = (P_a - P_b(theta)) . dP_a/dtheta    (half the derivative of the branch distance^2)
// on each branch: the roots of the classical degree-8 circle-circle polynomial, without squaring.
// They are found by sampling theta and resolving each interval [lo, hi] (width h) by proofs:
//  - the branch distance is R_a-Lipschitz (distance to a set, P_a moving at speed R_a), so an
//    interval whose lower distance bound exceeds every value of interest holds no critical point
//    that matters: the depth is at most best.value, and a separation is proven by the global
//    minimum of the near distance, which is at most the smallest sample;
//  - |G'| <= M1 = R_a^2 (1 + R_b / rho) + R_a dist (rho the distance from P_a to the axis of b,
//    itself R_a-Lipschitz, and dist bounded the same way): ends of one sign with
//    |G(lo)| + |G(hi)| > M1 h prove that G has no zero;
//  - |G''| <= M2 = R_a |Delta_a| + R_b R_a (1 + 6 R_a / rho + 6 R_a^2 / rho^2) (Delta_a the part of
//    the centre offset in the plane of a; from the third derivative of |q|^2 - 2 R_b rho): ends
//    where G' has one sign and |G'(lo)| + |G'(hi)| > M2 h prove G monotone, so G has exactly one
//    zero if its ends differ in sign (refined by safeguarded Newton) and none otherwise;
// any other interval is halved, down to a width where it is simply evaluated (a degenerate
// critical point, where f is flat), or until a budget runs out (rims coaxial to rounding, where
// every theta is critical and f is the same along the whole rim).
// The far branch has distance >= R_b, so it matters only for overlaps deeper than R_b.
struct RimSample {
    double theta, c, sn;  // angle and its cosine and sine
    double distance, slope, rho;
    double slope_derivative;
};

struct RimPairCircles {
    Vec3 delta;  // c_a - c_b: centre of the parametrised rim relative to the other rim's centre
    Vec3 u, v;   // orthonormal pair in the plane of rim a
    Vec3 axis_b;
    double radius_a, radius_b;
    double branch;  // +1: nearest point of circle b, -1: farthest

    struct Point {
        Vec3 gap, tangent, radial_b;
        double rho;
    };

    CYLPACK_HD Point point(double c, double sn) const {
        Point p;
        const Vec3 q = delta + radius_a * (c * u + sn * v);
        p.tangent = radius_a * (c * v - sn * u);
        const Vec3 q_plane = q - dot(q, axis_b) * axis_b;
        p.rho = norm(q_plane);
        p.radial_b = p.rho > 1e-15 * radius_b ? q_plane / p.rho : Vec3{};
        p.gap = q - (branch * radius_b) * p.radial_b;
        return p;
    }

    // With the slope's derivative always: most intervals that survive the distance bound need it
    // at both ends, and computing it apart would repeat the point (it did, for half the samples).
    CYLPACK_HD RimSample sample(double theta, double c, double sn) const {
        const Point p = point(c, sn);
        RimSample s{theta, c, sn, norm(p.gap), dot(p.gap, p.tangent), p.rho, 0.0};
        if (p.rho > 1e-15 * radius_b) {
            const Vec3 tangent_plane = p.tangent - dot(p.tangent, axis_b) * axis_b;
            const Vec3 d_radial =
                (tangent_plane - dot(p.radial_b, tangent_plane) * p.radial_b) / p.rho;
            const Vec3 d_gap = p.tangent - (branch * radius_b) * d_radial;
            s.slope_derivative = dot(d_gap, p.tangent) - radius_a * dot(p.gap, c * u + sn * v);
        }
        return s;
    }
    CYLPACK_HD RimSample sample(double theta) const {
        return sample(theta, std::cos(theta), std::sin(theta));
    }
};

// Zero of G in [lo, hi] where G(lo), G(hi) differ in sign: Newton kept in the shrinking bracket,
// bisection where it would leave it or not halve the step (rtsafe, Numerical Recipes 9.4).
CYLPACK_HD double rim_slope_zero(const RimPairCircles& circles, RimSample lo, RimSample hi,
                                 double negligible_slope) {
    if (std::fabs(lo.slope) <= negligible_slope) return lo.theta;
    if (std::fabs(hi.slope) <= negligible_slope) return hi.theta;
    double a = lo.theta, b = hi.theta;  // G(a) < 0 < G(b)
    if (lo.slope > 0.0) {
        a = hi.theta;
        b = lo.theta;
    }
    double x = lo.theta + (hi.theta - lo.theta) * lo.slope / (lo.slope - hi.slope);
    double previous_step = std::fabs(b - a);
    for (int iteration = 0; iteration < 50; ++iteration) {
        const RimSample s = circles.sample(x);
        if (std::fabs(s.slope) <= negligible_slope) return x;
        if (s.slope < 0.0) a = x; else b = x;
        const double low = a < b ? a : b, high = a < b ? b : a;
        double trial = s.slope_derivative != 0.0 ? x - s.slope / s.slope_derivative : 0.5 * (a + b);
        if (!(trial > low && trial < high) || std::fabs(trial - x) > 0.5 * previous_step)
            trial = 0.5 * (a + b);
        previous_step = std::fabs(trial - x);
        x = trial;
        if (previous_step < 1e-14 || high - low < 1e-14) break;
    }
    return x;
}

// Evaluates f at the rim-rim pair at theta: along the gap, and across both rim tangents (the same
// direction at an exact critical point, better conditioned when the gap is tiny).
CYLPACK_HD void consider_rim_pair_at(const PairFrame& pair, const RimPairCircles& circles,
                                     double theta, BestDirection& best) {
    const RimPairCircles::Point p = circles.point(std::cos(theta), std::sin(theta));
    const double gap = norm(p.gap);
    if (gap > 0.0) consider(pair, p.gap / gap, best);
    const Vec3 across = cross(p.tangent, cross(circles.axis_b, p.radial_b));
    const double across_norm = norm(across);
    if (across_norm > 0.0) consider(pair, across / across_norm, best);
}

inline constexpr int rim_max_halvings = 14;
inline constexpr int rim_halving_budget = 96;  // extra samples per branch

CYLPACK_HD void search_rim_branch(const PairFrame& pair, const RimPairCircles& circles,
                                  BestDirection& best, bool overlap_proven) {
    constexpr int count = rim_samples;
    constexpr double spacing = two_pi / count;
    // The rim's samples, then the midpoints that halving adds (at most the budget); intervals
    // refer to them by index, so that the interval stack moves no samples.
    RimSample samples[count + 1 + rim_halving_budget];
    int sample_count = count + 1;
    {
        const double cos_step = std::cos(spacing), sin_step = std::sin(spacing);
        double c = 1.0, sn = 0.0;
        for (int k = 0; k < count; ++k) {
            if (k % (count / 4) == 0) {  // exact quarter points keep the recurrence honest
                const int quarter = k / (count / 4);
                c = quarter == 0 ? 1.0 : quarter == 2 ? -1.0 : 0.0;
                sn = quarter == 1 ? 1.0 : quarter == 3 ? -1.0 : 0.0;
            }
            samples[k] = circles.sample(k * spacing, c, sn);
            const double next_c = c * cos_step - sn * sin_step;
            sn = sn * cos_step + c * sin_step;
            c = next_c;
        }
        samples[count] = samples[0];
        samples[count].theta = two_pi;
    }
    const double r_a = circles.radius_a, r_b = circles.radius_b;
    const double scale = r_a + r_b;
    double smallest = HUGE_VAL;
    for (int k = 0; k < count; ++k) smallest = lesser(smallest, samples[k].distance);
    // Intervals are resolved down to distance best (the depth can only be lower at a critical
    // point within best) and, on the near branch, down to the smallest sample, since the global
    // minimum of the near distance may prove separation. A point in both bodies (overlap_proven)
    // rules separation out: f >= 0 everywhere, so only critical points within best matter.
    const double floor_limit = circles.branch > 0.0 && !overlap_proven ? smallest : 0.0;
    const double offset_in_plane = norm(circles.delta - dot(circles.delta, cross(circles.u, circles.v)) *
                                                            cross(circles.u, circles.v));
    // Slopes below this are rounding (|G| ~ |gap| R_a with |gap| at the 1e-15 relative level).
    const double negligible_slope = 1e-15 * r_a * scale;
    int budget = rim_halving_budget;

    struct Interval {
        int lo, hi;  // indices into samples
        int halvings;
    };
    // Intervals in order of their lower distance bound, so that the halving budget goes to the
    // part of the rim nearest the other first.
    int order[count];
    double keys[count];
    for (int k = 0; k < count; ++k) {
        keys[k] = samples[k].distance + samples[k + 1].distance;
        int m = k;
        for (; m > 0 && keys[order[m - 1]] > keys[k]; --m) order[m] = order[m - 1];
        order[m] = k;
    }
    for (int ordinal = 0; ordinal < count; ++ordinal) {
        const int k = order[ordinal];
        Interval stack[rim_max_halvings + 2];
        int top = 0;
        stack[top++] = {k, k + 1, 0};
        while (top > 0) {
            const Interval interval = stack[--top];
            const RimSample &lo = samples[interval.lo], &hi = samples[interval.hi];
            const double h = hi.theta - lo.theta;
            const double limit = greater(best.value > 0.0 ? best.prune_level() : 0.0, floor_limit) +
                                 1e-12 * scale;
            if (0.5 * (lo.distance + hi.distance - r_a * h) > limit) continue;
            const bool sign_change = (lo.slope <= 0.0 && hi.slope >= 0.0) ||
                                     (lo.slope >= 0.0 && hi.slope <= 0.0);
            const double rho_min = 0.5 * (lo.rho + hi.rho - r_a * h);
            if (rho_min > 0.0) {
                const double distance_max = 0.5 * (lo.distance + hi.distance + r_a * h);
                const double m1 = r_a * r_a * (1.0 + r_b / rho_min) + r_a * distance_max;
                if (!sign_change && std::fabs(lo.slope) + std::fabs(hi.slope) > m1 * h) continue;
                const double ratio = r_a / rho_min;
                const double m2 = r_a * offset_in_plane + r_b * r_a * (1.0 + 6.0 * ratio * (1.0 + ratio));
                // Second order: G stays off zero on each half if its Taylor line from that end,
                // less the worst curvature, does (a concave bound: its ends suffice).
                if (!sign_change) {
                    const double sign = lo.slope > 0.0 ? 1.0 : -1.0;
                    const double curvature = 0.125 * m2 * h * h;
                    if (sign * (lo.slope + 0.5 * h * lo.slope_derivative) > curvature &&
                        sign * (hi.slope - 0.5 * h * hi.slope_derivative) > curvature)
                        continue;
                }
                const bool monotone =
                    ((lo.slope_derivative > 0.0 && hi.slope_derivative > 0.0) ||
                     (lo.slope_derivative < 0.0 && hi.slope_derivative < 0.0)) &&
                    std::fabs(lo.slope_derivative) + std::fabs(hi.slope_derivative) > m2 * h;
                if (monotone) {
                    if (sign_change) {
                        consider_rim_pair_at(pair, circles,
                                             rim_slope_zero(circles, lo, hi, negligible_slope), best);
                        if (best.separated) return;
                    }
                    continue;
                }
            }
            const bool flat = std::fabs(lo.slope) <= negligible_slope &&
                              std::fabs(hi.slope) <= negligible_slope;
            if (flat || interval.halvings >= rim_max_halvings || budget <= 0) {
                // Unresolved: a degenerate critical point (f flat there) or a rim coaxial with
                // the other to rounding. Its zero if it brackets one, else its flatter end.
                consider_rim_pair_at(
                    pair, circles,
                    sign_change ? rim_slope_zero(circles, lo, hi, negligible_slope)
                                : (std::fabs(lo.slope) < std::fabs(hi.slope) ? lo.theta : hi.theta),
                    best);
                if (best.separated) return;
                continue;
            }
            --budget;
            // The middle angle's cosine and sine without a call into libm: the sum of the ends'
            // unit vectors, normalised, points half-way between them (h <= 2 pi / rim_samples).
            const double sum_c = lo.c + hi.c, sum_sn = lo.sn + hi.sn;
            const double inverse = 1.0 / std::sqrt(sum_c * sum_c + sum_sn * sum_sn);
            const int middle = sample_count++;
            samples[middle] =
                circles.sample(0.5 * (lo.theta + hi.theta), sum_c * inverse, sum_sn * inverse);
            stack[top++] = {middle, interval.hi, interval.halvings + 1};
            stack[top++] = {interval.lo, middle, interval.halvings + 1};
        }
    }
}

// Rim sigma_i of i against rim sigma_j of j, both branches where they can matter.
// overlap_proven: a point in both bodies is known (search_rim_branch).
CYLPACK_HD void search_rim_pair(const PairFrame& pair, double sigma_i, double sigma_j,
                                BestDirection& best, bool overlap_proven) {
    const Vec3 centre_i = (sigma_i * 0.5 * pair.cylinder_i.length) * pair.axis_i;
    const Vec3 centre_j = pair.offset + (sigma_j * 0.5 * pair.cylinder_j.length) * pair.axis_j;
    const bool i_smaller = pair.cylinder_i.radius <= pair.cylinder_j.radius;
    RimPairCircles circles{i_smaller ? centre_i - centre_j : centre_j - centre_i,
                           {},
                           {},
                           i_smaller ? pair.axis_j : pair.axis_i,
                           i_smaller ? pair.cylinder_i.radius : pair.cylinder_j.radius,
                           i_smaller ? pair.cylinder_j.radius : pair.cylinder_i.radius,
                           1.0};
    orthonormal_basis(i_smaller ? pair.axis_i : pair.axis_j, circles.u, circles.v);
    search_rim_branch(pair, circles, best, overlap_proven);
    if (best.separated) return;
    if (best.prune_level() >= circles.radius_b) {  // the far branch keeps P_a at least R_b from P_b
        circles.branch = -1.0;
        search_rim_branch(pair, circles, best, overlap_proven);
    }
}


// Whether point q (world, relative to i's centre) lies in the closed cylinder of the given centre
// (same frame) and unit axis.
CYLPACK_HD bool contains(const Cylinder& c, Vec3 centre, Vec3 a, Vec3 q) {
    const Vec3 r = q - centre;
    const double along = dot(r, a);
    return std::fabs(along) <= 0.5 * c.length &&
           norm_squared(r - along * a) <= c.radius * c.radius;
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

// A few alternating projections between the bodies (von Neumann; Cheney and Goldstein 1959: for
// two closed convex sets the iterates converge to a nearest pair, or into the intersection). It
// decides nothing by itself; it only looks for certificates: a point of i that lies in j proves
// overlap (returns true), and the direction q - p between the iterates is a candidate axis,
// tried with consider(), whose f < 0 proves separation (best.separated).
CYLPACK_HD bool overlap_witness_or_separation(const PairFrame& pair, BestDirection& best,
                                              int iterations) {
    const Cylinder& ci = pair.cylinder_i;
    const Cylinder& cj = pair.cylinder_j;
    Vec3 q = pair.offset;  // centre of j
    constexpr double inward = 1.0 - 1e-12;  // as in overlap_witness
    for (int k = 0; k < iterations; ++k) {
        const Vec3 p = inward * nearest_point(ci, Vec3{}, pair.axis_i, q);
        if (contains(cj, pair.offset, pair.axis_j, p)) return true;
        q = pair.offset + inward * (nearest_point(cj, pair.offset, pair.axis_j, p) - pair.offset);
        if (contains(ci, Vec3{}, pair.axis_i, q)) return true;
        const Vec3 gap = q - p;
        const double length_squared = norm_squared(gap);
        if (!(length_squared > 0.0)) return false;
        consider(pair, gap / std::sqrt(length_squared), best);
        if (best.separated) return false;
    }
    return false;
}

// With overlap proven (f >= 0 everywhere), a rim-rim critical point with f <= best has
// P_i - P_j = f n, so P_i on rim circle i lies within best of rim circle j. A point at height z
// over the plane of rim j and at distance rho from axis j is sqrt(z^2 + (rho - R_j)^2) from that
// circle, and this distance is 1-Lipschitz in the point. Parametrise circle i as
// c_i + R_i (cos phi u + sin phi v), u along the part of a_j across a_i; its height over the plane
// of rim j is h + R_i s cos phi (s = |a_i x a_j|), within best of the plane on at most two arcs
// cos phi in [(-best - h) / (R_i s), (best - h) / (R_i s)]. Every point of a piece of such an arc
// lies within the chord R_i |e - m| of its middle point P_m (e, m the unit vectors (cos, sin) of
// an end and of the middle), so a piece whose middle is further than best + that chord from
// circle j holds no such P_i; the others are halved a few times (rim_crossing_levels) before the
// pair is given up as possible. Pieces are kept as the unit vectors of their ends, the middle of
// one being their normalised sum, so that no angle (acos, cos, sin) is ever computed. Returns
// false when no piece can come within best of circle j: the pair is then ruled out.
//
// The normal cones sharpen this. In the smooth edge-edge region n lies strictly inside the cone
// of rim j at P_j, spanned by the outward face normal sigma_j a_j (outward_j = sigma_j) and the
// outward radial r_j of P_j, both turned: -n = (P_j - P_i) / f has (P_j - P_i).sigma_j a_j > 0 and
// (P_j - P_i).r_j > 0. The first says that P_i lies strictly on the inner side of rim j's plane
// (P_j lies in it): sigma_j z < 0. The second, (P_i - c_j).r_j < R_j, with |P_i - P_j| <= best,
// bounds P_i's distance rho from axis j: if rho > R_j, the angle psi between P_i's radial and r_j
// has rho cos psi < R_j, so best^2 >= |P_i - P_j|^2 >= rho^2 + R_j^2 - 2 R_j rho cos psi > rho^2 -
// R_j^2, i.e. rho < sqrt(R_j^2 + best^2) < R_j + best^2 / R_j. Both z and rho are 1-Lipschitz in
// the point, so a piece is also ruled out where its middle has sigma_j z > chord or rho > R_j +
// best^2 / R_j + chord, and the arc is only the inner half of the slab (sigma_j z in [-best, 0]).
// Where the critical point sits on the boundary of the region (n a face normal or a band normal
// of either body) the band circles and the face candidates find it, not the rim search. On the
// settled default bed this rules out 1,621 of the 6,322 rim-pair searches, none of which changed
// a depth, normal or point (bench/README.md).
inline constexpr int rim_crossing_levels = 4;

CYLPACK_HD bool rim_crossing_possible(Vec3 centre_i, Vec3 axis_i, double radius_i, Vec3 centre_j,
                                      Vec3 axis_j, double radius_j, double outward_j, double best) {
    const double height = dot(axis_j, centre_i - centre_j);
    // Rounding slack on the cone tests: they only rule out, so slack errs on "possible".
    const double slack = 1e-12 * (radius_i + radius_j);
    const double rho_limit = radius_j + best * best / radius_j + slack;
    const Vec3 w = reject(axis_j, axis_i);
    const double s = norm(w);
    const double amplitude = radius_i * s;
    // Every point of circle i is within R_i of its centre, so its distance from axis j is within
    // R_i of the centre's (this rules out nested coplanar rims of stacked disks).
    const Vec3 centre_from_j = centre_i - centre_j;
    const double centre_rho = norm(centre_from_j - dot(centre_from_j, axis_j) * axis_j);
    if (centre_rho + radius_i < radius_j - best || centre_rho - radius_i > rho_limit) return false;
    if (amplitude <= 1e-9 * radius_i)
        return std::fabs(height) <= best + amplitude && outward_j * height <= amplitude + slack;
    // The inner half of the slab: sigma_j z in [-best, 0] (with the slack).
    const double z_lo = outward_j > 0.0 ? -best : -slack, z_hi = outward_j > 0.0 ? slack : best;
    const double c_lo = (z_lo - height) / amplitude, c_hi = (z_hi - height) / amplitude;
    if (c_lo > 1.0 || c_hi < -1.0) return false;
    // The arc phi in [phi_1, phi_2] (0 <= phi_1 <= phi_2 <= pi), its ends as (cos, sin).
    const double cos_1 = lesser(c_hi, 1.0), cos_2 = greater(c_lo, -1.0);
    const double sin_1 = std::sqrt(greater(0.0, 1.0 - cos_1 * cos_1));
    const double sin_2 = std::sqrt(greater(0.0, 1.0 - cos_2 * cos_2));
    const Vec3 u = w / s, v = cross(axis_i, u);
    // Pieces between the unit vectors (c0, s0) and (c1, s1), at most pi apart; a stack of at most
    // one piece per level and side. The mirror image (sin -> -sin) is the other arc.
    struct Piece {
        double c0, s0, c1, s1;
        double side;  // +1 for the arc with sin phi >= 0, -1 for its mirror image
        int level;
    };
    Piece stack[2 * (rim_crossing_levels + 1)];
    int top = 0;
    stack[top++] = {cos_1, sin_1, cos_2, sin_2, 1.0, 0};
    stack[top++] = {cos_1, -sin_1, cos_2, -sin_2, -1.0, 0};
    while (top > 0) {
        const Piece piece = stack[--top];
        double cm = piece.c0 + piece.c1, sm = piece.s0 + piece.s1;
        const double length = std::sqrt(cm * cm + sm * sm);
        if (length > 1e-300) {
            cm /= length;
            sm /= length;
        } else {  // ends opposite (phi from 0 to pi): the middle is phi = +-pi/2
            cm = 0.0;
            sm = piece.side;
        }
        const Vec3 r = centre_from_j + radius_i * (cm * u + sm * v);
        const double z = dot(r, axis_j);
        const double rho = norm(r - z * axis_j);
        const double gap = std::sqrt(z * z + (rho - radius_j) * (rho - radius_j));
        const double dc = piece.c0 - cm, ds = piece.s0 - sm;
        const double reach = radius_i * std::sqrt(dc * dc + ds * ds);  // chord to either end
        if (gap - reach > best || outward_j * z - reach > slack || rho - reach > rho_limit)
            continue;
        if ((gap <= best && outward_j * z <= slack && rho <= rho_limit) ||
            piece.level == rim_crossing_levels)
            return true;
        stack[top++] = {cm, sm, piece.c1, piece.s1, piece.side, piece.level + 1};
        stack[top++] = {piece.c0, piece.s0, cm, sm, piece.side, piece.level + 1};
    }
    return false;
}

// A rim of i (side sigma_i) can hold a contact or closest point only if j, moved by the depth
// along n, reaches the plane of that rim: for a rim point P_i in the normal cone of n
// (sigma_i n.a_i > 0), j's matching point P_j = P_i - f n lies on the outer side of that plane
// (separated, f < 0) or at most f below it (penetrating). Callers add the best depth so far to
// the extent: without it, every overlapping rim-rim contact was skipped (P_i itself need not lie
// inside j).
CYLPACK_HD bool rim_plane_reached(double half_length, double sigma, Vec3 axis, Vec3 from_centre_to_other,
                                  double other_extent_along_axis) {
    return half_length - sigma * dot(axis, from_centre_to_other) <= other_extent_along_axis;
}

// ---------------------------------------------------------------------------------------------
// Labels and contact points.

enum class Feature : std::uint8_t { face, band, edge };

// Normal-cone class of unit direction n for a body with unit axis a.
CYLPACK_HD Feature feature_of(Vec3 n, Vec3 a) {
    const double sine = norm(cross(n, a));
    if (sine <= feature_angle_tolerance) return Feature::face;
    if (std::fabs(dot(n, a)) <= feature_angle_tolerance) return Feature::band;
    return Feature::edge;
}

// The scenario of a pair of features; parallel_axes decides band-band (read only there).
CYLPACK_HD Scenario scenario_of(Feature feature_i, Feature feature_j, bool parallel_axes) {
    if (feature_i == Feature::face && feature_j == Feature::face) return Scenario::face_face;
    if (feature_i == Feature::edge && feature_j == Feature::edge) return Scenario::edge_edge;
    if (feature_i == Feature::band && feature_j == Feature::band)
        return parallel_axes ? Scenario::band_band_parallel : Scenario::band_band_skewed;
    if (feature_i == Feature::edge || feature_j == Feature::edge)
        return (feature_i == Feature::face || feature_j == Feature::face) ? Scenario::face_edge
                                                                         : Scenario::band_edge;
    return Scenario::face_band;
}

// ---------------------------------------------------------------------------------------------
// The label reported for a contact (contacts.csv, the scenario fractions of the paper's Fig. 7).
//
// The normal-cone classes above are exact: a face only where n is along the axis to 1e-9 rad.
// They pick the contact-point formula, but as labels they would count no face-face, face-band or
// parallel-band contact in a real packing, where no two axes are parallel to 1e-9 rad (the
// paper's Table 1 writes |e_i . e_j| = 1 and is silent on the tolerance). The reported label
// instead asks whether a feature lies flat on the other body within the overlap depth, over the
// width the two bodies share:
//  - a face of k counts as a face where its tilt from the contact plane, sin(n, a_k), times the
//    width it can touch, min(2 R_k, the other body's width along the tilt), is at most the
//    overlap: then the whole shared part of the face is within the overlap of the deepest point,
//    so the face presses as a whole, not by its rim (a face-edge contact);
//  - a band of k counts as a band where |n . a_k| times min(L_k, the other's width along a_k) is
//    at most the overlap: its whole shared generator presses;
//  - two bands are parallel where they also stay within one contact strip along their common
//    length: min(L_i, L_j) |a_i x a_j| at most the width of the overlap lens of the two circles.
// Everything else keeps its exact class. As the overlap goes to zero this is the exact rule.
CYLPACK_HD Feature flat_feature(Feature exact, Vec3 n, Vec3 a, double radius, double length,
                                const Cylinder& other, Vec3 other_axis, double overlap) {
    if (exact != Feature::edge) return exact;
    const double along = std::fabs(dot(n, a));
    const double across = norm(cross(n, a));
    const Vec3 in_plane = reject(a, n);
    const double in_plane_norm = norm(in_plane);
    if (!(in_plane_norm > 0.0)) return Feature::face;
    const double other_width = 2.0 * support_extent(other, other_axis, in_plane / in_plane_norm);
    if (across <= along) {
        if (across * lesser(2.0 * radius, other_width) <= overlap) return Feature::face;
    } else if (along * lesser(length, other_width) <= overlap) {
        return Feature::band;
    }
    return Feature::edge;
}

// Full width (m) of the lens of two circles of radii r1 and r2 whose centres are r1 + r2 - depth
// apart: the width of the strip in which two parallel bands overlap by `depth`.
CYLPACK_HD double lens_width(double r1, double r2, double depth) {
    const double d = r1 + r2 - depth;
    if (depth <= 0.0) return 0.0;
    if (d <= std::fabs(r1 - r2)) return 2.0 * lesser(r1, r2);
    const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    return 2.0 * std::sqrt(greater(0.0, r1 * r1 - x * x));
}

CYLPACK_HD Scenario reported_scenario(const PairFrame& pair, Vec3 n, Feature exact_i,
                                      Feature exact_j, double overlap) {
    const Cylinder &ci = pair.cylinder_i, &cj = pair.cylinder_j;
    const Feature fi =
        flat_feature(exact_i, n, pair.axis_i, ci.radius, ci.length, cj, pair.axis_j, overlap);
    const Feature fj =
        flat_feature(exact_j, n, pair.axis_j, cj.radius, cj.length, ci, pair.axis_i, overlap);
    const bool parallel = fi == Feature::band && fj == Feature::band &&
                          lesser(ci.length, cj.length) * norm(cross(pair.axis_i, pair.axis_j)) <=
                              lens_width(ci.radius, cj.radius, overlap);
    return scenario_of(fi, fj, parallel);
}

// Support point (world) of a posed cylinder in direction u; where the support set is a face or a
// band line, its centre.
CYLPACK_HD Vec3 support_point(const Cylinder& c, Vec3 centre, Vec3 a, Vec3 u) {
    const double along = dot(u, a);
    const Vec3 radial = normalized(u - along * a);
    const double sign = along > feature_angle_tolerance ? 1.0 : along < -feature_angle_tolerance ? -1.0 : 0.0;
    return centre + (sign * 0.5 * c.length) * a + c.radius * radial;
}

CYLPACK_HD double clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

// Area (m^2) of the part of a disk of radius r beyond a chord at signed distance h from its centre.
CYLPACK_HD double segment_area(double r, double h) {
    const double ratio = clamp(h / r, -1.0, 1.0);
    const double half_chord_squared = r * r - h * h;
    return r * r * std::acos(ratio) - h * std::sqrt(half_chord_squared > 0.0 ? half_chord_squared : 0.0);
}

// Face-face: centroid of the lens where the face disks overlap (radii r_i at 0 and r_j at distance
// e along the line of centres), as its distance from i's centre. Each circular segment has the
// first moment (2/3) c^3 about its own disk's centre (c the half-chord), so about i's centre the
// lens has (2/3) c^3 + (e A_j - (2/3) c^3) = e A_j: the centroid is at e A_j / (A_i + A_j).
CYLPACK_HD double lens_centroid_offset(double r_i, double r_j, double e) {
    if (e <= std::fabs(r_i - r_j)) return r_i <= r_j ? 0.0 : e;  // smaller disk lies inside
    if (e >= r_i + r_j) return 0.5 * e;                            // no lens: gap midpoint
    const double chord = (e * e + r_i * r_i - r_j * r_j) / (2.0 * e);
    const double area_i = segment_area(r_i, chord);
    const double area_j = segment_area(r_j, e - chord);
    return e * area_j / (area_i + area_j);
}

// Face of i (normal n = +-a_i) against the band of j (a_j perpendicular to n): middle of the part
// of j's contact line that lies over i's face disk, at mid-depth.
CYLPACK_HD Vec3 face_band_point(const Cylinder& ci, Vec3 xi, const Cylinder& cj, Vec3 xj, Vec3 aj,
                                Vec3 n, double overlap) {
    const Vec3 line_base = xj - cj.radius * n;
    const Vec3 base = reject(line_base - xi, n);  // in i's face plane, from i's axis
    const double centre_t = -dot(base, aj);
    const double miss_squared = norm_squared(base + centre_t * aj);
    double lo = -0.5 * cj.length, hi = 0.5 * cj.length;
    const double half_squared = ci.radius * ci.radius - miss_squared;
    double t;
    if (half_squared >= 0.0) {
        const double half = std::sqrt(half_squared);
        lo = greater(lo, centre_t - half);
        hi = lesser(hi, centre_t + half);
        t = lo <= hi ? 0.5 * (lo + hi) : clamp(centre_t, -0.5 * cj.length, 0.5 * cj.length);
    } else {
        t = clamp(centre_t, -0.5 * cj.length, 0.5 * cj.length);
    }
    return line_base + t * aj + (0.5 * overlap) * n;
}

// ---------------------------------------------------------------------------------------------
// Contact point of the edge labels: centroid of the contact section (docs/contact_point.md).
//
// The contact plane is the plane perpendicular to n at mid-depth, halfway between the support
// planes of i (in n) and j (in -n). The midpoint of the two deepest points lies on it and inside
// both bodies (for an edge, face or band, s - t n stays in the body for 0 <= t < its thickness
// along n), so the section S of the overlap by that plane, the intersection of the two bodies'
// plane sections, is a convex region with an interior. Its area centroid lies in S, hence in both
// bodies, and moves continuously with the poses wherever n and the depth do. It is the support
// point for a shallow, sharp edge contact and the centre of the contact patch where a face or a
// band lies nearly flat on the other body, where the support point jumps between rim points.

// A posed cylinder for the section computations: centre (m, in the caller's frame), unit axis.
struct SectionBody {
    Vec3 centre;
    Vec3 axis;
    double radius, half_length;
};

// Roots lo <= hi of a t^2 + 2 b t + c = 0 (a > 0), by the cancellation-free form; false if none.
CYLPACK_HD bool quadratic_roots(double a, double b, double c, double& lo, double& hi) {
    const double discriminant = b * b - a * c;
    if (discriminant < 0.0) return false;
    const double q = -(b + std::copysign(std::sqrt(discriminant), b));
    if (q == 0.0) {
        lo = hi = 0.0;
        return true;
    }
    const double r0 = q / a, r1 = c / q;
    lo = lesser(r0, r1);
    hi = greater(r0, r1);
    return true;
}

// One body's chords on the lines origin + xi e1 + t e2 (e1, e2 orthonormal in the contact plane)
// as functions of xi: what does not depend on xi, computed once per section, since
// section_centroid cuts ~15 chords. The line lies in the infinite cylinder where
// a t^2 + 2 (b0 + b1 xi) t + (c0 + c1 xi + c2 xi^2) <= 0 (the part across the axis within R) and
// between the face planes where |s0 + s1 xi + s2 t| <= L/2 (the axial coordinate).
struct SectionChords {
    double a;                 // |e2 across the axis|^2; 0 for lines along the axis
    double b0, b1;            // (r across the axis) . (e2 across the axis), linear in xi
    double c0, c1, c2;        // |r across the axis|^2 - R^2, quadratic in xi
    double s0, s1, s2, inverse_s2;
    double half_length;
};

CYLPACK_HD SectionChords section_chords(const SectionBody& c, Vec3 origin, Vec3 e1, Vec3 e2) {
    const Vec3 r0 = origin - c.centre;
    const Vec3 p0 = reject(r0, c.axis), p1 = reject(e1, c.axis), u = reject(e2, c.axis);
    SectionChords k;
    k.a = norm_squared(u);
    k.b0 = dot(p0, u);
    k.b1 = dot(p1, u);
    k.c0 = norm_squared(p0) - c.radius * c.radius;
    k.c1 = 2.0 * dot(p0, p1);
    k.c2 = norm_squared(p1);
    k.s0 = dot(c.axis, r0);
    k.s1 = dot(c.axis, e1);
    k.s2 = dot(c.axis, e2);
    k.inverse_s2 = k.s2 != 0.0 ? 1.0 / k.s2 : 0.0;
    k.half_length = c.half_length;
    return k;
}

// The interval [lo, hi] of t for which origin + xi e1 + t e2 lies in the solid cylinder; false
// where empty.
CYLPACK_HD bool chord_at(const SectionChords& k, double xi, double& lo, double& hi) {
    const double constant = k.c0 + xi * (k.c1 + xi * k.c2);
    if (k.a > 0.0) {
        if (!quadratic_roots(k.a, k.b0 + k.b1 * xi, constant, lo, hi)) return false;
    } else if (constant <= 0.0) {
        lo = -HUGE_VAL;
        hi = HUGE_VAL;
    } else {
        return false;
    }
    const double along = k.s0 + k.s1 * xi;
    if (k.s2 != 0.0) {
        const double t0 = (-k.half_length - along) * k.inverse_s2;
        const double t1 = (k.half_length - along) * k.inverse_s2;
        lo = greater(lo, lesser(t0, t1));
        hi = lesser(hi, greater(t0, t1));
    } else if (std::fabs(along) > k.half_length) {
        return false;
    }
    return lo <= hi;
}

// Extent [lo, hi] along e1 of body k's section by the plane, from its chord coefficients, in the
// plane's coordinates y = (xi, t); false where the plane misses the body. The section is the
// ellipse Q(y) = y^T M y + 2 w.y + c0 <= 0 (M = [[c2, b1], [b1, a]], w = (c1 / 2, b0); det M =
// (a.n)^2 for the orthonormal frame, axis_along_n = a.n) cut by the two face lines
// |s0 + s1 xi + s2 t| = L/2. A linear function on it is extreme either at an extreme point of the
// ellipse between those lines or at an end of the ellipse's chord on one of them, so those are the
// only candidates. Below det 1e-12 the ellipse's centre lies >= 1e6 R away along the axis, beyond
// the face lines, which then give the extent. (Scalar 2-D arithmetic on the coefficients
// section_centroid computes anyway: a third of the instructions of the 3-D form it replaced,
// which agreed with it to 3e-7 of the body's size on 2 million random planes.)
CYLPACK_HD bool section_extent_from(const SectionChords& k, double axis_along_n, double& lo,
                                    double& hi) {
    lo = HUGE_VAL;
    hi = -HUGE_VAL;
    const double m11 = k.c2, m12 = k.b1, m22 = k.a, w1 = 0.5 * k.c1, w2 = k.b0;
    const double g_squared = k.s1 * k.s1 + k.s2 * k.s2;
    if (g_squared > 0.0) {
        const double g = std::sqrt(g_squared);
        const double d1 = -k.s2 / g, d2 = k.s1 / g;
        const double qa = d1 * (m11 * d1 + m12 * d2) + d2 * (m12 * d1 + m22 * d2);
        for (int side = -1; side <= 1; side += 2) {
            const double offset = (side * k.half_length - k.s0) / g_squared;
            const double y1 = offset * k.s1, y2 = offset * k.s2;
            // M y + w, and Q at the base point: y.(M y + w) + w.y + c0.
            const double my1 = m11 * y1 + m12 * y2 + w1, my2 = m12 * y1 + m22 * y2 + w2;
            const double qb = d1 * my1 + d2 * my2;
            const double qc = y1 * my1 + y2 * my2 + w1 * y1 + w2 * y2 + k.c0;
            double l0, l1;
            if (qa > 0.0) {
                if (!quadratic_roots(qa, qb, qc, l0, l1)) continue;
            } else if (qc <= 0.0) {
                l0 = -HUGE_VAL;
                l1 = HUGE_VAL;
            } else {
                continue;
            }
            const double xi0 = y1 + l0 * d1, xi1 = y1 + l1 * d1;
            lo = lesser(lo, lesser(xi0, xi1));
            hi = greater(hi, greater(xi0, xi1));
        }
    }
    const double det = axis_along_n * axis_along_n;
    if (det > 1e-12 && m22 > 0.0) {
        // Centre y0 = -M^-1 w; kappa = w^T M^-1 w - c0; extremes y0 +- sqrt(kappa / (M^-1)_11) M^-1 e1.
        const double y1 = -(m22 * w1 - m12 * w2) / det, y2 = -(m11 * w2 - m12 * w1) / det;
        const double kappa = -(w1 * y1 + w2 * y2) - k.c0;
        if (kappa > 0.0) {
            const double scale = std::sqrt(kappa * det / m22);
            for (int side = -1; side <= 1; side += 2) {
                const double x1 = y1 + side * scale * m22 / det, x2 = y2 - side * scale * m12 / det;
                if (std::fabs(k.s0 + k.s1 * x1 + k.s2 * x2) > k.half_length) continue;
                lo = lesser(lo, x1);
                hi = greater(hi, x1);
            }
        }
    }
    return lo <= hi;
}

// Lines across the contact section (section_centroid): 8-point Gauss-Legendre in theta over
// (0, pi), as (cos theta_k, w_k sin theta_k), the weight already carrying the Jacobian of
// xi = mid + half cos theta.
inline constexpr int section_lines = 8;
inline constexpr double section_nodes[section_lines][2] = {
    {-0.9980552138505069, 0.009912027615086503}, {-0.949425384298819, 0.10968247133521508},
    {-0.7348899387554323, 0.334189396145489},    {-0.28416792390192885, 0.546216104904207},
    {0.2841679239019288, 0.546216104904207},     {0.7348899387554324, 0.3341893961454889},
    {0.949425384298819, 0.10968247133521508},    {0.9980552138505068, 0.009912027615086543}};

// Common chord of ci and cj on the line origin + xi e1 + t e2: its ends in t, and its length
// end - start (negative where the two chords are apart; `miss` where the line misses a body).
// Both sections are convex, so the length is a concave function of xi wherever it is defined.
CYLPACK_HD double common_chord(const SectionChords& ci, const SectionChords& cj, double xi,
                               double miss, double& start, double& end) {
    double lo_a, hi_a, lo_b, hi_b;
    if (!chord_at(ci, xi, lo_a, hi_a) || !chord_at(cj, xi, lo_b, hi_b)) return miss;
    start = greater(lo_a, lo_b);
    end = lesser(hi_a, hi_b);
    return end - start;
}

// End of the section's extent along e1 between outside (chord length g_out <= 0; -HUGE_VAL where
// that line misses a body) and inside (g_in > 0): the one zero of the common chord length g there.
// g = min(ends) - max(starts) is concave wherever both lines hit both sections (each section's
// chord ends are a concave and a convex function of xi), and negative values are the gap between
// the two chords. Concavity makes a secant through two points on one side of the zero a proven
// bound from outside (the function lies below it beyond them), so the bracket [lower, upper] holds
// the zero at every step. An end is usually a corner of the section, where two boundaries cross and
// g is linear on the outside up to the zero: there the secant through the outside end and a point
// 1 % in lands on the zero, and one evaluation just past it closes the bracket. Where the outside
// piece is curved (a rim's ellipse against the other body), inverse quadratic interpolation
// through the last two outside points and the latest inside one; bisection where neither advances.
// (Brent's method took 11.5 chords per end on the settled default bed, bisecting down from the
// inside because the steep outside piece and the nearly flat inside one put every interpolation
// next to the inside point; this takes 3.4.) Good to `tolerance` (m), so the end moves continuously
// with the poses to that resolution.
CYLPACK_HD double section_end(const SectionChords& ci, const SectionChords& cj, double outside,
                              double g_out, double inside, double g_in, double tolerance) {
    // t in [0, 1] from outside to inside. Evaluated points: the latest outside one (o, g_o; "real"
    // where its line hit both bodies) and the one before it (o2), the latest inside one (i) and
    // the one before it (i2).
    const double span = inside - outside;
    const double tol = tolerance / std::fabs(span);
    double o = 0.0, g_o = g_out, o2 = 0.0, g_o2 = 0.0;
    double i = 1.0, g_i = g_in, i2 = 0.0, g_i2 = 0.0;
    bool o_real = g_out > -HUGE_VAL, have_o2 = false, have_i2 = false;
    double lower = 0.0, upper = 1.0;
    int outside_run = 0;        // consecutive evaluations that landed outside
    bool bound_missed = false;  // the last step, just past the secant bound, landed outside
    for (int k = 0; k < 60; ++k) {
        if (have_o2 && g_o > g_o2) lower = greater(lower, o - g_o * (o - o2) / (g_o - g_o2));
        if (have_i2 && g_i2 > g_i) lower = greater(lower, i - g_i * (i2 - i) / (g_i2 - g_i));
        lower = lesser(lower, upper);
        if (upper - lower <= tol) break;
        const bool stalled = outside_run >= 4;
        bool bound_step = false;
        double t;
        if (k == 0 && o_real) {
            t = 0.01;
        } else if (lower > o && !bound_missed && !stalled) {
            t = lesser(lower + 0.5 * tol, 0.5 * (lower + upper));
            bound_step = true;
        } else if (have_o2 && !stalled) {
            t = o2 * (g_o * g_i) / ((g_o2 - g_o) * (g_o2 - g_i)) +
                o * (g_o2 * g_i) / ((g_o - g_o2) * (g_o - g_i)) +
                i * (g_o2 * g_o) / ((g_i - g_o2) * (g_i - g_o));
            if (!(t > lower + 0.5 * tol && t < upper - 0.5 * tol)) t = 0.5 * (lower + upper);
        } else {
            t = 0.5 * (lower + upper);
        }
        double start, end;
        const double g = common_chord(ci, cj, outside + t * span, -HUGE_VAL, start, end);
        bound_missed = bound_step && !(g > 0.0);
        if (g > 0.0) {
            i2 = i;
            g_i2 = g_i;
            have_i2 = true;
            i = t;
            g_i = g;
            upper = t;
            outside_run = 0;
        } else {
            const bool real = g > -HUGE_VAL;
            have_o2 = real && o_real;
            o2 = o;
            g_o2 = g_o;
            o = t;
            g_o = g;
            o_real = real;
            lower = greater(lower, t);
            ++outside_run;
        }
    }
    return outside + 0.5 * (lower + upper) * span;
}

// Area centroid of the intersection of the sections of ci and cj by the plane through origin
// perpendicular to n, as a point of that plane; false where it is empty. seed: a point of the
// plane inside both sections (the caller's support-point midpoint). The range along e1 is the
// extent of the intersection itself, not the common extent of the two sections (which can be
// much wider, where two slivers cross): from the common extent (section_extent_from), each end is
// moved in to the zero of the concave common chord length (section_end), found from the seed.
// Chords along e2 are exact (chord_at); across them, xi = mid + half cos(theta), and the
// integral over theta of chord(theta) sin(theta) by 8-point Gauss-Legendre (section_nodes): the
// substitution makes the integrand smooth at both kinds of range end (a chord length growing as
// a square root at a smooth end, linearly at a corner), so the rule converges fast wherever the
// chord length is smooth, and its symmetric nodes put the centroid of a disk or an ellipse at its
// centre. The error comes from kinks inside the range (corners of the section), ~1e-3 of the
// section's size. The range ends are continuous in the poses, so the centroid is too.
CYLPACK_HD bool section_centroid(const SectionBody& ci, const SectionBody& cj, Vec3 origin, Vec3 n,
                                 Vec3 e1, Vec3 e2, Vec3 seed, Vec3& centroid) {
    const SectionChords chords_i = section_chords(ci, origin, e1, e2);
    const SectionChords chords_j = section_chords(cj, origin, e1, e2);
    double lo_i, hi_i, lo_j, hi_j;
    if (!section_extent_from(chords_i, dot(ci.axis, n), lo_i, hi_i) ||
        !section_extent_from(chords_j, dot(cj.axis, n), lo_j, hi_j))
        return false;
    double lo = greater(lo_i, lo_j), hi = lesser(hi_i, hi_j);
    if (!(hi > lo)) return false;
    {
        const double span = hi - lo, tolerance = 1e-5 * span;
        double start, end;  // -HUGE_VAL: a line missing a body (at an end, by rounding)
        double inside = clamp(dot(seed - origin, e1), lo, hi);
        double g_in = common_chord(chords_i, chords_j, inside, -HUGE_VAL, start, end);
        if (!(g_in > 0.0)) {
            inside = 0.5 * (lo + hi);
            g_in = common_chord(chords_i, chords_j, inside, -HUGE_VAL, start, end);
        }
        if (g_in > 0.0) {
            // The ends are tried 1e-9 of the span inside: exactly at an extreme point of a
            // section the line misses it by rounding. A chord there means the end is within that
            // of the common extent's, which is kept (a jump of at most 1e-9 of the span).
            const double nudge = 1e-9 * span, near_lo = lo + nudge, near_hi = hi - nudge;
            const double g_lo = common_chord(chords_i, chords_j, near_lo, -HUGE_VAL, start, end);
            const double g_hi = common_chord(chords_i, chords_j, near_hi, -HUGE_VAL, start, end);
            const double new_lo =
                g_lo < 0.0 && near_lo < inside
                    ? section_end(chords_i, chords_j, near_lo, g_lo, inside, g_in, tolerance)
                    : lo;
            if (g_hi < 0.0 && near_hi > inside)
                hi = section_end(chords_i, chords_j, near_hi, g_hi, inside, g_in, tolerance);
            lo = new_lo;
        }
    }
    const double middle = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    double area = 0.0, moment_1 = 0.0, moment_2 = 0.0;
    for (int k = 0; k < section_lines; ++k) {
        const double xi = middle + half * section_nodes[k][0], weight = section_nodes[k][1];
        double start, end;
        const double chord = common_chord(chords_i, chords_j, xi, 0.0, start, end);
        if (chord > 0.0) {
            area += weight * chord;
            moment_1 += weight * chord * xi;
            moment_2 += weight * chord * 0.5 * (start + end);
        }
    }
    if (!(area > 0.0)) return false;
    centroid = origin + (moment_1 / area) * e1 + (moment_2 / area) * e2;
    return true;
}

// Frame (e1, e2) of the contact plane for section_centroid: e2, the direction of the chords, is
// the principal direction of the tensor t_i t_i^T + t_j t_j^T + s s^T, t = the part of each axis
// in the plane (long for a band lying in it, vanishing for a face), s = n x d / (2 reach) (at most
// 1/2; it takes over when both faces lie flat, and then sweeps a lens along its line of centres).
// So the chords run along a band and the sweep crosses its narrow width, whose extent
// section_extent_from gives exactly. An eigenvector of a 2x2 tensor is continuous except where its
// eigenvalues are equal; there (a disk on a disk, concentric) the direction is arbitrary and the
// rule is exact in every direction.
CYLPACK_HD void section_frame(Vec3 n, Vec3 axis_i, Vec3 axis_j, Vec3 offset, double reach, Vec3& e1,
                              Vec3& e2) {
    Vec3 b1, b2;
    orthonormal_basis(n, b1, b2);
    const Vec3 t_i = reject(axis_i, n), t_j = reject(axis_j, n);
    const Vec3 s = cross(n, offset) / (2.0 * reach);
    const double i1 = dot(t_i, b1), i2 = dot(t_i, b2), j1 = dot(t_j, b1), j2 = dot(t_j, b2);
    const double s1 = dot(s, b1), s2 = dot(s, b2);
    const double p = i1 * i1 + j1 * j1 + s1 * s1, r = i2 * i2 + j2 * j2 + s2 * s2;
    const double q = i1 * i2 + j1 * j2 + s1 * s2;
    const double largest = 0.5 * (p + r) + std::sqrt(0.25 * (p - r) * (p - r) + q * q);
    // Either (largest - r, q) or (q, largest - p) is the eigenvector; the larger one is accurate.
    double u1 = largest - r, u2 = q;
    if (p < r) {
        u1 = q;
        u2 = largest - p;
    }
    const double length = std::sqrt(u1 * u1 + u2 * u2);
    e2 = length > 0.0 ? (u1 / length) * b1 + (u2 / length) * b2 : b1;
    e1 = cross(e2, n);
}

// Contact point (relative to i's centre) as the centroid of the contact section: the section of
// both bodies by the plane perpendicular to n at mid-depth, overlap/2 inside i's support plane;
// seed (relative to i's centre) a point of that plane in both bodies. False where
// section_centroid finds it empty (the caller keeps its own point).
CYLPACK_HD bool contact_section_point(const PairFrame& pair, Vec3 n, double overlap, Vec3 e1,
                                      Vec3 e2, Vec3 seed, Vec3& point) {
    const SectionBody body_i{Vec3{}, pair.axis_i, pair.cylinder_i.radius,
                             0.5 * pair.cylinder_i.length};
    const SectionBody body_j{pair.offset, pair.axis_j, pair.cylinder_j.radius,
                             0.5 * pair.cylinder_j.length};
    const Vec3 origin = (support_extent(pair.cylinder_i, pair.axis_i, n) - 0.5 * overlap) * n;
    return section_centroid(body_i, body_j, origin, n, e1, e2, seed, point);
}

// A band's section by a plane parallel to its axis (band-band skewed): the rectangle of the
// plane's points within R of the axis and between the face planes, as a centre, unit direction
// along the axis and half-sides in the plane's coordinates (e1, e2 about origin). A normal labelled
// band lies within feature_angle_tolerance of perpendicular to the axis, so the exact section
// (an ellipse 1e9 R long, cut by the face lines) differs from the rectangle by far less than
// rounding of the depth. False where the plane misses the band.
struct BandStrip {
    double centre_1, centre_2, along_1, along_2, half_length, half_width;
};

CYLPACK_HD bool band_strip(const SectionBody& c, Vec3 origin, Vec3 n, Vec3 e1, Vec3 e2,
                           BandStrip& strip) {
    const Vec3 relative = c.centre - origin;
    const double height = dot(relative, n);  // of the axis above the plane (m)
    const double half_width_squared = c.radius * c.radius - height * height;
    const Vec3 along = reject(c.axis, n);
    const double g = norm(along);
    if (!(half_width_squared > 0.0) || !(g > 0.0)) return false;
    // Face planes a.(x - centre) = +-L/2 at x = centre - height n + s along/g: s = (+-L/2 +
    // (a.n) height) / g, a middle shifted by (a.n) height / g (~1e-9 R).
    const double shift = dot(c.axis, n) * height / g;
    strip.along_1 = dot(along, e1) / g;
    strip.along_2 = dot(along, e2) / g;
    strip.centre_1 = dot(relative, e1) + shift * strip.along_1;
    strip.centre_2 = dot(relative, e2) + shift * strip.along_2;
    strip.half_length = c.half_length / g;
    strip.half_width = std::sqrt(half_width_squared);
    return true;
}

// Contact point (relative to i's centre) for band-band skewed: the area centroid of the contact
// section, which is the intersection of the two band rectangles (band_strip), a convex polygon of
// at most 8 vertices. It is clipped exactly (Sutherland-Hodgman) and its centroid taken by the
// shoelace formula, so the point needs no frame and is the same for i and j swapped to rounding.
// False where the crossing is empty (the caller keeps its own point).
CYLPACK_HD bool band_crossing_point(const PairFrame& pair, Vec3 n, double overlap, Vec3& point) {
    const SectionBody body_i{Vec3{}, pair.axis_i, pair.cylinder_i.radius,
                             0.5 * pair.cylinder_i.length};
    const SectionBody body_j{pair.offset, pair.axis_j, pair.cylinder_j.radius,
                             0.5 * pair.cylinder_j.length};
    const Vec3 origin = (support_extent(pair.cylinder_i, pair.axis_i, n) - 0.5 * overlap) * n;
    Vec3 e1, e2;
    orthonormal_basis(n, e1, e2);
    BandStrip strip_i, strip_j;
    if (!band_strip(body_i, origin, n, e1, e2, strip_i) ||
        !band_strip(body_j, origin, n, e1, e2, strip_j))
        return false;
    // i's rectangle, about its centre (for precision), clipped by the four sides of j's.
    constexpr int most = 8;
    double x[most], y[most], next_x[most], next_y[most];
    const double u1 = strip_i.along_1, u2 = strip_i.along_2;
    int count = 0;
    for (const double a : {1.0, -1.0}) {
        for (const double b : {1.0, -1.0}) {
            const double along = a * strip_i.half_length, across = a * b * strip_i.half_width;
            x[count] = along * u1 - across * u2;
            y[count] = along * u2 + across * u1;
            ++count;
        }
    }
    const double c1 = strip_j.centre_1 - strip_i.centre_1, c2 = strip_j.centre_2 - strip_i.centre_2;
    const double v1 = strip_j.along_1, v2 = strip_j.along_2;
    // Sides of j: s (p - c).w <= h for w = +-v (half_length) and +-v rotated (half_width).
    const double side_w1[4] = {v1, -v1, -v2, v2}, side_w2[4] = {v2, -v2, v1, -v1};
    const double side_h[4] = {strip_j.half_length, strip_j.half_length, strip_j.half_width,
                              strip_j.half_width};
    for (int side = 0; side < 4 && count > 0; ++side) {
        const double w1 = side_w1[side], w2 = side_w2[side], h = side_h[side];
        int kept = 0;
        for (int k = 0; k < count; ++k) {
            const int l = (k + 1) % count;
            const double below_k = h - ((x[k] - c1) * w1 + (y[k] - c2) * w2);
            const double below_l = h - ((x[l] - c1) * w1 + (y[l] - c2) * w2);
            if (below_k >= 0.0 && kept < most) {
                next_x[kept] = x[k];
                next_y[kept] = y[k];
                ++kept;
            }
            if ((below_k >= 0.0) != (below_l >= 0.0) && kept < most) {
                const double t = below_k / (below_k - below_l);
                next_x[kept] = x[k] + t * (x[l] - x[k]);
                next_y[kept] = y[k] + t * (y[l] - y[k]);
                ++kept;
            }
        }
        count = kept;
        for (int k = 0; k < count; ++k) {
            x[k] = next_x[k];
            y[k] = next_y[k];
        }
    }
    double area = 0.0, moment_1 = 0.0, moment_2 = 0.0;
    for (int k = 0; k < count; ++k) {
        const int l = (k + 1) % count;
        const double cross_kl = x[k] * y[l] - x[l] * y[k];
        area += cross_kl;
        moment_1 += (x[k] + x[l]) * cross_kl;
        moment_2 += (y[k] + y[l]) * cross_kl;
    }
    if (!(std::fabs(area) > 0.0)) return false;
    const double p1 = strip_i.centre_1 + moment_1 / (3.0 * area);
    const double p2 = strip_i.centre_2 + moment_2 / (3.0 * area);
    point = origin + p1 * e1 + p2 * e2;
    return true;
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

// Looks for a point in both bodies, which proves that they overlap: the midpoint of the axis
// segments' closest points, the deepest points of i and j for normal n, and the points of each
// body nearest the other's deepest point.
CYLPACK_HD bool overlap_witness(const PairFrame& pair, Vec3 n) {
    const Cylinder& ci = pair.cylinder_i;
    const Cylinder& cj = pair.cylinder_j;
    Vec3 on_i, on_j;
    closest_points_of_segments(Vec3{}, pair.axis_i, 0.5 * ci.length, pair.offset, pair.axis_j,
                               0.5 * cj.length, on_i, on_j);
    // Points on the surface of one body are pulled towards its centre by 1e-12 of their
    // distance, which keeps them in that body despite rounding (it is convex about its centre).
    constexpr double inward = 1.0 - 1e-12;
    const Vec3 deepest_i = inward * support_point(ci, Vec3{}, pair.axis_i, n);
    const Vec3 deepest_j =
        pair.offset + inward * (support_point(cj, pair.offset, pair.axis_j, -n) - pair.offset);
    const Vec3 witnesses[5] = {
        0.5 * (on_i + on_j), deepest_j, deepest_i,
        inward * nearest_point(ci, Vec3{}, pair.axis_i, deepest_j),
        pair.offset + inward * (nearest_point(cj, pair.offset, pair.axis_j, deepest_i) - pair.offset)};
    for (const Vec3& q : witnesses)
        if (contains(ci, Vec3{}, pair.axis_i, q) && contains(cj, pair.offset, pair.axis_j, q))
            return true;
    // Then a few alternating projections from between the deepest points, where a shallow
    // overlap's lens lies.
    Vec3 q = 0.5 * (deepest_i + deepest_j);
    for (int k = 0; k < 3; ++k) {
        const Vec3 p = inward * nearest_point(ci, Vec3{}, pair.axis_i, q);
        if (contains(cj, pair.offset, pair.axis_j, p)) return true;
        q = pair.offset + inward * (nearest_point(cj, pair.offset, pair.axis_j, p) - pair.offset);
        if (contains(ci, Vec3{}, pair.axis_i, q)) return true;
    }
    return false;
}

}  // namespace cylpack::detail
