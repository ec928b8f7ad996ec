// A cylinder dropped on the floor through the engine with the energy-consistent contact
// (material.flat_smoothing = 1): the rebound against the restitution coefficient of the contact
// law (eq. 3), face down, band down and edge down, and the spin an edge impact leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"
#include "model/hertz_mindlin.hpp"
#include "support/resting_depth.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

// Table 2's material without friction (the normal impulse alone), no gravity (the impact speed
// stays the approach speed), a quarter of the automatic step (~60 steps per contact at 1 m/s).
SimulationSettings drop_settings() {
    const Config config;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.time_step *= 0.25;
    settings.threads = 1;
    settings.gravity = {};
    settings.local_damping = 0.0;
    settings.material.sliding_friction = 0.0;
    settings.material.rolling_friction = 0.0;
    settings.flat_smoothing = 1.0;
    return settings;
}

struct Drop {
    Vec3 velocity_before, velocity_after;
    Vec3 spin_after;
    Vec3 arm;  // contact point - centre at the first step of contact
};

Drop drop(const Quat& orientation, double clearance, double speed) {
    Simulation s(drop_settings());
    const Cylinder shape = particle_shape(Config{}.particles);
    const Vec3 a = rotate(orientation, Vec3{0, 0, 1});
    const double lowest = support_extent(shape, a, {0, 0, -1});
    s.add_particle(shape, {{0.1, 0.1, lowest + clearance}, orientation}, {0, 0, -speed});
    Drop out;
    out.velocity_before = s.velocities()[0];
    bool touched = false;
    for (int step = 0; step < 100000; ++step) {
        s.step();
        if (s.wall_geometry(0).touching) {
            if (!touched) out.arm = s.wall_geometry(0).point - s.positions()[0];
            touched = true;
        } else if (touched) {
            break;
        }
    }
    EXPECT_TRUE(touched);
    out.velocity_after = s.velocities()[0];
    out.spin_after = s.angular_velocities()[0];
    return out;
}

// Face or band down the contact stays under the centre, and along the normal the law is
// m* D'' = -c^2 F(D) - 2 mu_n c sqrt(m* k_n'(D)) D' with a constant force factor c (dome top or
// barrel middle): the same equation as the point law with mass m / c^2, whose restitution
// depends on mu_n alone (hertz_mindlin.hpp). So the centre rebounds at e times its approach.
TEST(Drop, FaceDownReboundsAtTheRestitutionCoefficient) {
    const double e = restitution_coefficient(0.3);
    for (const double speed : {0.3, 1.0}) {
        const Drop d = drop(Quat{}, 1e-5, speed);
        EXPECT_NEAR(d.velocity_after.z / -d.velocity_before.z, e, 0.01 * e) << speed;
        EXPECT_LT(norm(d.spin_after), 1e-9);
    }
}

TEST(Drop, BandDownReboundsAtTheRestitutionCoefficient) {
    const double e = restitution_coefficient(0.3);
    const Quat lying = quat_from_axis_angle({1, 0, 0}, 0.5 * pi);
    for (const double speed : {0.3, 1.0}) {
        const Drop d = drop(lying, 1e-5, speed);
        EXPECT_NEAR(d.velocity_after.z / -d.velocity_before.z, e, 0.01 * e) << speed;
        EXPECT_LT(norm(d.spin_after), 1e-9);
    }
}

// Edge down (axis 20 or 50 degrees from the vertical, a rim point on the floor): the impulse J
// along n = +z acts at the rim, arm r, so the contact point's normal velocity obeys the point law
// with the effective mass 1 / m_eff = 1 / m + (r x n) . I^-1 (r x n) (I the world inertia). The
// law's dashpot is written with m* = m against a wall (DESIGN.md), so against m_eff its damping
// ratio is mu_n sqrt(m / m_eff), and the contact point rebounds at e(mu_n sqrt(m / m_eff));
// J = m_eff (1 + e) v, the centre gains J / m and the spin I^-1 (r x n) J. The arm turns a little
// during the contact, hence 2 %.
TEST(Drop, EdgeDownReboundsWithTheEffectiveMassAtTheRim) {
    const double e = restitution_coefficient(0.3);  // of the face and band drops
    const Cylinder shape = particle_shape(Config{}.particles);
    const Material material = drop_settings().material;
    const double mass = material.density * volume(shape);
    const Vec3 inertia = principal_inertia(shape, material.density);  // body frame
    for (const double tilt : {20.0 * pi / 180.0, 50.0 * pi / 180.0}) {
        const Quat q = quat_from_axis_angle({1, 0, 0}, tilt);
        const double speed = 0.01;  // slow: the arm turns by ~1e-3 rad during the contact
        const Drop d = drop(q, 1e-5, speed);
        const Vec3 n{0, 0, 1};
        // I^-1 in the world frame: rotate into the body, divide by the principal moments, rotate
        // back.
        const auto inverse_inertia = [&](Vec3 v) {
            const Vec3 b = rotate_inverse(q, v);
            return rotate(q, Vec3{b.x / inertia.x, b.y / inertia.y, b.z / inertia.z});
        };
        const Vec3 r_cross_n = cross(d.arm, n);
        const double inverse_m_eff = 1.0 / mass + dot(r_cross_n, inverse_inertia(r_cross_n));
        const double e_rim = restitution_coefficient(0.3 * std::sqrt(mass * inverse_m_eff));
        const double impulse = (1.0 + e_rim) * speed / inverse_m_eff;
        const Vec3 contact_velocity_after = d.velocity_after + cross(d.spin_after, d.arm);
        EXPECT_NEAR(contact_velocity_after.z / speed, e_rim, 0.02 * e_rim) << tilt;
        EXPECT_LT(e_rim, e);
        EXPECT_NEAR(d.velocity_after.z - d.velocity_before.z, impulse / mass, 0.02 * impulse / mass)
            << tilt;
        const Vec3 spin = inverse_inertia(impulse * r_cross_n);
        EXPECT_NEAR(norm(d.spin_after - spin), 0.0, 0.02 * norm(spin)) << tilt;
    }
}

void expect_rest_height(const Quat& orientation, bool face_down) {
    SimulationSettings settings = drop_settings();
    settings.gravity = {0, 0, -9.81};
    settings.time_step *= 4.0;
    settings.material.normal_damping = 0.3;
    Simulation s(settings);
    const Cylinder shape = particle_shape(Config{}.particles);
    const double mass = settings.material.density * volume(shape);
    const double centre_height = face_down ? 0.5 * shape.length : shape.radius;
    s.add_particle(shape, {{0.1, 0.1, centre_height + 1e-5}, orientation});
    for (int k = 0; k < static_cast<int>(0.3 / settings.time_step); ++k) s.step();
    const double delta = testing_support::resting_depth_of_the_cylinder(
        mass * 9.81, effective_youngs_modulus(settings.material), shape.radius, 1.0,
        face_down ? 2.0 * shape.radius : shape.length);
    EXPECT_NEAR(s.positions()[0].z, centre_height - delta, 1e-3 * delta);
    EXPECT_EQ(s.wall_geometry(0).scenario, face_down ? Scenario::face_plane : Scenario::band_plane);
}

TEST(Rest, FaceDownRestsAtTheDomesFixedPoint) {
    expect_rest_height(Quat{}, true);
}
TEST(Rest, BandDownRestsAtTheBarrelsFixedPoint) {
    expect_rest_height(quat_from_axis_angle({1, 0, 0}, 0.5 * pi), false);
}

}  // namespace
}  // namespace cylpack
