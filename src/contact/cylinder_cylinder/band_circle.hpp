// Strata (c) and (d) of the narrow phase: the band circle n . a_b = 0 of one body b, the other
// body o giving its edge. On that great circle h_b(n) = R_b, so min f = R_b less the distance from
// b's axis to the projection of o: solved in closed form (solve_band_circle) except where the axis
// meets that projection, where a sampled and Newton-refined search runs (search_band_circle); a
// lower bound over the whole circle skips it where it cannot beat the best so far.
#pragma once

#include <cmath>

#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// Samples on a band great circle; a multiple of 4 so that the kinks of f (n.a_other = 0) and the
// narrow valley next to the other body's face (n along the projection of a_other) are samples.
inline constexpr int band_circle_samples = 32;

// Band circle: n perpendicular to the axis of body b (its band), the other body o contributing
// its edge. With n = cos(psi) e1 + sin(psi) e2, e1 along the projection w of a_o (|w| = s),
//   f(psi) = R_b + (L_o/2) s |cos psi| + R_o sqrt(1 - s^2 cos^2 psi) - (d1 cos psi + d2 sin psi),
// R_b minus the signed 2-D distance from b's axis to the projection of o (the hull of the two
// projected rim ellipses). The kinks at cos psi = 0 are band-band crossings, handled in closed
// form.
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
        first =
            -piece * half_extent * sn + other_radius * s_squared * c * sn / q + d1 * sn - d2 * c;
        second = -piece * half_extent * c +
                 other_radius * s_squared *
                     ((c * c - sn * sn) / q - s_squared * c * c * sn * sn / (q * q * q)) +
                 d1 * c + d2 * sn;
    }
};

// Zero of f' inside (lo, hi) on one smooth piece, given f'(lo) < 0 < f'(hi): Newton on f' kept
// inside a shrinking sign bracket, bisection where Newton would leave it (rtsafe, Numerical
// Recipes 9.4). The bracket guarantees convergence to a local minimum of f.
CYLPACK_HD double minimise_in_bracket(const BandCircle& circle, double lo, double hi,
                                      double piece) {
    double x = 0.5 * (lo + hi);
    for (int iteration = 0; iteration < 60; ++iteration) {
        double first = 0.0, second = 0.0;
        circle.derivatives(x, piece, first, second);
        if (first < 0.0)
            lo = x;
        else
            hi = x;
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
    const BandCircle circle{band_radius, 0.5 * other.length * s, other.radius,
                            s * s,       dot(pair.offset, e1),   dot(pair.offset, e2)};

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
// x = (r0 y0 / (s + r0), y1 / (s + 1)), s > 0 the root of
//     T(s) = (r0 z0/(s+r0))^2 + (z1/(s+1))^2 = 1,
// solved on 1/sqrt(T) - 1, which is nearly linear in s (one term dominates at either end), by
// Newton kept inside the bracket [max(z1 - 1, r0 z0 - r0, 0), |(r0 z0, z1)| - 1], bisection where a
// step would leave it. Returns false if y is on or inside the ellipse.
CYLPACK_HD bool nearest_on_ellipse_outside(double e0, double e1, double y0, double y1, double& x0,
                                           double& x1) {
    const double z0 = y0 / e0, z1 = y1 / e1;
    if (z0 * z0 + z1 * z1 <= 1.0) return false;
    if (y1 == 0.0) {
        x0 = e0;
        x1 = 0.0;
        return true;
    }
    if (y0 == 0.0) {
        x0 = 0.0;
        x1 = e1;
        return true;
    }
    const double ratio = e0 / e1, r0 = ratio * ratio, n0 = r0 * z0;
    double lo = greater(greater(z1 - 1.0, n0 - r0), 0.0);
    double hi = std::sqrt(n0 * n0 + z1 * z1) - 1.0;
    double root = lo;
    for (int iteration = 0; iteration < 40; ++iteration) {
        const double a = n0 / (root + r0), b = z1 / (root + 1.0);
        const double t = a * a + b * b;
        const double inverse_root_t = 1.0 / std::sqrt(t);
        const double phi = inverse_root_t - 1.0;
        // phi exactly 0: the root to rounding. Without this exit the next Newton step lands on the
        // bracket's end, is refused, and the rest of the loop bisects down to 1e-15.
        if (phi == 0.0) break;
        if (phi < 0.0)
            lo = root;
        else
            hi = root;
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

// Stratum (c) (or (d), i and j swapped): f on the band circle of body b (axis band_axis), the other
// body giving its edge. Skipped where a lower bound of f over the whole circle shows that it
// cannot beat the best so far (consider() would keep the old best anyway); otherwise the
// closed-form minimum (solve_band_circle), and only where the band axis meets the other body's
// projection (min f >= R_b, so only where R_b lies below the prune level: overlaps deeper than
// R_b, or than R_b / 2 when near minima are kept) the sampled search.
CYLPACK_HD void minimise_band_circle(const PairFrame& pair, Vec3 band_axis, const Cylinder& band,
                                     Vec3 other_axis, const Cylinder& other, BestDirection& best) {
    if (band_circle_lower_bound(pair, band_axis, band.radius, other_axis, other) <
            best.prune_level() - pair.tie_margin &&
        !solve_band_circle(pair, band_axis, other_axis, other, best) &&
        band.radius < best.prune_level() - pair.tie_margin)
        search_band_circle(pair, band_axis, band.radius, other_axis, other, best);
}

}  // namespace cylpack::detail
