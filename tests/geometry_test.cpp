// Cylinder shape and quaternion helpers against hand-derived values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/cylinder.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

TEST(Cylinder, VolumeAndAreaOfUnitCylinder) {
    const Cylinder c{0.5, 2.0};
    EXPECT_DOUBLE_EQ(volume(c), pi * 0.25 * 2.0);
    EXPECT_DOUBLE_EQ(surface_area(c), 2.0 * pi * 0.25 + pi * 1.0 * 2.0);
    EXPECT_DOUBLE_EQ(aspect_ratio(c), 2.0);
    EXPECT_DOUBLE_EQ(bounding_radius(c), std::sqrt(0.25 + 1.0));
}

TEST(Cylinder, EqualVolumeConstructionKeepsPaperVolume) {
    const double dp = 0.01;
    for (double ar : {0.15, 0.5, 1.0, 2.0, 5.5}) {
        const Cylinder c = equal_volume_cylinder(dp, ar);
        EXPECT_NEAR(volume(c), pi * dp * dp * dp / 4.0, 1e-15) << ar;
        EXPECT_NEAR(aspect_ratio(c), ar, 1e-12) << ar;
    }
    const Cylinder unit = equal_volume_cylinder(dp, 1.0);
    EXPECT_NEAR(2.0 * unit.radius, dp, 1e-15);
    EXPECT_NEAR(unit.length, dp, 1e-15);
}

TEST(Cylinder, SphericityOfEquilateralCylinder) {
    // L = D: V = pi D^3/4, sphere of that volume has d^3 = 1.5 D^3; its area pi d^2 over
    // 1.5 pi D^2 gives (1.5)^(2/3) / 1.5 = 0.87358...
    const Cylinder c{0.5, 1.0};
    EXPECT_NEAR(sphericity(c), std::cbrt(1.5 * 1.5) / 1.5, 1e-14);
    EXPECT_NEAR(sphericity(c), 0.8735804647, 1e-9);
}

TEST(Cylinder, InertiaOfSolidCylinder) {
    const Cylinder c{0.1, 0.4};
    const double rho = 1000.0;
    const double m = rho * pi * 0.01 * 0.4;
    const Vec3 inertia = principal_inertia(c, rho);
    EXPECT_NEAR(inertia.x, m * (3 * 0.01 + 0.16) / 12.0, 1e-15);
    EXPECT_NEAR(inertia.y, inertia.x, 0.0);
    EXPECT_NEAR(inertia.z, 0.5 * m * 0.01, 1e-15);
}

TEST(Quaternion, QuarterTurnAboutXTakesZToMinusY) {
    const Quat q = quat_from_axis_angle({1, 0, 0}, pi / 2);
    const Vec3 z = rotate(q, {0, 0, 1});
    EXPECT_NEAR(z.x, 0.0, 1e-15);
    EXPECT_NEAR(z.y, -1.0, 1e-15);
    EXPECT_NEAR(z.z, 0.0, 1e-15);
    const Vec3 axis_direct = body_z(q);
    EXPECT_NEAR(axis_direct.y, -1.0, 1e-15);
    const Vec3 back = rotate_inverse(q, z);
    EXPECT_NEAR(back.z, 1.0, 1e-15);
}

TEST(Quaternion, FromZToReachesEveryAxis) {
    const Vec3 targets[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0.6, 0.0, -0.8}, {0.48, 0.6, 0.64}};
    for (const Vec3& t : targets) {
        const Quat q = quat_from_z_to(t);
        EXPECT_NEAR(norm(q), 1.0, 1e-14);
        const Vec3 a = body_z(q);
        EXPECT_NEAR(norm(a - t), 0.0, 1e-14) << t.x << " " << t.y << " " << t.z;
    }
}

TEST(Quaternion, CompositionMatchesSuccessiveRotations) {
    const Quat a = quat_from_axis_angle(normalized(Vec3{1, 2, 3}), 0.7);
    const Quat b = quat_from_axis_angle(normalized(Vec3{-2, 0.5, 1}), 1.9);
    const Vec3 v{0.3, -1.2, 2.0};
    const Vec3 successive = rotate(a, rotate(b, v));
    const Vec3 composed = rotate(a * b, v);
    EXPECT_NEAR(norm(successive - composed), 0.0, 1e-14);
    EXPECT_NEAR(norm(composed), norm(v), 1e-14);
}

TEST(Frames, BodyWorldRoundTrip) {
    const Pose pose{{1.0, -2.0, 0.5}, quat_from_axis_angle(normalized(Vec3{0, 1, 1}), 0.4)};
    const Vec3 p{0.1, 0.2, -0.3};
    const Vec3 back = world_to_body(pose, body_to_world(pose, p));
    EXPECT_NEAR(norm(back - p), 0.0, 1e-15);
}

TEST(OrthonormalBasis, IsOrthonormalForAnyAxis) {
    const Vec3 axes[] = {
        {0, 0, 1}, {0, 0, -1}, normalized(Vec3{1, 1, -1e-9}), normalized(Vec3{3, -4, 12})};
    for (const Vec3& a : axes) {
        Vec3 u, v;
        orthonormal_basis(a, u, v);
        EXPECT_NEAR(norm(u), 1.0, 1e-14);
        EXPECT_NEAR(norm(v), 1.0, 1e-14);
        EXPECT_NEAR(dot(u, v), 0.0, 1e-14);
        EXPECT_NEAR(dot(u, a), 0.0, 1e-14);
        EXPECT_NEAR(norm(cross(u, v) - a), 0.0, 1e-14);
    }
}

TEST(SupportExtent, MatchesHandValues) {
    const Cylinder c{0.5, 3.0};
    const Vec3 a{0, 0, 1};
    EXPECT_DOUBLE_EQ(support_extent(c, a, {0, 0, 1}), 1.5);
    EXPECT_DOUBLE_EQ(support_extent(c, a, {1, 0, 0}), 0.5);
    const double s = std::sqrt(0.5);
    EXPECT_NEAR(support_extent(c, a, {s, 0, -s}), 1.5 * s + 0.5 * s, 1e-15);
}

}  // namespace
}  // namespace cylpack
