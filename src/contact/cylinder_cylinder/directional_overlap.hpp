// The directional overlap of a cylinder pair and the search state that every stratum of the narrow
// phase shares: the pair's frame, the lowest value found so far, and consider(), which evaluates
// one direction and keeps it if lower. The other headers of this folder minimise f on one stratum
// each (README.md).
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

#include "contact/near_minima.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// The smaller and the larger of two finite numbers, inline: std::fmin and std::fmax are calls into
// libm here (their NaN rules keep GCC from using minsd/maxsd), and the searches call them often.
CYLPACK_HD constexpr double lesser(double a, double b) {
    return b < a ? b : a;
}
CYLPACK_HD constexpr double greater(double a, double b) {
    return a < b ? b : a;
}

// Angle (rad) under which a normal counts as along an axis (face) or across it (band), and two
// axes as parallel. It only absorbs rounding, so that exactly parallel or perpendicular
// configurations built from rotated quaternions get their intended label; a physical tilt of
// 1e-9 rad moves a 5 mm rim by 5e-12 m, far below any overlap a DEM run resolves.
inline constexpr double feature_angle_tolerance = 1e-9;

// x limited to [lo, hi].
CYLPACK_HD double clamp(double x, double lo, double hi) {
    return x < lo ? lo : x > hi ? hi : x;
}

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

}  // namespace cylpack::detail
