// The contact point of the edge labels and of skewed bands: the area centroid of the contact
// section (docs/contact_point.md).
//
// The contact plane is the plane perpendicular to n at mid-depth, halfway between the support
// planes of i (in n) and j (in -n). The midpoint of the two deepest points lies on it and inside
// both bodies (for an edge, face or band, s - t n stays in the body for 0 <= t < its thickness
// along n), so the section S of the overlap by that plane, the intersection of the two bodies'
// plane sections, is a convex region with an interior. Its area centroid lies in S, hence in both
// bodies, and moves continuously with the poses wherever n and the depth do. It is the support
// point for a shallow, sharp edge contact and the centre of the contact patch where a face or a
// band lies nearly flat on the other body, where the support point jumps between rim points.
// section_centroid integrates exact chords across the section's own extent (the edge labels);
// band_crossing_point clips the two band rectangles exactly (band-band skewed).
#pragma once

#include <cmath>
#include <initializer_list>

#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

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
    double a;           // |e2 across the axis|^2; 0 for lines along the axis
    double b0, b1;      // (r across the axis) . (e2 across the axis), linear in xi
    double c0, c1, c2;  // |r across the axis|^2 - R^2, quadratic in xi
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
// the face lines, which then give the extent. Scalar 2-D arithmetic on the chord coefficients,
// which section_centroid computes anyway.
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
        // Centre y0 = -M^-1 w; kappa = w^T M^-1 w - c0; extremes
        // y0 +- sqrt(kappa / (M^-1)_11) M^-1 e1.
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
// (Brent's method bisects down from the inside here: the steep outside piece and the nearly flat
// inside one put every interpolation next to the inside point.) Good to `tolerance` (m), so the
// end moves continuously with the poses to that resolution.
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

}  // namespace cylpack::detail
