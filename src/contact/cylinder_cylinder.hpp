// Exact narrow phase between two flat-ended cylinders: penetration depth as the global minimum of
// the directional overlap over the unit sphere (see cylinder_cylinder_detail.hpp for the notation).
//
// The minimiser of f(n) = h_i(n) + h_j(n) - n.d lies on one of the normal-cone strata of the two
// bodies, and each is searched where it can hold it:
//  (a) face of i, n = +-a_i, and face of j, n = +-a_j (closed form);
//  (b) band-band crossing, n = +-a_i x a_j / |a_i x a_j|, plus n along the part of d across each
//      axis (exact for parallel axes) (closed form);
//  (c) band of i against an edge of j: f on the great circle n . a_i = 0, whose minimum is R_i less
//      the distance from the axis of i to the projection of j (closed form, solve_band_circle);
//      only where that axis meets the projection, the older sampled search; (d) i and j swapped;
//  (e) edge against edge, the smooth region: every critical point of f there is a critical point
//      of the distance between the two rim circles, the zeros of a closed-form slope in one rim
//      angle, bracketed with Lipschitz and monotonicity proofs and refined by safeguarded Newton.
// The result is the lowest f found; any f < 0 proves separation. The cases the paper adds to
// Kodam's table are no special code here:
//  - Guo's special case (radial overlap > axial overlap for a face-edge geometry) is the band
//    circle (c)/(d) winning over the face (a): the minimum decides, not a criterion;
//  - a thin disk j whose two rims both touch one rim of i: f on the band circle of i is the
//    maximum of the two rim terms of j, so a minimum where both are equal is found by (c);
//  - two rims of j crossing two rims of i (rod ends crossing, axis closest points off the
//    segments): the crossing direction (b) is only an upper bound there and the rims (e) or band
//    circles (c)/(d) give the lower, true depth.
#pragma once

#include "contact/contact_geometry.hpp"
#include "contact/cylinder_cylinder_detail.hpp"
#include "contact/near_minima.hpp"
#include "contact/separation_hint.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack {

namespace detail {

// The separation proven by best.separating, kept as the pair's hint for its next call.
CYLPACK_HD ContactGeometry separated(const BestDirection& best, SeparationHint& hint) {
    hint = {static_cast<float>(best.separating.x), static_cast<float>(best.separating.y),
            static_cast<float>(best.separating.z)};
    return {};
}

// A cached direction accepted as a proof of separation only where f is below this (m) along it.
// The search below finds the global minimum of f to rounding (~1e-16 size), so wherever the hint
// gives f < -margin the search would also have found some f < 0 and returned no contact: the
// result is the same with or without the hint, and the hint only saves the search. Between -margin
// and 0 the full search decides.
inline constexpr double hint_margin_fraction = 1e-9;

}  // namespace detail

// collide (below): contact between cylinder i at pose_i and cylinder j at pose_j; normal from i
// towards j, overlap the penetration depth (m), point midway between the deepest points
// (contact_geometry.hpp).
// hint: the caller's memory for this pair (temporal coherence). On entry a nonzero hint is tried
// first as a separating direction; on return it holds the direction that proved the pair
// separated, or zero where the pair touches. Bounding spheres apart leave it as it was. The
// result does not depend on the hint (detail::hint_margin_fraction).
//
// collide_with_axes is the same with each pose given as its centre and unit axis, the
// normalized(axis(pose)) that collide computes (a caller that meets each particle in many pairs
// computes it once per particle: the same bits). With with_point false it leaves the point
// unset: the contact law takes its point from smoothed_contact.hpp.
CYLPACK_HD ContactGeometry collide_with_axes(const Cylinder& cylinder_i, Vec3 centre_i,
                                             Vec3 unit_axis_i, const Cylinder& cylinder_j,
                                             Vec3 centre_j, Vec3 unit_axis_j,
                                             SeparationHint& hint, bool with_point = true,
                                             NearMinima* near_minima = nullptr) {
    using namespace detail;
    const Vec3 offset = centre_j - centre_i;
    const double reach = bounding_radius(cylinder_i) + bounding_radius(cylinder_j);
    if (norm_squared(offset) > reach * reach) return {};

    const double size = cylinder_i.radius + cylinder_j.radius + cylinder_i.length + cylinder_j.length;
    const PairFrame pair{cylinder_i, cylinder_j, unit_axis_i, unit_axis_j, offset, 1e-14 * size};
    const Vec3 axis_i = pair.axis_i, axis_j = pair.axis_j;
    if (hint.x != 0.0f || hint.y != 0.0f || hint.z != 0.0f) {
        const Vec3 n = normalized(Vec3{hint.x, hint.y, hint.z});
        const double value = support_extent(cylinder_i, axis_i, n) +
                             support_extent(cylinder_j, axis_j, n) - std::fabs(dot(n, offset));
        if (value < -hint_margin_fraction * size) return {};
        hint = {};
    }
    BestDirection best;
    best.near_minima = near_minima;

    // (a), (b): closed-form candidates, cheapest first, also the fast rejection of most
    // separated pairs whose bounding spheres overlap.
    consider(pair, axis_i, best);
    consider(pair, axis_j, best);
    if (best.separated) return separated(best, hint);
    const Vec3 crossing = cross(axis_i, axis_j);
    const double crossing_norm = norm(crossing);
    if (crossing_norm > feature_angle_tolerance) consider(pair, crossing / crossing_norm, best);
    const Vec3 across_i = reject(offset, axis_i), across_j = reject(offset, axis_j);
    if (norm_squared(across_i) > 0.0) consider(pair, normalized(across_i), best);
    if (norm_squared(across_j) > 0.0) consider(pair, normalized(across_j), best);
    if (best.separated) return separated(best, hint);

    // Cheap certificates before any iterative search: alternating projections either put a
    // point in both bodies (overlap proven) or give axes along the gap, often separating.
    bool overlap_proven = overlap_witness_or_separation(pair, best, 1);
    if (best.separated) return separated(best, hint);

    // (c), (d): band circles, skipped where a lower bound of f over the whole circle shows that
    // it cannot beat the best so far (consider() would keep the old best anyway).
    // Otherwise the closed-form minimum (solve_band_circle); only where the band axis meets the
    // other body's projection (min f >= R_b, so only for overlaps deeper than R_b) does the
    // sampled search run.
    if (band_circle_lower_bound(pair, axis_i, cylinder_i.radius, axis_j, cylinder_j) <
            best.prune_level() - pair.tie_margin &&
        !solve_band_circle(pair, axis_i, axis_j, cylinder_j, best) &&
        cylinder_i.radius < best.value - pair.tie_margin)
        search_band_circle(pair, axis_i, cylinder_i.radius, axis_j, cylinder_j, best);
    if (best.separated) return separated(best, hint);
    if (band_circle_lower_bound(pair, axis_j, cylinder_j.radius, axis_i, cylinder_i) <
            best.prune_level() - pair.tie_margin &&
        !solve_band_circle(pair, axis_j, axis_i, cylinder_i, best) &&
        cylinder_j.radius < best.value - pair.tie_margin)
        search_band_circle(pair, axis_j, cylinder_j.radius, axis_i, cylinder_i, best);
    if (best.separated) return separated(best, hint);

    // A point in both bodies proves that they overlap, so that no f < 0 remains to be found; then
    // a rim pair can only hold the minimiser if its two rim circles come within the best depth of
    // each other: at an edge-edge critical point P_i - P_j = f n, so |P_i - P_j| = depth <= best,
    // with each point on the inner side of the other's rim plane and within its radius
    // (rim_crossing_possible).
    double witness_value = best.value;
    if (!overlap_proven) overlap_proven = overlap_witness(pair, best.normal);
    // (e): rim pairs, skipping a rim whose plane the other body does not reach even when moved
    // by the best depth so far (at the minimum-translation contact it touches that rim).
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
            if (best.separated) return separated(best, hint);
        }
    }
    if (!(best.value > 0.0)) return {};

    ContactGeometry result;
    result.touching = true;
    result.overlap = best.value;
    const Vec3 n = best.normal;
    result.normal = n;
    const Feature feature_i = feature_of(n, axis_i);
    const Feature feature_j = feature_of(n, axis_j);
    const Vec3 x_i = centre_i, x_j = centre_j;
    const double overlap = best.value;
    // The exact class picks the contact-point formula; the reported label is overlap-relative
    // (reported_scenario).
    const Scenario exact =
        scenario_of(feature_i, feature_j,
                    feature_i == Feature::band && feature_j == Feature::band &&
                        norm(cross(axis_i, axis_j)) <= feature_angle_tolerance);
    result.scenario = reported_scenario(pair, n, feature_i, feature_j, overlap);
    if (!with_point) return result;
    switch (exact) {
        case Scenario::face_face: {
            // Lens of the two face disks, at mid-depth between the faces.
            const Vec3 lateral = reject(offset, n);
            const double e = norm(lateral);
            const Vec3 direction = e > 0.0 ? lateral / e : Vec3{};
            result.point = x_i + (0.5 * cylinder_i.length - 0.5 * overlap) * n +
                           lens_centroid_offset(cylinder_i.radius, cylinder_j.radius, e) * direction;
            break;
        }
        case Scenario::face_band:
            result.point = feature_i == Feature::face
                               ? face_band_point(cylinder_i, x_i, cylinder_j, x_j, axis_j, n, overlap)
                               : face_band_point(cylinder_j, x_j, cylinder_i, x_i, axis_i, -n, overlap);
            break;
        case Scenario::band_band_parallel: {
            // Middle of the common stretch of the two contact lines.
            const double along = dot(offset, axis_i);
            const double lo = std::fmax(-0.5 * cylinder_i.length, along - 0.5 * cylinder_j.length);
            const double hi = std::fmin(0.5 * cylinder_i.length, along + 0.5 * cylinder_j.length);
            result.point = x_i + (0.5 * (lo + hi)) * axis_i + (cylinder_i.radius - 0.5 * overlap) * n;
            break;
        }
        case Scenario::band_band_skewed: {
            Vec3 on_i, on_j;
            closest_points_of_segments(x_i, axis_i, 0.5 * cylinder_i.length, x_j, axis_j,
                                       0.5 * cylinder_j.length, on_i, on_j);
            result.point = 0.5 * ((on_i + cylinder_i.radius * n) + (on_j - cylinder_j.radius * n));
            // The centroid of the crossing of the two band sections: the same point where the
            // crossing lies within both rods, and continuous where it moves past an end or the
            // axes turn parallel (the clamped closest points jump there).
            Vec3 centroid;
            if (band_crossing_point(pair, n, overlap, centroid)) result.point = x_i + centroid;
            break;
        }
        default: {
            // An edge on at least one side: its support point is unique; the other side's deepest
            // point lies overlap further along the normal.
            const Vec3 deepest_i = support_point(cylinder_i, x_i, axis_i, n);
            const Vec3 deepest_j = support_point(cylinder_j, x_j, axis_j, -n);
            if (feature_i == Feature::edge && feature_j == Feature::edge)
                result.point = 0.5 * (deepest_i + deepest_j);
            else if (feature_j == Feature::edge)
                result.point = deepest_j + (0.5 * overlap) * n;
            else
                result.point = deepest_i - (0.5 * overlap) * n;
            // That point jumps between rim points where a face or a band of the edge body lies
            // nearly flat on the other body; the centroid of the contact section does not, and
            // tends to it for a sharp, shallow edge contact (contact_section_point).
            Vec3 e1, e2, centroid;
            section_frame(n, axis_i, axis_j, offset, reach, e1, e2);
            if (contact_section_point(pair, n, overlap, e1, e2, result.point - x_i, centroid))
                result.point = x_i + centroid;
            break;
        }
    }
    return result;
}

CYLPACK_HD ContactGeometry collide(const Cylinder& cylinder_i, const Pose& pose_i,
                                   const Cylinder& cylinder_j, const Pose& pose_j,
                                   SeparationHint& hint) {
    const Vec3 offset = pose_j.position - pose_i.position;
    const double reach = bounding_radius(cylinder_i) + bounding_radius(cylinder_j);
    if (norm_squared(offset) > reach * reach) return {};
    // Axes renormalised: a quaternion's rounding leaves |a| - 1 ~ 1e-16, which the face candidates
    // would otherwise turn into a spurious overlap.
    return collide_with_axes(cylinder_i, pose_i.position, normalized(axis(pose_i)), cylinder_j,
                             pose_j.position, normalized(axis(pose_j)), hint);
}

// The same without memory between calls.
CYLPACK_HD ContactGeometry collide(const Cylinder& cylinder_i, const Pose& pose_i,
                                   const Cylinder& cylinder_j, const Pose& pose_j) {
    SeparationHint hint;
    return collide(cylinder_i, pose_i, cylinder_j, pose_j, hint);
}

}  // namespace cylpack
