// Checks shared by the cylinder_cylinder_*_test files, written out again so that they do not lean
// on the code under test: the support extent and directional overlap, membership of a posed
// cylinder, a brute-force centroid of the contact section, a dense sampling of f; random pairs of
// every aspect ratio, and a pair placed at a given depth by bisection on collide(). Header-only,
// so that it compiles with the tests' warning set.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder.hpp"

namespace cylpack::testing {

inline Pose make_pose(Vec3 position, Vec3 cylinder_axis) {
    return {position, quat_from_z_to(normalized(cylinder_axis))};
}

// Support extent written out again here, so that the checks do not lean on the code under test;
// the sine as |n x a| (unit a) keeps it exact next to a face.
inline double extent(const Cylinder& c, Vec3 a, Vec3 n) {
    a = normalized(a);
    return 0.5 * c.length * std::fabs(dot(n, a)) + c.radius * norm(cross(n, a));
}

// Directional overlap f(n) = h_i(n) + h_j(n) - n.d: an upper bound on the depth for every n.
inline double directional(const Cylinder& ci, const Pose& pi_, const Cylinder& cj, const Pose& pj,
                          Vec3 n) {
    return extent(ci, axis(pi_), n) + extent(cj, axis(pj), n) - dot(n, pj.position - pi_.position);
}

// Minimum of f over a Fibonacci grid of directions (brute force): an upper bound on the depth.
inline double sampled_minimum(const Cylinder& ci, const Pose& pi_, const Cylinder& cj,
                              const Pose& pj, int count) {
    double lowest = HUGE_VAL;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / count;
        const double r = std::sqrt(1.0 - z * z);
        const Vec3 n{r * std::cos(golden * k), r * std::sin(golden * k), z};
        lowest = std::fmin(lowest, directional(ci, pi_, cj, pj, n));
    }
    return lowest;
}

inline void expect_vec_near(Vec3 actual, Vec3 expected, double tolerance, const char* what) {
    EXPECT_NEAR(actual.x, expected.x, tolerance) << what;
    EXPECT_NEAR(actual.y, expected.y, tolerance) << what;
    EXPECT_NEAR(actual.z, expected.z, tolerance) << what;
}

// Whether q lies in the posed cylinder (written out again, independent of the narrow phase).
inline bool in_cylinder(const Cylinder& c, const Pose& pose, Vec3 q) {
    const Vec3 a = normalized(axis(pose));
    const Vec3 r = q - pose.position;
    const double along = dot(r, a);
    return std::fabs(along) <= 0.5 * c.length && norm_squared(r - along * a) <= c.radius * c.radius;
}

// Brute-force centroid of the contact section (the points of the plane through `level`
// perpendicular to n that lie in both bodies), by point membership on a grid: a coarse pass over
// the bodies' extents in the plane finds part of the section, passes over the box found so far
// widened by half its size on each side find the rest (a coarse cell can miss the thin tips of a
// sliver, and a box grown by a cell or two would keep them missed: that biased the reference by
// up to 8 % of the section), and two fine ones (cells of at most 1/500 of the box) average the
// cell centres inside both. It shares nothing with the narrow phase; its own error is about a
// cell, 0.2-0.5 % of the section's size. size: the larger side of the section's bounding box.
// False if fewer than 2,000 cells hit (a sliver thinner than a coarse cell).
inline bool brute_force_section_centroid(const Cylinder& ci, const Pose& pi_, const Cylinder& cj,
                                         const Pose& pj, Vec3 n, Vec3 level, Vec3& centroid,
                                         double& size) {
    Vec3 u, v;
    orthonormal_basis(n, u, v);
    const double reach = 0.5 * std::fmin(extent(ci, axis(pi_), u) + extent(ci, axis(pi_), v),
                                         extent(cj, axis(pj), u) + extent(cj, axis(pj), v));
    double lo_u = -reach, hi_u = reach;  // about `level`, which the caller puts in the section
    double lo_v = lo_u, hi_v = hi_u;
    double hits = 0.0;
    for (int pass = 0; pass < 5; ++pass) {
        const int cells = pass < 4 ? 400 : 500;
        const double du = (hi_u - lo_u) / cells, dv = (hi_v - lo_v) / cells;
        double min_u = HUGE_VAL, max_u = -HUGE_VAL, min_v = HUGE_VAL, max_v = -HUGE_VAL;
        Vec3 sum{};
        hits = 0.0;
        for (int a = 0; a < cells; ++a) {
            for (int b = 0; b < cells; ++b) {
                const double x = lo_u + (a + 0.5) * du, y = lo_v + (b + 0.5) * dv;
                const Vec3 q = level + x * u + y * v;
                if (!in_cylinder(ci, pi_, q) || !in_cylinder(cj, pj, q)) continue;
                sum += q;
                hits += 1.0;
                min_u = std::fmin(min_u, x);
                max_u = std::fmax(max_u, x);
                min_v = std::fmin(min_v, y);
                max_v = std::fmax(max_v, y);
            }
        }
        if (hits == 0.0) return false;
        centroid = sum / hits;
        size = std::fmax(max_u - min_u, max_v - min_v);
        const double widen = pass < 2 ? 0.5 : 0.0;
        lo_u = min_u - 1.5 * du - widen * (max_u - min_u);
        hi_u = max_u + 1.5 * du + widen * (max_u - min_u);
        lo_v = min_v - 1.5 * dv - widen * (max_v - min_v);
        hi_v = max_v + 1.5 * dv + widen * (max_v - min_v);
    }
    return hits >= 2000.0;
}

// The contact point: on the mid-depth plane, inside both bodies, and at the brute-force centroid
// of the contact section within `fraction` of its size.
inline void expect_section_centroid(const ContactGeometry& g, const Cylinder& ci, const Pose& pi_,
                                    const Cylinder& cj, const Pose& pj, double fraction) {
    const Vec3 n = g.normal;
    const double level = dot(pi_.position, n) + extent(ci, axis(pi_), n) - 0.5 * g.overlap;
    EXPECT_NEAR(dot(g.point, n), level, 1e-12 * (1.0 + std::fabs(level)));
    const Vec3 inward = g.point;  // on the plane; rounding may leave it 1e-16 outside
    EXPECT_TRUE(in_cylinder(Cylinder{ci.radius * (1 + 1e-9), ci.length * (1 + 1e-9)}, pi_, inward));
    EXPECT_TRUE(in_cylinder(Cylinder{cj.radius * (1 + 1e-9), cj.length * (1 + 1e-9)}, pj, inward));
    Vec3 reference;
    double size = 0.0;
    ASSERT_TRUE(brute_force_section_centroid(ci, pi_, cj, pj, n, g.point, reference, size));
    EXPECT_LE(norm(g.point - reference), fraction * size)
        << "point " << g.point.x << " " << g.point.y << " " << g.point.z << " reference "
        << reference.x << " " << reference.y << " " << reference.z << " size " << size;
}

inline void expect_finite(const ContactGeometry& g) {
    EXPECT_TRUE(std::isfinite(g.overlap));
    EXPECT_TRUE(std::isfinite(g.normal.x) && std::isfinite(g.normal.y) &&
                std::isfinite(g.normal.z));
    EXPECT_TRUE(std::isfinite(g.point.x) && std::isfinite(g.point.y) && std::isfinite(g.point.z));
}

inline Vec3 random_unit(std::mt19937_64& rng) {
    std::normal_distribution<double> gauss(0.0, 1.0);
    return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
}

inline Quat random_rotation(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
    return quat_from_axis_angle(random_unit(rng), angle(rng));
}

struct RandomPair {
    Cylinder ci, cj;
    Pose pi_, pj;
    // Deep overlaps can have tied minima (a coaxial pair pushed sideways: any direction across
    // the axis), where the normal is not unique; normals and points are compared below this.
    double unique_normal_depth() const {
        return 0.25 * std::fmin(std::fmin(ci.radius, cj.radius), std::fmin(ci.length, cj.length));
    }
};

// Equal-volume cylinders (d_p = 1) with L/D from 0.1 to 6; axes are random, or (one in four each)
// exactly parallel, antiparallel or perpendicular; centres within the bounding-sphere reach.
inline RandomPair random_pair(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> log_ratio(std::log(0.1), std::log(6.0)), unit(0.0, 1.0);
    RandomPair p;
    p.ci = equal_volume_cylinder(1.0, std::exp(log_ratio(rng)));
    p.cj = equal_volume_cylinder(1.0, std::exp(log_ratio(rng)));
    const Vec3 a_i = random_unit(rng);
    Vec3 a_j = random_unit(rng);
    const double kind = unit(rng);
    if (kind < 0.2)
        a_j = a_i;
    else if (kind < 0.3)
        a_j = -a_i;
    else if (kind < 0.45)
        a_j = normalized(cross(a_i, a_j));
    const double reach = bounding_radius(p.ci) + bounding_radius(p.cj);
    Vec3 offset = (reach * std::cbrt(unit(rng))) * random_unit(rng);
    if (unit(rng) < 0.1) offset = (0.9 * reach * unit(rng)) * a_i;  // coaxial
    p.pi_ = {Vec3{unit(rng), unit(rng), unit(rng)}, quat_from_z_to(a_i)};
    p.pj = {p.pi_.position + offset, quat_from_z_to(a_j)};
    return p;
}

// Places j (axis a_j) along the unit direction `towards` from i so that the depth is `depth`
// (bisection on the distance; the depth grows as j moves in).
inline Pose place_at_depth(const Cylinder& ci, const Pose& pose_i, const Cylinder& cj, Vec3 a_j,
                           Vec3 towards, double depth) {
    double in = 0.0, out = bounding_radius(ci) + bounding_radius(cj);
    for (int k = 0; k < 100; ++k) {
        const double middle = 0.5 * (in + out);
        const auto g = collide(ci, pose_i, cj, make_pose(pose_i.position + middle * towards, a_j));
        if (g.touching && g.overlap > depth) {
            in = middle;
        } else {
            out = middle;
        }
    }
    return make_pose(pose_i.position + out * towards, a_j);
}

}  // namespace cylpack::testing
