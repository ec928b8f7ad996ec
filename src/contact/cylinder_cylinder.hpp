// Exact narrow phase between two flat-ended cylinders: penetration depth as the global minimum of
// the directional overlap over the unit sphere. The notation is in
// cylinder_cylinder/directional_overlap.hpp, the outline of the algorithm, stratum by stratum, in
// cylinder_cylinder/README.md; collide_with_axes below calls the strata in order.
//
// The minimiser of f(n) = h_i(n) + h_j(n) - n.d lies on one of the normal-cone strata of the two
// bodies, and each is searched where it can hold it:
//  (a) face of i, n = +-a_i, and face of j, n = +-a_j (closed form, closed_form_candidates.hpp);
//  (b) band-band crossing, n = +-a_i x a_j / |a_i x a_j|, plus n along the part of d across each
//      axis (exact for parallel axes) (closed form, closed_form_candidates.hpp);
//  (c) band of i against an edge of j: f on the great circle n . a_i = 0, whose minimum is R_i less
//      the distance from the axis of i to the projection of j (closed form, solve_band_circle);
//      only where that axis meets the projection, the older sampled search; (d) i and j swapped
//      (band_circle.hpp);
//  (e) edge against edge, the smooth region: every critical point of f there is a critical point
//      of the distance between the two rim circles, the zeros of a closed-form slope in one rim
//      angle, bracketed with Lipschitz and monotonicity proofs and refined by safeguarded Newton
//      (rim_rim.hpp).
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

#include <cmath>

#include "contact/contact_geometry.hpp"
#include "contact/cylinder_cylinder/band_circle.hpp"
#include "contact/cylinder_cylinder/closed_form_candidates.hpp"
#include "contact/cylinder_cylinder/contact_point.hpp"
#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "contact/cylinder_cylinder/overlap_witness.hpp"
#include "contact/cylinder_cylinder/rim_rim.hpp"
#include "contact/cylinder_cylinder/scenario.hpp"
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

// Whether the pair's cached direction (nonzero hint) still proves separation, f below
// -hint_margin_fraction * size along it; a hint that does not is cleared.
CYLPACK_HD bool hint_proves_separation(const PairFrame& pair, double size, SeparationHint& hint) {
    if (hint.x != 0.0f || hint.y != 0.0f || hint.z != 0.0f) {
        const Vec3 n = normalized(Vec3{hint.x, hint.y, hint.z});
        const double value = support_extent(pair.cylinder_i, pair.axis_i, n) +
                             support_extent(pair.cylinder_j, pair.axis_j, n) -
                             std::fabs(dot(n, pair.offset));
        if (value < -hint_margin_fraction * size) return true;
        hint = {};
    }
    return false;
}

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
                                             Vec3 centre_j, Vec3 unit_axis_j, SeparationHint& hint,
                                             bool with_point = true,
                                             NearMinima* near_minima = nullptr) {
    using namespace detail;
    // Bounding spheres apart: no contact, and the hint is left as it was.
    const Vec3 offset = centre_j - centre_i;
    const double reach = bounding_radius(cylinder_i) + bounding_radius(cylinder_j);
    if (norm_squared(offset) > reach * reach) return {};

    const double size =
        cylinder_i.radius + cylinder_j.radius + cylinder_i.length + cylinder_j.length;
    const PairFrame pair{cylinder_i, cylinder_j, unit_axis_i, unit_axis_j, offset, 1e-14 * size};
    // The direction that proved this pair separated at its last call, if it still does.
    if (hint_proves_separation(pair, size, hint)) return {};
    BestDirection best;
    best.near_minima = near_minima;

    // (a) The face normals: the cheapest candidates, and the rejection of most separated pairs.
    consider_face_normals(pair, best);
    if (best.separated) return separated(best, hint);
    // (b) The band-band crossing and the offset across each axis.
    consider_band_crossings(pair, best);
    if (best.separated) return separated(best, hint);
    // One alternating projection before any iterative search: a point in both bodies (overlap
    // proven), or a direction along the gap, often separating.
    bool overlap_proven = overlap_witness_or_separation(pair, best, 1);
    if (best.separated) return separated(best, hint);
    // (c) The band circle of i, j giving its edge; (d) that of j, i giving its edge.
    minimise_band_circle(pair, pair.axis_i, cylinder_i, pair.axis_j, cylinder_j, best);
    if (best.separated) return separated(best, hint);
    minimise_band_circle(pair, pair.axis_j, cylinder_j, pair.axis_i, cylinder_i, best);
    if (best.separated) return separated(best, hint);
    // A point in both bodies near the best normal so far: with the overlap proven, no f < 0
    // remains to be found, and the rim search may rule out rim pairs.
    if (!overlap_proven) overlap_proven = overlap_witness(pair, best.normal);
    // (e) Each rim of i against each rim of j, where they can still hold the minimiser.
    search_rim_pairs(pair, overlap_proven, best);
    if (best.separated) return separated(best, hint);
    if (!(best.value > 0.0)) return {};

    // Touching: depth and normal of the lowest f, the features of each body that n meets, the
    // reported (overlap-relative) label, and the contact point the exact class picks.
    ContactGeometry result;
    result.touching = true;
    result.overlap = best.value;
    result.normal = best.normal;
    const Feature feature_i = feature_of(best.normal, pair.axis_i);
    const Feature feature_j = feature_of(best.normal, pair.axis_j);
    const Scenario exact = exact_scenario(pair, feature_i, feature_j);
    result.scenario = reported_scenario(pair, best.normal, feature_i, feature_j, best.value);
    if (!with_point) return result;
    result.point = contact_point(pair, centre_i, centre_j, exact, feature_i, feature_j, best.normal,
                                 best.value, reach);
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
