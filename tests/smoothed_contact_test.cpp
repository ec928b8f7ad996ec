// The energy-consistent contact (contact/smoothed_contact.hpp): the smoothed body's support
// function against a sampled surface, the force and torque against finite differences of the
// contact depth (the potential's gradient), and continuity where a face or band turns flat.
#include "contact/smoothed_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/smoothed_cylinder.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

// Support of the smoothed body by brute force: the maximum of n.p over points of its surface,
// built from the construction itself (spherical caps through the rims meeting the band at the
// angle eps, and the band revolved as an arc through both rims meeting the faces at eps).
double sampled_support(const Cylinder& c, Vec3 a, Vec3 n, double face_angle, double band_angle) {
    Vec3 u, v;
    orthonormal_basis(a, u, v);
    const double half = 0.5 * c.length;
    const double rho_face = c.radius / std::sin(face_angle);
    const double rho_band = half / std::sin(band_angle);
    double best = -HUGE_VAL;
    const int around = 720;
    for (int k = 0; k < around; ++k) {
        const double phi = 2.0 * pi * k / around;
        const Vec3 radial = std::cos(phi) * u + std::sin(phi) * v;
        for (int m = 0; m <= 200; ++m) {
            // Dome: polar angle t from the axis, 0..eps, centre on the axis below the face.
            const double t = face_angle * m / 200.0;
            for (const double side : {1.0, -1.0}) {
                const Vec3 centre = (side * (half - rho_face * std::cos(face_angle))) * a;
                const Vec3 p = centre + rho_face * (std::cos(t) * side * a + std::sin(t) * radial);
                best = std::fmax(best, dot(n, p));
            }
            // Barrel: height z from -L/2 to L/2, radius R - rho cos(eps) + sqrt(rho^2 - z^2).
            const double z = -half + c.length * m / 200.0;
            const double r =
                c.radius - rho_band * std::cos(band_angle) + std::sqrt(rho_band * rho_band - z * z);
            best = std::fmax(best, dot(n, z * a + r * radial));
        }
    }
    return best;
}

// The angle's sine, cosine and 1 - cosine, from their series below 0.5 rad, against libm's
// std::sin and std::cos (within 4 ulp), across the angles a contact uses and beyond.
TEST(SmoothedCylinder, SmoothingAngleMatchesLibm) {
    for (double angle = 1e-9; angle < 0.7; angle *= 1.01) {
        const SmoothingAngle a = smoothing_angle(angle);
        const double half = std::sin(0.5 * angle);
        EXPECT_NEAR(a.sine, std::sin(angle), 8.9e-16 * std::sin(angle)) << angle;
        EXPECT_NEAR(a.cosine, std::cos(angle), 4.5e-16) << angle;
        EXPECT_NEAR(a.one_minus_cosine, 2.0 * half * half, 8.9e-16 * 2.0 * half * half) << angle;
    }
}

TEST(SmoothedCylinder, SupportMatchesTheSampledSurfaceAndTheCylinderOutsideTheCones) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    for (const Cylinder c :
         {Cylinder{0.005, 0.01}, Cylinder{0.009, 0.0028}, Cylinder{0.0028, 0.033}}) {
        const double face_angle = 0.2, band_angle = 0.15;  // large, so that the domes show
        FlatSmoothing s{smoothing_angle(face_angle), smoothing_angle(band_angle)};
        const Vec3 a = normalized(Vec3{0.3, -0.2, 0.9});
        for (int k = 0; k < 60; ++k) {
            Vec3 n = normalized(Vec3{g(rng), g(rng), g(rng)});
            if (k % 3 == 0) n = normalized(a + 0.15 * n);            // dome directions
            if (k % 3 == 1) n = normalized(reject(n, a) + 0.1 * n);  // barrel directions
            const SmoothedSupport sp = smoothed_support(c, a, n, s);
            const double sampled = sampled_support(c, a, n, face_angle, band_angle);
            // The samples lie on the surface, so they bound the support from below; the grid's
            // azimuth step 2 pi / 720 leaves at most (R + L)(pi / 720)^2 / 2 = 9.5e-6 (R + L).
            EXPECT_GE(sp.extent, sampled - 1e-12) << k;
            EXPECT_NEAR(sp.extent, sampled, 1.2e-5 * (c.radius + c.length)) << k;
            EXPECT_NEAR(dot(n, sp.point), sp.extent, 1e-15);
            EXPECT_GE(sp.extent, support_extent(c, a, n) - 1e-16);
            if (sp.zone == SupportZone::rim) {
                EXPECT_NEAR(sp.extent, support_extent(c, a, n), 1e-16);
            }
        }
    }
}

// Poses in which a face or band lies within the cones: the cases that need the smoothing.
struct NearFlatPair {
    Cylinder ci, cj;
    Pose pi, pj;
};

std::vector<NearFlatPair> near_flat_pairs() {
    const Cylinder unit{0.005, 0.01}, disk{0.0094, 0.0028}, rod{0.0028, 0.033};
    const auto tilt = [](Vec3 axis, double angle) {
        return quat_from_axis_angle(normalized(axis), angle);
    };
    const Quat lying = quat_from_axis_angle({1.0, 0.0, 0.0}, 0.5 * pi);
    std::vector<NearFlatPair> pairs;
    // A face on a face, tilted by less than the cone, offset sideways.
    pairs.push_back(
        {unit, unit, {{0, 0, 0}, Quat{}}, {{0.002, 0.001, 0.01 - 2e-5}, tilt({1, 0.3, 0}, 1e-3)}});
    pairs.push_back(
        {disk, unit, {{0, 0, 0}, tilt({0, 1, 0}, 5e-4)}, {{0.003, 0, 0.0064 - 3e-5}, Quat{}}});
    // A rod lying on a face, and a rod beside a parallel rod.
    pairs.push_back(
        {disk,
         rod,
         {{0, 0, 0}, Quat{}},
         {{0.001, 0.002, 0.0014 + 0.0028 - 2e-5}, tilt({1, 0.2, 0.1}, 0.5 * pi + 4e-4)}});
    pairs.push_back({rod,
                     rod,
                     {{0, 0, 0}, lying},
                     {{0.0056 - 2e-5, 0.004, 1e-4}, tilt({0, 0, 1}, 3e-4) * lying}});
    // A face on a band and crossed rods (the band's barrel).
    pairs.push_back({unit, rod, {{0, 0, 0}, Quat{}}, {{0.001, 0, 0.005 + 0.0028 - 3e-5}, lying}});
    pairs.push_back({rod,
                     rod,
                     {{0, 0, 0}, lying},
                     {{0.002, 0.001, 0.0056 - 3e-5}, tilt({0, 0, 1}, 1.2) * lying}});
    return pairs;
}

double depth_of(const NearFlatPair& p, Vec3 shift, Vec3 rotation) {
    Pose pj = p.pj;
    pj.position = pj.position + shift;
    const double angle = norm(rotation);
    if (angle > 0.0)
        pj.orientation = normalized(quat_from_axis_angle(rotation / angle, angle) * pj.orientation);
    const ContactGeometry g = smoothed_collide(p.ci, p.pi, p.cj, pj, 1.0);
    return g.touching ? g.overlap : 0.0;
}

// The force law's potential is U(D): the force on j is U'(D) force_factor n at the point, so
// dD / dx_j = -force_factor n and dD / dtheta_j = -force_factor (p - x_j) x n. Central finite
// differences of D, computed by the same function at displaced poses, are the independent check.
TEST(SmoothedContact, ForceAndTorqueAreTheGradientOfTheDepth) {
    int checked = 0;
    for (const NearFlatPair& p : near_flat_pairs()) {
        const ContactGeometry g = smoothed_collide(p.ci, p.pi, p.cj, p.pj, 1.0);
        ASSERT_TRUE(g.touching) << checked;
        const Vec3 arm_j = g.point - p.pj.position;
        const double h = 1e-9, angle = 1e-7;
        for (const Vec3 e : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
            const double translation = (depth_of(p, h * e, {}) - depth_of(p, -h * e, {})) / (2 * h);
            EXPECT_NEAR(translation, -g.force_factor * dot(g.normal, e), 2e-5) << checked;
            const double rotation =
                (depth_of(p, {}, angle * e) - depth_of(p, {}, -angle * e)) / (2 * angle);
            const double predicted = -g.force_factor * dot(e, cross(arm_j, g.normal));
            EXPECT_NEAR(rotation, predicted, 2e-5 * (p.cj.radius + p.cj.length)) << checked;
        }
        EXPECT_GE(g.force_factor, 1.0);
        EXPECT_LE(g.force_factor, 2.0);
        ++checked;
    }
    EXPECT_EQ(checked, 6);
}

TEST(SmoothedContact, FloorForceAndTorqueAreTheGradientOfTheDepth) {
    const Plane floor{{0, 0, 0}, {0, 0, 1}};
    const Cylinder c{0.005, 0.01};
    for (const double tilt : {0.0, 4e-4, 1.5e-3, 0.5 * pi - 5e-4, 0.5 * pi, 0.3}) {
        const Quat q = quat_from_axis_angle(normalized(Vec3{1, 0.4, 0}), tilt);
        const Pose pose{{0.01, 0.02, support_extent(c, axis(Pose{{}, q}), {0, 0, -1}) - 2e-5}, q};
        const ContactGeometry g = smoothed_collide(c, pose, floor, 1.0);
        ASSERT_TRUE(g.touching);
        const auto depth = [&](Vec3 shift, Vec3 rotation) {
            Pose p = pose;
            p.position = p.position + shift;
            const double angle = norm(rotation);
            if (angle > 0.0)
                p.orientation =
                    normalized(quat_from_axis_angle(rotation / angle, angle) * p.orientation);
            return smoothed_collide(c, p, floor, 1.0).overlap;
        };
        const Vec3 arm = g.point - pose.position;
        for (const Vec3 e : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
            const double h = 1e-9, angle = 1e-7;
            // The wall takes the place of body j: dD / dx = force_factor n (n into the wall).
            EXPECT_NEAR((depth(h * e, {}) - depth(-h * e, {})) / (2 * h),
                        g.force_factor * dot(g.normal, e), 2e-5)
                << tilt;
            EXPECT_NEAR((depth({}, angle * e) - depth({}, -angle * e)) / (2 * angle),
                        g.force_factor * dot(e, cross(arm, g.normal)), 2e-5 * c.length)
                << tilt;
        }
    }
}

// Where neither support point is on a dome or barrel (rim on rim), the contact is collide's.
TEST(SmoothedContact, RimOnRimIsTheExactContact) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Cylinder c{0.005, 0.01};
    int checked = 0;
    for (int k = 0; k < 4000 && checked < 50; ++k) {
        const Pose pose_i{{0, 0, 0}, normalized(Quat{u(rng), u(rng), u(rng), u(rng)})};
        const Pose pose_j{{0.012 * u(rng), 0.012 * u(rng), 0.012 * u(rng)},
                          normalized(Quat{u(rng), u(rng), u(rng), u(rng)})};
        const ContactGeometry exact = collide(c, pose_i, c, pose_j);
        if (!exact.touching || exact.scenario != Scenario::edge_edge) continue;
        const ContactGeometry model = smoothed_collide(c, pose_i, c, pose_j, 1.0);
        if (model.force_factor != 1.0) continue;  // a rim pair within a cone of the depth
        EXPECT_EQ(model.overlap, exact.overlap);
        EXPECT_NEAR(norm(model.normal - exact.normal), 0.0, 1e-15);
        ++checked;
    }
    EXPECT_EQ(checked, 50);
}

// A disk pressed on a face and tilted through its cone: depth, normal and point move
// continuously (the support point of the flat face would jump by 2R at zero tilt).
TEST(SmoothedContact, TiltThroughTheFlatConeIsContinuous) {
    const Cylinder c{0.005, 0.01};
    const Pose base{{0, 0, 0}, Quat{}};
    ContactGeometry previous;
    bool first = true;
    double largest_point_step = 0.0;
    for (int k = -400; k <= 400; ++k) {
        const double tilt = 1e-5 * k;  // the cone is about overlap / 2R = 2e-3 rad
        const Pose top{{0.001, 0, 0.01 - 2e-5}, quat_from_axis_angle({1, 0, 0}, tilt)};
        const ContactGeometry g = smoothed_collide(c, base, c, top, 1.0);
        ASSERT_TRUE(g.touching);
        if (!first) {
            EXPECT_LT(std::fabs(g.overlap - previous.overlap), 1e-7) << tilt;
            EXPECT_LT(norm(g.normal - previous.normal), 1e-3) << tilt;
            largest_point_step = std::fmax(largest_point_step, norm(g.point - previous.point));
        }
        previous = g;
        first = false;
    }
    // 801 steps across 2R = 1e-2 m: a continuous point moves ~1e-5 m per step; a jump is 2R.
    EXPECT_LT(largest_point_step, 2e-4);
}

TEST(SmoothedContact, SwappingTheBodiesFlipsTheNormalOnly) {
    for (const NearFlatPair& p : near_flat_pairs()) {
        const ContactGeometry ij = smoothed_collide(p.ci, p.pi, p.cj, p.pj, 1.0);
        const ContactGeometry ji = smoothed_collide(p.cj, p.pj, p.ci, p.pi, 1.0);
        ASSERT_TRUE(ij.touching && ji.touching);
        EXPECT_NEAR(ij.overlap, ji.overlap, 1e-12 * ij.overlap + 1e-16);
        EXPECT_NEAR(norm(ij.normal + ji.normal), 0.0, 1e-7);
        EXPECT_NEAR(norm(ij.point - ji.point), 0.0, 1e-9);
        EXPECT_NEAR(ij.force_factor, ji.force_factor, 1e-9);
    }
}

}  // namespace
}  // namespace cylpack
