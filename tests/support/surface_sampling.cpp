// Cylinder-cylinder overlap by subdividing surface patches (see surface_sampling.hpp).
#include "support/surface_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

namespace cylpack::reference {
namespace {

constexpr double pi = std::numbers::pi;
constexpr int initial_angles = 16;  // patches around the band and around each face at the start
constexpr double max_elongation = 32.0;  // of a patch: its longer extent over its shorter

// A patch of one surface: the band (side 0; u the angle, v the height along the axis) or a face
// (side +1 or -1 at height side L/2; u the angle, v the distance from the axis).
struct Patch {
    int side = 0;
    double u0 = 0.0, u1 = 0.0, v0 = 0.0, v1 = 0.0;
};

// Own orthonormal pair perpendicular to unit a.
void perpendicular_pair(Vec3 a, Vec3& p, Vec3& q) {
    const Vec3 helper = std::fabs(a.x) < 0.6 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
    p = normalized(cross(a, helper));
    q = cross(a, p);
}

enum class Outcome { cleared, inside, unsettled };

// The patch's centre and, against the other cylinder b, whether it is inside, cleared or neither;
// `reach` receives the greatest distance from the centre to a point of the patch, `split_u`
// which coordinate to halve: the one that weighs most in the bound closest to clearing it.
Outcome evaluate(const SampledCylinder& a, Vec3 p, Vec3 q, const Patch& patch,
                 const SampledCylinder& b, double& reach, bool& split_u) {
    const double angle = 0.5 * (patch.u0 + patch.u1);
    const Vec3 radial = std::cos(angle) * p + std::sin(angle) * q;
    const double cos_ab = std::fabs(dot(a.axis, b.axis));
    const double sin_ab = norm(cross(a.axis, b.axis));
    Vec3 centre;
    // Each coordinate's share of the patch's extent: in all, along b's axis, across it.
    double reach_u, reach_v, along_u, along_v, across_u, across_v;
    if (patch.side == 0) {
        const double height = 0.5 * (patch.v0 + patch.v1);
        centre = a.centre + height * a.axis + a.radius * radial;
        // A chord of the band's circle is no longer than its arc; the arc lies in the plane
        // across a's axis, whose component along b's axis is at most sin_ab of it.
        reach_u = a.radius * 0.5 * (patch.u1 - patch.u0);
        reach_v = 0.5 * (patch.v1 - patch.v0);
        along_u = sin_ab * reach_u;
        along_v = cos_ab * reach_v;
        across_u = reach_u;
        across_v = sin_ab * reach_v;
    } else {
        const double r = 0.5 * (patch.v0 + patch.v1);
        centre = a.centre + (patch.side * 0.5 * a.length) * a.axis + r * radial;
        // Along the radius to the point's radius, then along its arc.
        reach_v = 0.5 * (patch.v1 - patch.v0);
        reach_u = patch.v1 * 0.5 * (patch.u1 - patch.u0);
        along_u = sin_ab * reach_u;
        along_v = sin_ab * reach_v;
        across_u = reach_u;
        across_v = reach_v;
    }
    reach = reach_u + reach_v;

    const Vec3 d = centre - b.centre;
    const double t = dot(d, b.axis);
    const double axial_excess = std::fabs(t) - 0.5 * b.length;
    const double radial_excess = norm(d - t * b.axis) - b.radius;
    if (axial_excess <= 0.0 && radial_excess <= 0.0) return Outcome::inside;
    const double distance = std::hypot(std::max(0.0, axial_excess), std::max(0.0, radial_excess));
    // Margins of the three proofs that the patch lies outside b.
    const double by_distance = distance - reach;
    const double by_faces = axial_excess - (along_u + along_v);
    const double by_radius = radial_excess - (across_u + across_v);
    if (by_distance > 0.0 || by_faces > 0.0 || by_radius > 0.0) return Outcome::cleared;
    // Halve the coordinate that weighs most in the proof closest to clearing the patch, among
    // those the centre is outside of (a bound along b's axis does not shrink with the extent
    // across it). But never let a patch grow longer than max_elongation times its width, so that
    // every patch shrinks and its centres cover it.
    if (reach_v > max_elongation * reach_u) {
        split_u = false;
    } else if (reach_u > max_elongation * reach_v) {
        split_u = true;
    } else if (axial_excess > 0.0 && by_faces >= by_distance &&
               (radial_excess <= 0.0 || by_faces >= by_radius)) {
        split_u = along_u >= along_v;
    } else if (radial_excess > 0.0 && by_radius >= by_distance) {
        split_u = across_u >= across_v;
    } else {
        split_u = reach_u >= reach_v;
    }
    return Outcome::unsettled;
}

// Searches the surface of a for a point inside b: inside (found), cleared (proven none) or
// unsettled (a patch below the resolution, or the budget spent).
Outcome search_surface(const SampledCylinder& a, const SampledCylinder& b, double resolution,
                       std::size_t budget, std::size_t& patches) {
    Vec3 p, q;
    perpendicular_pair(a.axis, p, q);
    // Coarse patches before fine ones (first in, first out): a point inside is found at the
    // coarsest level that holds one, where depth first could dig along the rim of the overlap.
    std::deque<Patch> queue;
    const double step = 2.0 * pi / initial_angles;
    for (int k = 0; k < initial_angles; ++k) {
        const double u0 = k * step, u1 = (k + 1) * step;
        queue.push_back({0, u0, u1, -0.5 * a.length, 0.5 * a.length});
        queue.push_back({1, u0, u1, 0.0, a.radius});
        queue.push_back({-1, u0, u1, 0.0, a.radius});
    }
    bool unsettled = false;
    while (!queue.empty()) {
        if (patches >= budget) return Outcome::unsettled;
        const Patch patch = queue.front();
        queue.pop_front();
        ++patches;
        double reach = 0.0;
        bool split_u = true;
        const Outcome outcome = evaluate(a, p, q, patch, b, reach, split_u);
        if (outcome == Outcome::inside) return Outcome::inside;
        if (outcome == Outcome::cleared) continue;
        if (reach < resolution) {
            unsettled = true;
            continue;
        }
        Patch low = patch, high = patch;
        if (split_u) {
            low.u1 = high.u0 = 0.5 * (patch.u0 + patch.u1);
        } else {
            low.v1 = high.v0 = 0.5 * (patch.v0 + patch.v1);
        }
        queue.push_back(low);
        queue.push_back(high);
    }
    return unsettled ? Outcome::unsettled : Outcome::cleared;
}

}  // namespace

SampledCylinder sampled_cylinder(Vec3 centre, Quat q, double radius, double length) {
    const double s = 1.0 / std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    const double w = q.w * s, x = q.x * s, y = q.y * s, z = q.z * s;
    const Vec3 axis{2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)};
    return {centre, normalized(axis), radius, length};
}

SampledOverlap sampled_overlap(const SampledCylinder& a, const SampledCylinder& b,
                               double resolution, std::size_t patch_budget) {
    // Both surfaces with a growing budget each, as one of them may hold the overlap near its
    // coarsest patches while the other needs many.
    SampledOverlap result;
    for (std::size_t budget = 1000;; budget *= 8) {
        budget = std::min(budget, patch_budget / 2);
        std::size_t from_a_patches = 0, from_b_patches = 0;
        const Outcome from_a = search_surface(a, b, resolution, budget, from_a_patches);
        const Outcome from_b = from_a == Outcome::inside
                                   ? Outcome::unsettled
                                   : search_surface(b, a, resolution, budget, from_b_patches);
        result.patches += from_a_patches + from_b_patches;
        if (from_a == Outcome::inside || from_b == Outcome::inside) {
            result.verdict = SampledVerdict::overlapping;
            return result;
        }
        if (from_a == Outcome::cleared && from_b == Outcome::cleared) {
            result.verdict = SampledVerdict::apart;
            return result;
        }
        // Settled below the resolution, which a larger budget does not change, or out of budget.
        if (budget >= patch_budget / 2 || (from_a_patches < budget && from_b_patches < budget)) {
            return result;
        }
    }
}

}  // namespace cylpack::reference
