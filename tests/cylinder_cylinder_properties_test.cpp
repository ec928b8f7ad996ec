// Cylinder-cylinder narrow phase on random pairs: never above a dense sampling of f, symmetric
// under swapping the bodies, invariant under rigid motion, Lipschitz in the pose, finite for
// degenerate axes, continuous into a parallel stack.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder.hpp"
#include "support/cylinder_pair_checks.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

using testing::directional;
using testing::expect_finite;
using testing::expect_vec_near;
using testing::make_pose;
using testing::random_pair;
using testing::random_rotation;
using testing::random_unit;
using testing::RandomPair;
using testing::sampled_minimum;

TEST(CylinderCylinderProperties, NeverExceedsAnySampledDirectionAndNeverMissesSeparation) {
    std::mt19937_64 rng(20240611);
    int touching = 0;
    const int pairs = 400;
    for (int k = 0; k < pairs; ++k) {
        const RandomPair p = random_pair(rng);
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        expect_finite(g);
        const double bound = sampled_minimum(p.ci, p.pi_, p.cj, p.pj, 20000);
        if (g.touching) {
            ++touching;
            EXPECT_GT(g.overlap, 0.0);
            EXPECT_NEAR(norm(g.normal), 1.0, 1e-12);
            // The overlap is f at the returned normal ...
            EXPECT_NEAR(directional(p.ci, p.pi_, p.cj, p.pj, g.normal), g.overlap, 1e-12) << k;
            // ... it is no worse than the dense sampling, and no sampled direction separates.
            EXPECT_LE(g.overlap, bound + 1e-12) << k;
            EXPECT_GE(bound, -1e-12) << k;
        }
    }
    EXPECT_GT(touching, pairs / 5);
}

TEST(CylinderCylinderProperties, SwappingBodiesFlipsTheNormalOnly) {
    std::mt19937_64 rng(7);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.cj, p.pj, p.ci, p.pi_);
        ASSERT_EQ(g.touching, h.touching) << k;
        if (!g.touching) continue;
        EXPECT_NEAR(g.overlap, h.overlap, 1e-12) << k;
        if (g.overlap > p.unique_normal_depth()) continue;
        EXPECT_EQ(g.scenario, h.scenario) << k;
        expect_vec_near(g.normal, -h.normal, 1e-6, "normal");
        expect_vec_near(g.point, h.point, 1e-6, "point");
    }
}

TEST(CylinderCylinderProperties, RigidMotionOfThePairMovesTheResult) {
    std::mt19937_64 rng(11);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const Quat q = random_rotation(rng);
        const Vec3 shift = 3.0 * random_unit(rng);
        const auto move = [&](const Pose& pose) {
            return Pose{rotate(q, pose.position) + shift, q * pose.orientation};
        };
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.ci, move(p.pi_), p.cj, move(p.pj));
        ASSERT_EQ(g.touching, h.touching) << k;
        if (!g.touching) continue;
        EXPECT_NEAR(g.overlap, h.overlap, 1e-11) << k;
        if (g.overlap > p.unique_normal_depth()) continue;
        EXPECT_EQ(g.scenario, h.scenario) << k;
        expect_vec_near(rotate(q, g.normal), h.normal, 1e-6, "normal");
        expect_vec_near(rotate(q, g.point) + shift, h.point, 1e-6, "point");
    }
}

TEST(CylinderCylinderProperties, OverlapIsLipschitzInThePose) {
    // Moving j by dx and turning it by dtheta about its centre moves each of its points by at most
    // |dx| + |dtheta| b_j, so the depth changes by no more than that.
    std::mt19937_64 rng(13);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const double step = 1e-7;
        const Vec3 dx = step * random_unit(rng);
        const Quat turn = quat_from_axis_angle(random_unit(rng), step);
        const Pose moved{p.pj.position + dx, turn * p.pj.orientation};
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.ci, p.pi_, p.cj, moved);
        const double change = std::fabs(g.overlap - h.overlap);
        EXPECT_LE(change, step + step * bounding_radius(p.cj) + 1e-12) << k;
    }
}

TEST(CylinderCylinderProperties, DegenerateAxesGiveFiniteResults) {
    // Exactly parallel, antiparallel, coaxial and perpendicular axes at every aspect ratio, and
    // near-parallel axes down to 1e-15 rad, over a sweep of offsets.
    for (double ratio_i : {0.1, 0.5, 1.0, 3.0, 6.0}) {
        for (double ratio_j : {0.1, 1.0, 6.0}) {
            const Cylinder ci = equal_volume_cylinder(1.0, ratio_i),
                           cj = equal_volume_cylinder(1.0, ratio_j);
            const double reach = bounding_radius(ci) + bounding_radius(cj);
            for (double tilt :
                 {0.0, 1e-15, 1e-12, 1e-9, 1e-6, pi / 2, pi / 2 - 1e-12, pi, pi - 1e-13}) {
                const Vec3 a_j{std::sin(tilt), 0, std::cos(tilt)};
                for (int s = 0; s <= 20; ++s) {
                    for (const Vec3 dir :
                         {Vec3{0, 0, 1}, Vec3{1, 0, 0}, normalized(Vec3{1, 1, 1}), Vec3{0, 1, 0}}) {
                        const Vec3 offset = (reach * s / 20.0) * dir;
                        const auto g = collide(ci, make_pose({0, 0, 0}, {0, 0, 1}), cj,
                                               make_pose(offset, a_j));
                        expect_finite(g);
                        if (g.touching) {
                            EXPECT_GT(g.overlap, 0.0);
                            EXPECT_NEAR(norm(g.normal), 1.0, 1e-12);
                            EXPECT_NEAR(directional(ci, make_pose({0, 0, 0}, {0, 0, 1}), cj,
                                                    make_pose(offset, a_j), g.normal),
                                        g.overlap, 1e-12);
                        }
                    }
                }
            }
        }
    }
}

TEST(CylinderCylinderProperties, NearParallelStackIsContinuous) {
    // Disks R 1, L 0.2; j at (0.2, 0, 0.19) tilted by theta about y, a_j = (sin, 0, cos).
    // Face of i: L_i/2 + (L_j/2) cos + R_j sin - 0.19; face of j: L_j/2 + (L_i/2) cos + R_i sin
    // - a_j.d = 0.1 - 0.09 cos + 0.8 sin, the lower one for theta > 0 (the lateral offset tips
    // it): depth and normal a_j go smoothly to the parallel stack (0.01 along z) as theta -> 0.
    const Cylinder disk{1.0, 0.2};
    for (double tilt : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3}) {
        const Vec3 a_j{std::sin(tilt), 0, std::cos(tilt)};
        const auto g =
            collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk, make_pose({0.2, 0, 0.19}, a_j));
        ASSERT_TRUE(g.touching) << tilt;
        const double face_i = 0.1 + 0.1 * std::cos(tilt) + std::sin(tilt) - 0.19;
        const double face_j = 0.1 - 0.09 * std::cos(tilt) + 0.8 * std::sin(tilt);
        EXPECT_NEAR(g.overlap, std::fmin(face_i, face_j), 1e-12) << tilt;
        expect_vec_near(g.normal, a_j, 1e-12, "normal");
    }
}

}  // namespace
}  // namespace cylpack
