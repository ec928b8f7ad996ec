// The reported scenario label (contact/cylinder_cylinder/scenario.hpp, reported_scenario): a face,
// a band or parallel bands where the whole shared feature lies within the overlap, checked against
// a brute-force test of whether the feature lies inside the other body.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/cylinder_cylinder.hpp"
#include "support/cylinder_pair_checks.hpp"

namespace cylpack {
namespace {

using testing::in_cylinder;
using testing::make_pose;
using testing::place_at_depth;

// Whether every sampled point of a feature of j lies in i: the brute-force meaning of "the whole
// feature presses", against which the reported label is checked (independent of its formula).
template <class PointAt>
bool all_inside(const Cylinder& ci, const Pose& pose_i, int samples, PointAt point_at) {
    for (int k = 0; k <= samples; ++k)
        if (!in_cylinder(ci, pose_i, point_at(static_cast<double>(k) / samples))) return false;
    return true;
}

// The reported label is overlap-relative (reported_scenario): a face, a band or two parallel bands
// where the whole shared feature lies within the overlap, else the exact edge class. Each case is
// posed on both sides of that line, by a factor of 2 to 3 in the tilt, and the label is checked
// against a brute-force test of whether the feature of j lies wholly inside i.
TEST(CylinderCylinderScenario, FlatFeaturesAreLabelledRelativeToTheOverlap) {
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1});
    // Face-face: equal disks, j tilted by theta about y; its lower face spans 2R.
    {
        const Cylinder disk{0.5, 0.2};
        const double depth = 1e-3;
        for (const double ratio : {0.5, 2.0}) {
            const double theta = std::asin(ratio * depth / (2.0 * disk.radius));
            const Vec3 a_j{std::sin(theta), 0, std::cos(theta)};
            const Pose pose_j = place_at_depth(disk, pose_i, disk, a_j, {0, 0, 1}, depth);
            const auto g = collide(disk, pose_i, disk, pose_j);
            ASSERT_TRUE(g.touching);
            // Points of j's lower face across the diameter along the tilt (x), nudged inwards.
            const Vec3 centre = pose_j.position - (0.5 * disk.length) * a_j;
            const Vec3 across = normalized(cross(a_j, Vec3{0, 1, 0}));
            const bool whole = all_inside(disk, pose_i, 200, [&](double t) {
                return centre + ((2.0 * t - 1.0) * 0.999 * disk.radius) * across;
            });
            EXPECT_EQ(whole, ratio < 1.0) << ratio;
            EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::face_face : Scenario::face_edge) << ratio;
        }
    }
    // Face-band: a rod lying on a plate, tilted by eps about y; its lowest generator spans L.
    {
        const Cylinder plate{2.0, 1.0}, rod{0.1, 1.0};
        const double depth = 2e-3;
        for (const double ratio : {0.5, 2.0}) {
            const double eps = std::asin(ratio * depth / rod.length);
            const Vec3 a_j{std::cos(eps), 0, std::sin(eps)};
            const Pose pose_j = place_at_depth(plate, pose_i, rod, a_j, {0, 0, 1}, depth);
            const auto g = collide(plate, pose_i, rod, pose_j);
            ASSERT_TRUE(g.touching);
            const Vec3 down = normalized(reject(Vec3{0, 0, -1}, a_j));
            const bool whole = all_inside(plate, pose_i, 200, [&](double t) {
                return pose_j.position + ((t - 0.5) * 0.999 * rod.length) * a_j + rod.radius * down;
            });
            EXPECT_EQ(whole, ratio < 1.0) << ratio;
            EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::face_band : Scenario::face_edge) << ratio;
        }
    }
    // Band-band: a rod beside a column, its generator facing the column checked point by point.
    const Cylinder column{0.5, 2.0}, rod{0.1, 1.0};
    const double depth = 2e-3;
    const double gap = column.radius + rod.radius - depth;
    const auto facing_generator_inside = [&](Vec3 a_j) {
        const Vec3 centre{gap, 0, 0};
        return all_inside(column, pose_i, 200, [&](double t) {
            return centre + ((t - 0.5) * 0.999 * rod.length) * a_j - rod.radius * Vec3{1, 0, 0};
        });
    };
    // Tilted out of the contact plane (about y, towards the column at one end).
    for (const double ratio : {0.5, 2.0}) {
        const double eps = std::asin(ratio * depth / rod.length);
        const Vec3 a_j{-std::sin(eps), 0, std::cos(eps)};
        const Pose pose_j = place_at_depth(column, pose_i, rod, a_j, {1, 0, 0}, depth);
        const auto g = collide(column, pose_i, rod, pose_j);
        ASSERT_TRUE(g.touching);
        const Vec3 centre = pose_j.position;
        const bool whole = all_inside(column, pose_i, 200, [&](double t) {
            return centre + ((t - 0.5) * 0.999 * rod.length) * a_j -
                   rod.radius * normalized(reject(Vec3{1, 0, 0}, a_j));
        });
        EXPECT_EQ(whole, ratio < 1.0) << ratio;
        EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::band_band_parallel : Scenario::band_edge)
            << ratio;
    }
    // Turned within the contact plane (about x) by gamma: parallel while the generator stays in
    // the overlap strip, skewed beyond. Strip width of circles 0.5 and 0.1 at depth 0.002:
    // 2 sqrt(r1^2 - x^2) with x from the two circle equations (written out here).
    const double x =
        (gap * gap + column.radius * column.radius - rod.radius * rod.radius) / (2.0 * gap);
    const double strip = 2.0 * std::sqrt(column.radius * column.radius - x * x);
    for (const double ratio : {0.3, 3.0}) {
        const double gamma = std::asin(ratio * strip / rod.length);
        const Vec3 a_j{0, std::sin(gamma), std::cos(gamma)};
        const auto g = collide(column, pose_i, rod, make_pose({gap, 0, 0}, a_j));
        ASSERT_TRUE(g.touching);
        EXPECT_NEAR(g.overlap, depth, 1e-12);
        EXPECT_EQ(facing_generator_inside(a_j), ratio < 1.0) << ratio;
        EXPECT_EQ(g.scenario,
                  ratio < 1.0 ? Scenario::band_band_parallel : Scenario::band_band_skewed)
            << ratio;
    }
}

}  // namespace
}  // namespace cylpack
