// Stratum (e) of the narrow phase: rim against rim, the smooth edge-edge region. Every critical
// point of f there is a critical point of the distance between the two rim circles, the zero of a
// closed-form slope in one rim angle, bracketed with Lipschitz and monotonicity proofs and refined
// by safeguarded Newton (search_rim_branch). Tests from the rim planes and the normal cones rule
// out rim pairs that cannot hold the minimiser (rim_plane_reached, rim_crossing_possible).
#pragma once

#include <cmath>

#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "contact/cylinder_cylinder/overlap_witness.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// Samples on a rim circle where the rim-rim critical points are bracketed (a multiple of 4); the
// intervals between them are then resolved by proof or halving (search_rim_branch), so the count
// trades first samples against halvings (bench/README.md, 2026-12-24, for how 8 was chosen).
inline constexpr int rim_samples = 8;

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
    // at both ends, and computing it apart would repeat the point.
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
        if (s.slope < 0.0)
            a = x;
        else
            b = x;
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
    const double offset_in_plane =
        norm(circles.delta -
             dot(circles.delta, cross(circles.u, circles.v)) * cross(circles.u, circles.v));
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
            const double limit =
                greater(best.value > 0.0 ? best.prune_level() : 0.0, floor_limit) + 1e-12 * scale;
            if (0.5 * (lo.distance + hi.distance - r_a * h) > limit) continue;
            const bool sign_change =
                (lo.slope <= 0.0 && hi.slope >= 0.0) || (lo.slope >= 0.0 && hi.slope <= 0.0);
            const double rho_min = 0.5 * (lo.rho + hi.rho - r_a * h);
            if (rho_min > 0.0) {
                const double distance_max = 0.5 * (lo.distance + hi.distance + r_a * h);
                const double m1 = r_a * r_a * (1.0 + r_b / rho_min) + r_a * distance_max;
                if (!sign_change && std::fabs(lo.slope) + std::fabs(hi.slope) > m1 * h) continue;
                const double ratio = r_a / rho_min;
                const double m2 =
                    r_a * offset_in_plane + r_b * r_a * (1.0 + 6.0 * ratio * (1.0 + ratio));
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
                        consider_rim_pair_at(
                            pair, circles, rim_slope_zero(circles, lo, hi, negligible_slope), best);
                        if (best.separated) return;
                    }
                    continue;
                }
            }
            const bool flat =
                std::fabs(lo.slope) <= negligible_slope && std::fabs(hi.slope) <= negligible_slope;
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
// of either body) the band circles and the face candidates find it, not the rim search.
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
// the extent: without it, every overlapping rim-rim contact would be skipped (P_i itself need not
// lie inside j).
CYLPACK_HD bool rim_plane_reached(double half_length, double sigma, Vec3 axis,
                                  Vec3 from_centre_to_other, double other_extent_along_axis) {
    return half_length - sigma * dot(axis, from_centre_to_other) <= other_extent_along_axis;
}

// Stratum (e): each rim of i against each rim of j (search_rim_pair), skipping a rim whose plane
// the other body does not reach even when moved by the best depth so far (at the
// minimum-translation contact it touches that rim), and, once a point in both bodies proves the
// overlap (overlap_proven), a rim pair whose circles do not come within the best depth of each
// other: at an edge-edge critical point P_i - P_j = f n, so |P_i - P_j| = depth <= best, with each
// point on the inner side of the other's rim plane and within its radius (rim_crossing_possible).
// Returns as soon as some f < 0 proves separation (best.separated).
CYLPACK_HD void search_rim_pairs(const PairFrame& pair, bool overlap_proven, BestDirection& best) {
    const Cylinder &cylinder_i = pair.cylinder_i, &cylinder_j = pair.cylinder_j;
    const Vec3 axis_i = pair.axis_i, axis_j = pair.axis_j, offset = pair.offset;
    double witness_value = best.value;
    const double extent_j_along_i = support_extent(cylinder_j, axis_j, axis_i);
    const double extent_i_along_j = support_extent(cylinder_i, axis_i, axis_j);
    // The rims facing the other body first: where they hold the contact, the normal they give
    // usually proves the overlap and rules out the other pairs.
    const double facing_i = dot(axis_i, offset) >= 0.0 ? 1.0 : -1.0;
    const double facing_j = dot(axis_j, offset) <= 0.0 ? 1.0 : -1.0;
    for (int side_i = 0; side_i < 2; ++side_i) {
        const double sigma_i = side_i == 0 ? facing_i : -facing_i;
        if (!rim_plane_reached(0.5 * cylinder_i.length, sigma_i, axis_i, offset,
                               extent_j_along_i + best.prune_level()))
            continue;
        for (int side_j = 0; side_j < 2; ++side_j) {
            const double sigma_j = side_j == 0 ? facing_j : -facing_j;
            if (!rim_plane_reached(0.5 * cylinder_j.length, sigma_j, axis_j, -offset,
                                   extent_i_along_j + best.prune_level()))
                continue;
            const Vec3 rim_i = (sigma_i * 0.5 * cylinder_i.length) * axis_i;
            const Vec3 rim_j = offset + (sigma_j * 0.5 * cylinder_j.length) * axis_j;
            // The best normal may just have moved to a rim pair: look again.
            if (!overlap_proven && best.value != witness_value) {
                witness_value = best.value;
                overlap_proven = overlap_witness(pair, best.normal);
            }
            const double within = best.prune_level() + pair.tie_margin;
            if (overlap_proven &&
                !(rim_crossing_possible(rim_i, axis_i, cylinder_i.radius, rim_j, axis_j,
                                        cylinder_j.radius, sigma_j, within) &&
                  rim_crossing_possible(rim_j, axis_j, cylinder_j.radius, rim_i, axis_i,
                                        cylinder_i.radius, sigma_i, within)))
                continue;
            search_rim_pair(pair, sigma_i, sigma_j, best, overlap_proven);
            if (best.separated) return;
        }
    }
}

}  // namespace cylpack::detail
