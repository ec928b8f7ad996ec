// Certificates before and between the searches: a point in both bodies proves that they overlap
// (so that no f < 0 remains to be found, and the rim search may rule out rim pairs), and the gap
// between alternating projections is a candidate direction that often proves separation.
#pragma once

#include <cmath>

#include "contact/cylinder_cylinder/body_points.hpp"
#include "contact/cylinder_cylinder/directional_overlap.hpp"

namespace cylpack::detail {

// A few alternating projections between the bodies (von Neumann; Cheney and Goldstein 1959: for
// two closed convex sets the iterates converge to a nearest pair, or into the intersection). It
// decides nothing by itself; it only looks for certificates: a point of i that lies in j proves
// overlap (returns true), and the direction q - p between the iterates is a candidate axis,
// tried with consider(), whose f < 0 proves separation (best.separated).
CYLPACK_HD bool overlap_witness_or_separation(const PairFrame& pair, BestDirection& best,
                                              int iterations) {
    const Cylinder& ci = pair.cylinder_i;
    const Cylinder& cj = pair.cylinder_j;
    Vec3 q = pair.offset;                   // centre of j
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
        pair.offset +
            inward * (nearest_point(cj, pair.offset, pair.axis_j, deepest_i) - pair.offset)};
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
