// The contact the force law acts on: the depth D, normal and point of the minimum translation
// between the smoothed cylinders of geometry/smoothed_cylinder.hpp, whose domes and barrels are
// sized by D itself, so that the normal force and its torques are the gradient of one potential
// U(D) (docs/contact_point.md).
//
// For fixed smoothing angles the smoothed body contains the cylinder and equals it outside its
// flat cones, so its directional overlap f_s >= f, with equality wherever neither support point
// lies on a dome or barrel. Where the exact minimiser of f (collide) lies outside those cones it
// is therefore the minimiser of f_s as well: depth and normal are collide's, the point the midpoint
// of the two rim support points. Otherwise f_s is minimised from there.
//
// The depth is the fixed point D = min_n f_s(n; eps(D)). A dome or barrel grows by at most
// kappa / 4 per unit of D, so D - min f_s(eps(D)) increases with D at a rate of at least 1/2
// (kappa <= 1): the fixed point is unique and, by the implicit function theorem, as smooth in the
// poses as min f_s. Its gradient is that of min f_s at fixed angles (Danskin: the unit force along
// n at the two support points, which lie on one line along n) times
// force_factor = 1 / (1 - d min f_s / d D) >= 1.
#pragma once

#include <cmath>

#include "contact/cylinder_cylinder.hpp"
#include "contact/cylinder_plane.hpp"
#include "contact/warm_start.hpp"
#include "geometry/smoothed_cylinder.hpp"

namespace cylpack {

namespace smoothed_detail {

// f_s(n) and its gradient: the gap between the two support points less d (m), for unit n.
struct SmoothedOverlap {
    double value = 0.0;
    Vec3 gradient;
    SmoothedSupport support_i, support_j;  // j's in direction -n
};

CYLPACK_HD SmoothedOverlap smoothed_overlap(const Cylinder& ci, Vec3 ai, const Cylinder& cj,
                                            Vec3 aj, Vec3 offset, Vec3 n, const FlatSmoothing& si,
                                            const FlatSmoothing& sj) {
    SmoothedOverlap out;
    out.support_i = smoothed_support(ci, ai, n, si);
    out.support_j = smoothed_support(cj, aj, -n, sj);
    out.value = out.support_i.extent + out.support_j.extent - dot(n, offset);
    out.gradient = out.support_i.point - out.support_j.point - offset;
    return out;
}

CYLPACK_HD bool in_flat_cone(const SmoothedSupport& sp) {
    return sp.zone != SupportZone::rim;
}

// One Newton step on the unit sphere for min f_s: the tangent Hessian is the sum of the two
// support curvatures less f_s, positive definite where either body is on a dome or barrel.
// Returns the step in the tangent basis (e1, e2) of n; `slope` is the gradient along it (< 0).
CYLPACK_HD void newton_direction(const Cylinder& ci, Vec3 ai, const Cylinder& cj, Vec3 aj,
                                 const FlatSmoothing& si, const FlatSmoothing& sj, Vec3 n,
                                 const SmoothedOverlap& at, double size, Vec3& e1, Vec3& e2,
                                 double& step1, double& step2) {
    orthonormal_basis(n, e1, e2);
    const Vec3 minus_n = -n;
    const double h11 = support_curvature(ci, ai, n, at.support_i, si, e1, e1) +
                       support_curvature(cj, aj, minus_n, at.support_j, sj, e1, e1) - at.value;
    const double h22 = support_curvature(ci, ai, n, at.support_i, si, e2, e2) +
                       support_curvature(cj, aj, minus_n, at.support_j, sj, e2, e2) - at.value;
    const double h12 = support_curvature(ci, ai, n, at.support_i, si, e1, e2) +
                       support_curvature(cj, aj, minus_n, at.support_j, sj, e1, e2);
    const double g1 = dot(at.gradient, e1), g2 = dot(at.gradient, e2);
    const double determinant = h11 * h22 - h12 * h12;
    if (h11 > 0.0 && h22 > 0.0 && determinant > 1e-12 * h11 * h22) {
        step1 = -(h22 * g1 - h12 * g2) / determinant;
        step2 = -(h11 * g2 - h12 * g1) / determinant;
    } else {  // a gradient step scaled by the largest curvature
        const double scale = std::fmax(std::fmax(std::fabs(h11), std::fabs(h22)), size);
        step1 = -g1 / scale;
        step2 = -g2 / scale;
    }
}

// Moves n by the Newton step, halving it while f_s does not decrease (at most 50 times: near the
// edge of a flat cone a Newton step of a nearly singular Hessian can overshoot by many orders of
// magnitude). Returns false where no step helps or its predicted decrease is below the rounding of
// f_s (such a step is taken): n is then the minimiser to rounding.
CYLPACK_HD bool newton_update(const Cylinder& ci, Vec3 ai, const Cylinder& cj, Vec3 aj, Vec3 offset,
                              const FlatSmoothing& si, const FlatSmoothing& sj, double size,
                              Vec3& n, SmoothedOverlap& at) {
    Vec3 e1, e2;
    double step1, step2;
    newton_direction(ci, ai, cj, aj, si, sj, n, at, size, e1, e2, step1, step2);
    const double slope = dot(at.gradient, e1) * step1 + dot(at.gradient, e2) * step2;
    if (!(slope < 0.0)) return false;
    const double rounding = 1e-16 * size;
    for (int halving = 0; halving < 50; ++halving) {
        const Vec3 trial = normalized(n + step1 * e1 + step2 * e2);
        const SmoothedOverlap next = smoothed_overlap(ci, ai, cj, aj, offset, trial, si, sj);
        if (-slope <= rounding) {  // at the rounding floor: take it, report no progress
            n = trial;
            at = next;
            return false;
        }
        if (next.value <= at.value + 1e-4 * slope) {
            n = trial;
            at = next;
            return true;
        }
        step1 *= 0.5;
        step2 *= 0.5;
    }
    return false;
}

// Result of minimising f_s for fixed angles (tests and references use it too).
struct SmoothedMinimum {
    double depth = 0.0;
    Vec3 normal;
    Vec3 deepest_i, deepest_j;  // support points about the centres, of i along n and of j along -n
    SupportZone zone_i = SupportZone::rim, zone_j = SupportZone::rim;
};

CYLPACK_HD SmoothedMinimum minimise_smoothed_overlap(const Cylinder& ci, Vec3 ai,
                                                     const Cylinder& cj, Vec3 aj, Vec3 offset,
                                                     Vec3 start, const FlatSmoothing& si,
                                                     const FlatSmoothing& sj) {
    const double size = ci.radius + cj.radius + ci.length + cj.length;
    Vec3 n = start;
    SmoothedOverlap at = smoothed_overlap(ci, ai, cj, aj, offset, n, si, sj);
    for (int iteration = 0; iteration < 40; ++iteration) {
        if (norm(reject(at.gradient, n)) <= 1e-13 * size) break;
        if (!newton_update(ci, ai, cj, aj, offset, si, sj, size, n, at)) break;
    }
    return {at.value,         n, at.support_i.point, at.support_j.point, at.support_i.zone,
            at.support_j.zone};
}

// The smoothing angles grow with the contact's depth D: a face's dome meets its rim at the tilt
// kappa D / (2R), a band's barrel meets the faces at kappa D / L (kappa = 1: the tilt at which the
// far rim or end of a face or band pressed in by D lifts off). A floor of 1e-9 rad keeps the domes
// finite at first touch; a ceiling of 0.5 rad keeps domes and barrels apart.
inline constexpr double smoothing_floor = 1e-9;
inline constexpr double smoothing_ceiling = 0.5;

struct DepthSmoothing {
    FlatSmoothing smoothing;
    double face_rate = 0.0, band_rate = 0.0;  // d eps / d D, rad/m
};

CYLPACK_HD double smoothing_angle_of(double slope, double depth, double& rate) {
    const double raw = slope * depth;
    const double angle = std::sqrt(smoothing_floor * smoothing_floor + raw * raw);
    if (angle >= smoothing_ceiling) {
        rate = 0.0;
        return smoothing_ceiling;
    }
    rate = slope * raw / angle;
    return angle;
}

CYLPACK_HD DepthSmoothing depth_smoothing(const Cylinder& c, double depth, double kappa) {
    DepthSmoothing out;
    out.smoothing.face =
        smoothing_angle(smoothing_angle_of(kappa / (2.0 * c.radius), depth, out.face_rate));
    out.smoothing.band =
        smoothing_angle(smoothing_angle_of(kappa / c.length, depth, out.band_rate));
    return out;
}

// d extent / d D through the angles, at a fixed direction.
CYLPACK_HD double extent_depth_derivative(const Cylinder& c, const SmoothedSupport& sp,
                                          const DepthSmoothing& d) {
    const double per_angle = extent_angle_derivative(c, sp, d.smoothing);
    return sp.zone == SupportZone::dome     ? per_angle * d.face_rate
           : sp.zone == SupportZone::barrel ? per_angle * d.band_rate
                                            : 0.0;
}

// Newton in n and in D together, from n and depth (di, dj the angles of depth, `at` f_s at n with
// them); the angles follow D, and factor is 1 / (1 - d f_s / d D) at the end. Returns whether the
// step and the change of D fell below their tolerances within the iteration limit.
CYLPACK_HD bool solve_fixed_point(const Cylinder& ci, Vec3 ai, const Cylinder& cj, Vec3 aj,
                                  Vec3 offset, double kappa, double size, Vec3& n, double& depth,
                                  DepthSmoothing& di, DepthSmoothing& dj, SmoothedOverlap& at,
                                  double& factor) {
    for (int iteration = 0; iteration < 60; ++iteration) {
        const bool aligned = norm(reject(at.gradient, n)) <= 1e-13 * size;
        const bool moved = !aligned && newton_update(ci, ai, cj, aj, offset, di.smoothing,
                                                     dj.smoothing, size, n, at);
        const double slope = extent_depth_derivative(ci, at.support_i, di) +
                             extent_depth_derivative(cj, at.support_j, dj);
        factor = 1.0 / (1.0 - slope);
        const double change = (at.value - depth) * factor;
        depth += change;
        if (!moved && std::fabs(change) <= 1e-15 * size) return true;
        di = depth_smoothing(ci, depth, kappa);
        dj = depth_smoothing(cj, depth, kappa);
        at = smoothed_overlap(ci, ai, cj, aj, offset, n, di.smoothing, dj.smoothing);
    }
    return false;
}

}  // namespace smoothed_detail

// The contact between cylinders i and j (centres, unit axes; hint as in collide_with_axes) for the
// force law: depth, normal, point and force factor of the smoothed bodies; the scenario label is
// collide's. kappa: material.flat_smoothing, in (0, 1].
// warm (optional; set for touching pairs): what warm_smoothed_contact (below) needs of this full
// search at the pair's next step.
CYLPACK_HD ContactGeometry smoothed_collide_with_axes(const Cylinder& ci, Vec3 xi, Vec3 ai,
                                                      const Cylinder& cj, Vec3 xj, Vec3 aj,
                                                      SeparationHint& hint, double kappa,
                                                      WarmStart* warm = nullptr) {
    using namespace smoothed_detail;
    const Vec3 offset = xj - xi;
    const double reach = bounding_radius(ci) + bounding_radius(cj);
    if (norm_squared(offset) > reach * reach) return {};
    // The bodies grow by at most kappa D / 2 together and D <= delta / (1 - kappa / 2), so only
    // minima of f within kappa / (2 - kappa) of collide's depth can hold a lower f_s.
    NearMinima near;
    near.fraction = kappa / (2.0 - kappa);
    ContactGeometry result = collide_with_axes(ci, xi, ai, cj, xj, aj, hint, false, &near);
    if (!result.touching) return result;
    double depth = result.overlap;
    DepthSmoothing di = depth_smoothing(ci, depth, kappa), dj = depth_smoothing(cj, depth, kappa);
    Vec3 n = result.normal;
    SmoothedOverlap at = smoothed_overlap(ci, ai, cj, aj, offset, n, di.smoothing, dj.smoothing);
    const double size = ci.radius + cj.radius + ci.length + cj.length;
    // Other basins: the clusters of near-minimal f other than collide's own.
    Vec3 starts[NearMinima::capacity];
    int start_count = 0;
    for (int k = 0; k < near.count; ++k)
        if (near.value[k] <= near.level(depth) &&
            dot(near.normal[k], n) < NearMinima::cluster_cosine)
            starts[start_count++] = near.normal[k];
    if (warm)
        *warm = {start_count == 0 ? near.level(depth) : -HUGE_VAL, SupportZone::rim,
                 SupportZone::rim};
    if (start_count == 0 && !in_flat_cone(at.support_i) && !in_flat_cone(at.support_j)) {
        // Rim on rim and alone: the exact depth is the fixed point, the force the Hertz force.
        result.point = xi + 0.5 * (at.support_i.point + offset + at.support_j.point);
        return result;
    }
    // Newton in n and in D together; the angles follow D. Then the other basins at the final
    // angles: where one is lower, the same from there (once), so that where two minima trade
    // places the depth is the lower of the two and stays continuous.
    double factor = 1.0;
    for (int pass = 0; pass < 2; ++pass) {
        solve_fixed_point(ci, ai, cj, aj, offset, kappa, size, n, depth, di, dj, at, factor);
        bool switched = false;
        for (int k = 0; k < start_count && pass == 0; ++k) {
            const SmoothedMinimum other = minimise_smoothed_overlap(
                ci, ai, cj, aj, offset, starts[k], di.smoothing, dj.smoothing);
            if (other.depth < at.value - 1e-15 * size) {
                n = other.normal;
                at = smoothed_overlap(ci, ai, cj, aj, offset, n, di.smoothing, dj.smoothing);
                switched = true;
            }
        }
        if (!switched) break;
    }
    if (!(at.value > 0.0)) return {};
    result.overlap = at.value;
    result.normal = n;
    result.point = xi + 0.5 * (at.support_i.point + offset + at.support_j.point);
    result.force_factor = factor;
    if (warm) {
        warm->zone_i = at.support_i.zone;
        warm->zone_j = at.support_j.zone;
    }
    return result;
}

// The same contact for a pair that touched at the last step, solved from that step's contact
// (`last`, and `warm` as it left) instead of by collide's global search. motion: an upper bound on
// how much any support extent or n.d of the pair changed since that step (the sum over the two
// bodies of |displacement| + bounding radius * |change of the unit axis|). warm.level less motion
// is then a lower bound, at the present poses, on f at every direction outside the basin of the
// last full search, and the smoothed overlap is at least f: where the minimum refined from the
// last normal lies below it, no other basin can hold a lower one, and the full search would refine
// the same basin. A change of the support zones (where two minima of the smoothed overlap can
// trade places inside one basin of f) is left to the full search too. Returns false, leaving
// `result` unspecified and `warm` as it was, where it does not accept: Newton did not converge, the
// pair no longer touches, the depth reached the bound, or the zones changed; the caller then runs
// smoothed_collide_with_axes. The scenario label is carried from `last`.
CYLPACK_HD bool warm_smoothed_contact(const Cylinder& ci, Vec3 xi, Vec3 ai, const Cylinder& cj,
                                      Vec3 xj, Vec3 aj, const ContactGeometry& last,
                                      WarmStart& warm, double motion, double kappa,
                                      ContactGeometry& result) {
    using namespace smoothed_detail;
    const double level = warm.level - motion;
    if (!(level > last.overlap)) return false;
    const Vec3 offset = xj - xi;
    const double reach = bounding_radius(ci) + bounding_radius(cj);
    if (norm_squared(offset) > reach * reach) return false;
    const double size = ci.radius + cj.radius + ci.length + cj.length;
    Vec3 n = last.normal;
    double depth = last.overlap, factor = 1.0;
    DepthSmoothing di = depth_smoothing(ci, depth, kappa), dj = depth_smoothing(cj, depth, kappa);
    SmoothedOverlap at = smoothed_overlap(ci, ai, cj, aj, offset, n, di.smoothing, dj.smoothing);
    if (!solve_fixed_point(ci, ai, cj, aj, offset, kappa, size, n, depth, di, dj, at, factor))
        return false;
    if (!(at.value > 0.0) || !(at.value < level - 1e-12 * size)) return false;
    if (at.support_i.zone != warm.zone_i || at.support_j.zone != warm.zone_j) return false;
    warm.level = level;
    result.touching = true;
    result.overlap = at.value;
    result.normal = n;
    result.point = xi + 0.5 * (at.support_i.point + offset + at.support_j.point);
    result.scenario = last.scenario;
    result.force_factor = factor;
    return true;
}

CYLPACK_HD ContactGeometry smoothed_collide(const Cylinder& ci, const Pose& pose_i,
                                            const Cylinder& cj, const Pose& pose_j, double kappa) {
    SeparationHint hint;
    return smoothed_collide_with_axes(ci, pose_i.position, normalized(axis(pose_i)), cj,
                                      pose_j.position, normalized(axis(pose_j)), hint, kappa);
}

// Contact of a cylinder with the half-space behind a plane (normal into the wall): the fixed point
// D = h_s(n; eps(D)) - height of the smoothed body's deepest point; the point lies midway between
// it and the plane. Labels: face-plane on a dome, band-plane on the barrel, else edge-plane.
CYLPACK_HD ContactGeometry smoothed_collide(const Cylinder& c, const Pose& pose, const Plane& plane,
                                            double kappa) {
    using namespace smoothed_detail;
    ContactGeometry result;
    const Vec3 into_wall = -normalized(plane.normal);
    const Vec3 a = normalized(axis(pose));
    const double height = dot(pose.position - plane.point, -into_wall);
    const double exact_depth = support_extent(c, a, into_wall) - height;
    if (!(exact_depth > 0.0)) return result;
    double depth = exact_depth, factor = 1.0;
    SmoothedSupport sp;
    for (int iteration = 0; iteration < 30; ++iteration) {
        const DepthSmoothing d = depth_smoothing(c, depth, kappa);
        sp = smoothed_support(c, a, into_wall, d.smoothing);
        if (sp.zone == SupportZone::rim && iteration == 0) break;
        factor = 1.0 / (1.0 - extent_depth_derivative(c, sp, d));
        const double change = (sp.extent - height - depth) * factor;
        depth += change;
        if (std::fabs(change) <= 1e-15 * (c.radius + c.length)) break;
    }
    depth = sp.extent - height;
    result.touching = true;
    result.overlap = depth;
    result.normal = into_wall;
    result.point = pose.position + sp.point - (0.5 * depth) * into_wall;
    result.force_factor = factor;
    result.scenario = sp.zone == SupportZone::dome     ? Scenario::face_plane
                      : sp.zone == SupportZone::barrel ? Scenario::band_plane
                                                       : Scenario::edge_plane;
    return result;
}

}  // namespace cylpack
