// The DEM time loop: rest heights on the floor, sliding friction, Newton's third law, periodic
// images, thread-count determinism, insertion and time-step refusal, and a small settled pour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <string>

#include "contact/cylinder_cylinder.hpp"
#include "contact/cylinder_plane.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "io/simulation_config.hpp"
#include "model/time_step.hpp"
#include "support/pour.hpp"
#include "support/resting_depth.hpp"

namespace cylpack {
namespace {

using testing::make_pour;
using testing::pour_settings;

constexpr double pi = std::numbers::pi;

// The paper's material (Table 2) and its automatic step for a 2 m box.
SimulationSettings table2_settings() {
    const Config config;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = 1;
    return settings;
}

// The point Hertz law of the paper (material.flat_smoothing = 0): the analytic rest heights,
// contact times and restitutions below are that law's. The energy-consistent default's
// (kappa = 1) are derived in drop_test.cpp and support/resting_depth.hpp.
SimulationSettings point_law_settings() {
    SimulationSettings settings = table2_settings();
    settings.flat_smoothing = 0.0;
    return settings;
}

Cylinder table2_shape() {
    return particle_shape(Config{}.particles);
}

// Static Hertz overlap against the floor: m g = (4/3) E* sqrt(R*) delta^(3/2), R* = R (DESIGN.md).
double static_wall_overlap(const Cylinder& shape, const Material& material, double g) {
    return testing_support::point_law_resting_depth(
        material.density * volume(shape) * g, effective_youngs_modulus(material), shape.radius);
}

void run_for(Simulation& simulation, double seconds) {
    const auto steps = static_cast<std::int64_t>(seconds / simulation.settings().time_step);
    for (std::int64_t k = 0; k < steps; ++k) simulation.step();
}

// ---- Rest on the floor ---------------------------------------------------------------------
// The face and band contacts are really a disk and a line, but the model applies the point
// Hertz law to them; we test what the model says. After 0.3 s the normal oscillation
// (omega ~ 1.2e3 rad/s, damping ratio ~ mu_n = 0.3) has decayed by e^-100, so the height is the
// static balance to rounding; the tolerance 1e-3 delta_eq (1e-8 m) only allows for the
// residual rocking of the point contact about the face centre.

TEST(EngineRest, FaceDownRestsAtHalfLengthMinusHertzOverlap) {
    Simulation simulation(point_law_settings());
    const Cylinder shape = table2_shape();
    simulation.add_particle(shape, {{0.1, 0.1, 0.5 * shape.length + 1e-4}, Quat{}});
    run_for(simulation, 0.3);
    const double delta = static_wall_overlap(shape, simulation.settings().material, 9.81);
    EXPECT_NEAR(simulation.positions()[0].z, 0.5 * shape.length - delta, 1e-3 * delta);
    EXPECT_EQ(simulation.wall_geometry(0).scenario, Scenario::face_plane);
}

TEST(EngineRest, BandDownRestsAtRadiusMinusHertzOverlap) {
    Simulation simulation(point_law_settings());
    const Cylinder shape = table2_shape();
    const Quat lying = quat_from_axis_angle({1.0, 0.0, 0.0}, 0.5 * pi);
    simulation.add_particle(shape, {{0.1, 0.1, shape.radius + 1e-4}, lying});
    run_for(simulation, 0.3);
    const double delta = static_wall_overlap(shape, simulation.settings().material, 9.81);
    EXPECT_NEAR(simulation.positions()[0].z, shape.radius - delta, 1e-3 * delta);
    EXPECT_EQ(simulation.wall_geometry(0).scenario, Scenario::band_plane);
}

// The wall's flat-face point (the centroid of the face's part below the floor) moves with the
// tilt, as a patch centroid must, so it is not conservative (docs/contact_point.md): a follower
// force that could feed a rocking flutter. A cylinder set down on its face with a small tilt,
// inside the face-plane label (1e-4 rad) and in the blend to the rim point (1.5e-3 rad), must
// come to rest (measured: 5e-11 m g d_p at 0.5 s, 3e-30 at 1 s, from either tilt). It rests at a
// tilt of 1.001e-3 rad, not 0: while the whole face is below the floor (tilt < delta / 2R =
// 1.4e-3) the flat rule's point is the face centre, (L/2) tilt uphill of the centre of mass, so
// the weight tips it further; the blend to the rim point, from plane_flat_tolerance on, moves the
// point downhill by R per 1e-3 rad and balances it just past the tolerance (label edge-plane).
TEST(EngineRest, SlightlyTiltedFaceComesToRestOnTheFloor) {
    for (const double tilt : {1e-4, 1.5e-3}) {
        Simulation simulation(point_law_settings());
        const Cylinder shape = table2_shape();
        const Quat tilted = quat_from_axis_angle({1.0, 0.0, 0.0}, tilt);
        const double lowest = 0.5 * shape.length * std::cos(tilt) + shape.radius * std::sin(tilt);
        simulation.add_particle(shape, {{0.1, 0.1, lowest + 1e-5}, tilted});
        run_for(simulation, 0.5);
        const double early = simulation.relative_kinetic_energy();
        run_for(simulation, 0.5);
        const double late = simulation.relative_kinetic_energy();
        EXPECT_LT(late, 1e-20) << tilt;
        EXPECT_LE(late, early) << tilt;
        const Vec3 a = rotate(simulation.orientations()[0], Vec3{0, 0, 1});
        EXPECT_LT(norm(cross(a, Vec3{0, 0, 1})), 1.1 * plane_flat_tolerance) << tilt;
    }
}

// Dropped on an edge, tilted by `tilt` from the vertical, the cylinder must topple onto the
// nearer stable rest (face below 45 degrees at L/D = 1, band above) and stay there, with either
// contact law (kappa = material.flat_smoothing).
void expect_topples_to_rest(double tilt, bool onto_face, double kappa) {
    SimulationSettings settings = table2_settings();
    settings.flat_smoothing = kappa;
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    const Quat tilted = quat_from_axis_angle({1.0, 0.0, 0.0}, tilt);
    const double lowest =
        0.5 * shape.length * std::cos(tilt) + shape.radius * std::sin(tilt);  // rim below centre
    simulation.add_particle(shape, {{0.1, 0.1, lowest + 1e-4}, tilted});
    run_for(simulation, 0.8);
    const Vec3 before = simulation.positions()[0];
    run_for(simulation, 0.2);
    const Vec3 after = simulation.positions()[0];
    const Material& material = simulation.settings().material;
    const double weight = material.density * volume(shape) * 9.81;
    // The cylinder's own depth below the floor at rest: the point law's Hertz overlap, or the
    // smoothed contact's fixed point on the dome's top (barrel's middle).
    const double delta = testing_support::resting_depth_of_the_cylinder(
        weight, effective_youngs_modulus(material), shape.radius, kappa,
        onto_face ? 2.0 * shape.radius : shape.length);
    const double axis_z = std::fabs(body_z(simulation.orientations()[0]).z);
    // The point Hertz law on a face (or band) gives no restoring torque while the whole face
    // (band line) is immersed, so the model rests with a residual tilt of the order of
    // delta / (2R) (delta / L) rather than exactly flat; the deepest point then carries m g.
    // The smoothed contact's dome (barrel) rights it.
    const ContactGeometry wall = simulation.wall_geometry(0);
    ASSERT_TRUE(wall.touching);
    if (kappa == 0.0) {
        EXPECT_NEAR(wall.overlap, delta, 0.02 * delta);
    } else {
        EXPECT_EQ(wall.scenario, onto_face ? Scenario::face_plane : Scenario::band_plane);
    }
    if (onto_face) {
        const double residual_tilt = std::acos(std::min(1.0, axis_z));
        EXPECT_LT(residual_tilt, 3.0 * delta / (2.0 * shape.radius));
        EXPECT_NEAR(after.z, 0.5 * shape.length - delta,
                    shape.radius * residual_tilt + 0.02 * delta);
    } else {
        const double residual_tilt = std::asin(axis_z);
        EXPECT_LT(residual_tilt, 3.0 * delta / shape.length);
        EXPECT_NEAR(after.z, shape.radius - delta,
                    0.5 * shape.length * residual_tilt + 0.02 * delta);
    }
    // No drift: 0.2 s of rest moves it by less than 1 micrometre.
    EXPECT_LT(norm(after - before), 1e-6);
    EXPECT_LT(simulation.relative_kinetic_energy(), 1e-9);
}

TEST(EngineRest, EdgeAt20DegreesTopplesOntoItsFace) {
    for (const double kappa : {0.0, 1.0}) expect_topples_to_rest(20.0 * pi / 180.0, true, kappa);
}
TEST(EngineRest, EdgeAt70DegreesTopplesOntoItsBand) {
    for (const double kappa : {0.0, 1.0}) expect_topples_to_rest(70.0 * pi / 180.0, false, kappa);
}

// ---- Sliding friction ----------------------------------------------------------------------
// Sliding on its face from v0 without spin, it decelerates at mu_s g: stopping distance
// v0^2 / (2 mu_s g). Started at the static height so that no bounce modulates the normal force.
TEST(EngineFriction, SlidingFaceStopsAtCoulombDistance) {
    Simulation simulation(table2_settings());
    const Cylinder shape = table2_shape();
    const Material material = simulation.settings().material;
    const double delta = static_wall_overlap(shape, material, 9.81);
    const double v0 = 0.5;
    const Vec3 start{0.05, 0.1, 0.5 * shape.length - delta};
    simulation.add_particle(shape, {start, Quat{}}, {v0, 0.0, 0.0});
    double travelled = 0.0;
    Vec3 previous = start;
    for (int k = 0; k < 10000 && simulation.velocities()[0].x > 1e-4 * v0; ++k) {
        simulation.step();
        travelled +=
            simulation.settings().box.minimum_image(simulation.positions()[0] - previous).x;
        previous = simulation.positions()[0];
    }
    const double expected = v0 * v0 / (2.0 * material.sliding_friction * 9.81);
    EXPECT_NEAR(travelled, expected, 0.02 * expected);
}

// ---- Head-on impact ------------------------------------------------------------------------
// Two coaxial cylinders meet face to face at relative speed v, no gravity, no floor. The
// contact is the model's face-face Hertz point law with R* from the face radii (R/2) and m* = m/2:
// undamped, the rebound speed equals v and the contact lasts the Hertz time
// 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Johnson, Contact Mechanics, eq. 11.24; hertz_contact_time);
// at mu_n = 0.3 the rebound is e v with e from the model's dimensionless collision integral
// (restitution_coefficient), computed apart from the engine's loop.
struct HeadOn {
    double restitution = 0.0;
    double contact_time = 0.0;
};

HeadOn head_on_impact(double normal_damping, double speed, double step_fraction = 1.0) {
    SimulationSettings settings = point_law_settings();
    settings.time_step *= step_fraction;
    settings.gravity = {};
    settings.floor = false;
    settings.material.normal_damping = normal_damping;
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    const double gap = 1e-4;
    simulation.add_particle(shape, {{0.1, 0.1, 0.5}, Quat{}}, {0.0, 0.0, 0.5 * speed});
    simulation.add_particle(shape, {{0.1, 0.1, 0.5 + shape.length + gap}, Quat{}},
                            {0.0, 0.0, -0.5 * speed});
    HeadOn result;
    int touching_steps = 0;
    for (int k = 0; k < 20000; ++k) {
        simulation.step();
        if (!simulation.pair_contacts().empty())
            ++touching_steps;
        else if (touching_steps > 0)
            break;
    }
    const double relative = simulation.velocities()[1].z - simulation.velocities()[0].z;
    result.restitution = relative / speed;
    result.contact_time = touching_steps * settings.time_step;
    return result;
}

TEST(EngineImpact, UndampedHeadOnReboundsFullyInTheHertzTime) {
    const double speed = 1.0;
    const HeadOn impact = head_on_impact(0.0, speed);
    const Cylinder shape = table2_shape();
    const Material material = table2_settings().material;
    const double mass = material.density * volume(shape);
    const double expected_time = hertz_contact_time(0.5 * mass, 0.5 * shape.radius,
                                                    effective_youngs_modulus(material), speed);
    EXPECT_NEAR(impact.restitution, 1.0, 0.01);
    // Counted in whole steps: within two steps of the analytic duration.
    EXPECT_NEAR(impact.contact_time, expected_time, 2.0 * table2_settings().time_step);
}

TEST(EngineImpact, DampedHeadOnReboundsAtTheModelsRestitution) {
    // e is speed-independent for this damping form. At the default step a 0.3 m/s impact lasts
    // ~19 steps; a 3 m/s one ~12, where velocity Verlet's half-step damping velocity makes e
    // 2.6 % low, so that one is checked at a quarter step (~47 steps per contact) too.
    const double e = restitution_coefficient(0.3);
    EXPECT_NEAR(head_on_impact(0.3, 0.3).restitution, e, 0.01);
    EXPECT_NEAR(head_on_impact(0.3, 3.0).restitution, e, 0.03);
    EXPECT_NEAR(head_on_impact(0.3, 3.0, 0.25).restitution, e, 0.005);
}

// ---- Rolling friction ----------------------------------------------------------------------
// A cylinder rolling on its band without slip: the rolling torque mu_r F_n r_c with r_c = R
// (the band-plane point lies under the axis) opposes the spin, so
// (I_axis + m R^2) w' = -mu_r m g R and, with I_axis = m R^2 / 2, v' = -(2/3) mu_r g.
TEST(EngineFriction, RollingOnTheBandDeceleratesByTheRollingTorque) {
    Simulation simulation(table2_settings());
    const Cylinder shape = table2_shape();
    const Material material = simulation.settings().material;
    const double delta = static_wall_overlap(shape, material, 9.81);
    const double v0 = 0.1;
    // Axis along -y, rolling towards +x: w = (0, v0 / R, 0) keeps the contact point at rest.
    const Quat lying = quat_from_axis_angle({1.0, 0.0, 0.0}, 0.5 * pi);
    simulation.add_particle(shape, {{0.05, 0.1, shape.radius - delta}, lying}, {v0, 0.0, 0.0},
                            {0.0, v0 / shape.radius, 0.0});
    run_for(simulation, 0.1);  // let the contact spring settle in
    const double t0 = simulation.time(), u0 = simulation.velocities()[0].x;
    run_for(simulation, 1.0);
    const double deceleration = (u0 - simulation.velocities()[0].x) / (simulation.time() - t0);
    const double expected = (2.0 / 3.0) * material.rolling_friction * 9.81;
    EXPECT_NEAR(deceleration, expected, 0.05 * expected);
    // Still rolling, not sliding: the contact point is at rest.
    EXPECT_NEAR(simulation.velocities()[0].x, simulation.angular_velocities()[0].y * shape.radius,
                1e-3 * v0);
}

// ---- Newton's third law --------------------------------------------------------------------
// A dense lattice of randomly oriented cylinders, many of them touching, no gravity, no floor:
// the reduced per-particle forces must sum to zero to rounding.
TEST(EngineContacts, ContactForcesSumToZero) {
    SimulationSettings settings = table2_settings();
    settings.gravity = {};
    settings.floor = false;
    settings.box.high = {0.06, 0.06, 2.0};
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double spacing = 0.0095;
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
            for (int c = 0; c < 3; ++c) {
                const Vec3 axis = normalized(Vec3{unit(rng), unit(rng), unit(rng)});
                simulation.add_particle(
                    shape,
                    {{spacing * (a + 0.5), spacing * (b + 0.5), 0.1 + spacing * c},
                     quat_from_z_to(axis)},
                    {0.01 * unit(rng), 0.01 * unit(rng), 0.01 * unit(rng)},
                    {unit(rng), unit(rng), unit(rng)});
            }
    simulation.compute_forces();
    ASSERT_GT(simulation.pair_contacts().size(), 40u);
    Vec3 sum, magnitude_sum;
    for (const Vec3& f : simulation.forces()) {
        sum += f;
        magnitude_sum += Vec3{std::fabs(f.x), std::fabs(f.y), std::fabs(f.z)};
    }
    const double scale = norm(magnitude_sum);
    EXPECT_LT(norm(sum), 1e-13 * scale) << "sum " << sum.x << " " << sum.y << " " << sum.z;
}

// ---- Periodic boundaries -------------------------------------------------------------------
// A pair straddling the x (and the x-y corner) boundary touches exactly as the same pair in the
// middle of the box.
TEST(EngineContacts, PairAcrossPeriodicBoundaryMatchesPairInTheMiddle) {
    SimulationSettings settings = table2_settings();
    settings.gravity = {};
    settings.floor = false;
    const Cylinder shape = table2_shape();
    const Quat orientation_i = quat_from_z_to(normalized(Vec3{0.3, 0.2, 0.9}));
    const Quat orientation_j = quat_from_z_to(normalized(Vec3{-0.5, 0.7, 0.1}));
    const Vec3 offset{0.0085, 0.003, 0.001};  // x_j - x_i
    const auto contact_at = [&](Vec3 x_i) {
        Simulation simulation(settings);
        simulation.add_particle(shape, {x_i, orientation_i});
        simulation.add_particle(shape, {settings.box.wrap(x_i + offset), orientation_j});
        simulation.compute_forces();
        EXPECT_EQ(simulation.pair_contacts().size(), 1u);
        return simulation.pair_contacts().empty() ? ContactGeometry{}
                                                  : simulation.pair_contacts()[0].geometry;
    };
    const ContactGeometry middle = contact_at({0.1, 0.1, 0.5});
    ASSERT_TRUE(middle.touching);
    for (const Vec3 x_i : {Vec3{0.197, 0.1, 0.5}, Vec3{0.197, 0.199, 0.5}}) {
        const ContactGeometry across = contact_at(x_i);
        ASSERT_TRUE(across.touching);
        EXPECT_NEAR(across.overlap, middle.overlap, 1e-12);
        EXPECT_NEAR(dot(across.normal, middle.normal), 1.0, 1e-12);
        EXPECT_EQ(across.scenario, middle.scenario);
    }
}

// ---- Determinism ---------------------------------------------------------------------------

Config small_pour_config(std::int64_t count, double width, double height) {
    Config config;
    config.particles.count = count;
    config.box.width_x = width;
    config.box.width_y = width;
    config.box.height = height;
    return config;
}

TEST(EngineDeterminism, OneAndTwoThreadsGiveIdenticalBits) {
    // Packed tightly (30 % of the fill region in bounding spheres) so that contacts start within
    // the few hundred steps.
    const Config config = small_pour_config(50, 0.05, 0.1);
    Simulation one = make_pour(config, 1);
    Simulation two = make_pour(config, 2);
    for (int k = 0; k < 600; ++k) {
        one.step();
        two.step();
    }
    ASSERT_GT(one.pair_contacts().size() + one.progress().wall_contacts, 0u);
    const std::size_t n = one.size();
    EXPECT_EQ(std::memcmp(one.positions().data(), two.positions().data(), n * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(one.velocities().data(), two.velocities().data(), n * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(one.orientations().data(), two.orientations().data(), n * sizeof(Quat)),
              0);
    EXPECT_EQ(
        std::memcmp(one.angular_momenta().data(), two.angular_momenta().data(), n * sizeof(Vec3)),
        0);
    EXPECT_EQ(io::packing_csv(one), io::packing_csv(two));
    EXPECT_EQ(io::contacts_csv(one), io::contacts_csv(two));
}

TEST(EngineDeterminism, SeparationCacheDoesNotChangeTheBits) {
    // The cached separating axes only short-cut proofs of separation (collide()'s hint), so a run
    // without them takes the same steps to the bit; long enough that the pairs settle into
    // contact and near-contact, where the hints are kept and used.
    const Config config = small_pour_config(50, 0.05, 0.1);
    SimulationSettings settings = pour_settings(config, 2);
    Simulation cached(settings);
    settings.separation_cache = false;
    Simulation plain(settings);
    cached.insert_particles(insertion_settings(config));
    plain.insert_particles(insertion_settings(config));
    for (int k = 0; k < 1500; ++k) {
        cached.step();
        plain.step();
    }
    EXPECT_GT(cached.timings().cached_separations, 0);
    EXPECT_EQ(plain.timings().cached_separations, 0);
    ASSERT_GT(cached.pair_contacts().size(), 0u);
    const std::size_t n = cached.size();
    EXPECT_EQ(std::memcmp(cached.positions().data(), plain.positions().data(), n * sizeof(Vec3)),
              0);
    EXPECT_EQ(std::memcmp(cached.angular_momenta().data(), plain.angular_momenta().data(),
                          n * sizeof(Vec3)),
              0);
    EXPECT_EQ(io::packing_csv(cached), io::packing_csv(plain));
    EXPECT_EQ(io::contacts_csv(cached), io::contacts_csv(plain));
}

TEST(EngineDeterminism, SkinDoesNotChangeTheBits) {
    // The Verlet skin only decides which separated pairs are candidates (every pair whose
    // bounding spheres can meet before the next rebuild is one), so the skin chosen at each
    // rebuild from the fastest particle, and fixed wide and narrow skins, take the same steps to
    // the bit. Long enough that the bed forms and the chosen skin shrinks below the wide one
    // (fewer candidates per step), which the comparison checks, so that it compares two
    // different candidate lists.
    const Config config = small_pour_config(50, 0.05, 0.1);
    SimulationSettings settings = pour_settings(config, 2);
    Simulation chosen(settings);
    settings.skin = 0.3 * bounding_radius(particle_shape(config.particles));
    Simulation wide(settings);
    settings.skin = 1e-4;
    Simulation narrow(settings);
    chosen.insert_particles(insertion_settings(config));
    wide.insert_particles(insertion_settings(config));
    narrow.insert_particles(insertion_settings(config));
    for (int k = 0; k < 1500; ++k) {
        chosen.step();
        wide.step();
        narrow.step();
    }
    ASSERT_GT(chosen.pair_contacts().size(), 0u);
    EXPECT_LT(chosen.timings().candidate_pairs, wide.timings().candidate_pairs);
    EXPECT_GT(chosen.timings().candidate_pairs, narrow.timings().candidate_pairs);
    EXPECT_LT(chosen.state().skin, wide.state().skin);
    EXPECT_GT(chosen.state().skin, narrow.state().skin);
    const std::size_t n = chosen.size();
    for (const Simulation* other : {&wide, &narrow}) {
        EXPECT_EQ(
            std::memcmp(chosen.positions().data(), other->positions().data(), n * sizeof(Vec3)), 0);
        EXPECT_EQ(std::memcmp(chosen.angular_momenta().data(), other->angular_momenta().data(),
                              n * sizeof(Vec3)),
                  0);
        EXPECT_EQ(io::packing_csv(chosen), io::packing_csv(*other));
        EXPECT_EQ(io::contacts_csv(chosen), io::contacts_csv(*other));
    }
}

// ---- Set-up errors -------------------------------------------------------------------------

TEST(EngineSetup, TooManyParticlesForTheFillRegionIsRefusedWithNumbers) {
    const Config config = small_pour_config(400, 0.05, 0.1);
    try {
        make_pour(config, 1);
        FAIL() << "expected SetupError";
    } catch (const SetupError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("of 400 particles"), std::string::npos) << message;
        EXPECT_NE(message.find("box.height"), std::string::npos) << message;
    }
}

// Rods of L/D = 4 at 25 % solid fraction: their bounding spheres would fill 2.9 times the region
// (far past the 38 % where spheres jam), so only an exact overlap test can place them. Checked
// against a brute-force N^2 pass over all pairs at the minimum image: no pair overlaps.
TEST(EngineSetup, ElongatedRodsAreInsertedBeyondTheirBoundingSpheresWithoutOverlap) {
    Config config;
    config.particles.aspect_ratio = 4.0;
    config.particles.count = 300;
    config.box.width_x = config.box.width_y = 0.06;
    const Cylinder shape = particle_shape(config.particles);
    config.box.height = 300 * volume(shape) / (0.25 * 0.06 * 0.06);
    Simulation simulation(simulation_settings(config, choose_time_step(config)));
    simulation.insert_particles(insertion_settings(config));
    ASSERT_EQ(simulation.size(), 300u);
    const PeriodicBox& box = simulation.settings().box;
    int overlapping = 0;
    for (std::size_t i = 0; i < simulation.size(); ++i)
        for (std::size_t j = i + 1; j < simulation.size(); ++j) {
            const Vec3 xi = simulation.positions()[i];
            const Pose image{xi + box.minimum_image(simulation.positions()[j] - xi),
                             simulation.orientations()[j]};
            if (collide(shape, {xi, simulation.orientations()[i]}, shape, image).touching)
                ++overlapping;
        }
    EXPECT_EQ(overlapping, 0);
}

TEST(EngineSetup, UnstableUserTimeStepIsRefusedWithNumbers) {
    Config config;
    config.run.time_step = 1e-3;
    try {
        choose_time_step(config);
        FAIL() << "expected SetupError";
    } catch (const SetupError& error) {
        EXPECT_NE(std::string(error.what()).find("unstable"), std::string::npos) << error.what();
    }
    config.run.time_step = 5e-5;
    EXPECT_EQ(choose_time_step(config).time_step, 5e-5);
}

TEST(EngineSafety, OverlapWithinTheDefaultLimitDoesNotStopTheRun) {
    // The same 20 % overlap is an impact the Table 2 material makes (run.overlap_limit = 0.75).
    SimulationSettings settings = table2_settings();
    settings.gravity = {};
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    simulation.add_particle(shape, {{0.1, 0.1, 0.5}, Quat{}});
    simulation.add_particle(shape, {{0.1, 0.1, 0.5 + 0.8 * shape.length}, Quat{}});
    EXPECT_NO_THROW(simulation.step());
}

TEST(EngineSafety, ExcessiveOverlapStopsTheRunNamingTheParticles) {
    SimulationSettings settings = table2_settings();
    settings.gravity = {};
    settings.max_relative_overlap = 0.1;
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    simulation.add_particle(shape, {{0.1, 0.1, 0.5}, Quat{}});
    simulation.add_particle(shape, {{0.1, 0.1, 0.5 + 0.8 * shape.length}, Quat{}});  // 20 % deep
    try {
        simulation.step();
        FAIL() << "expected SimulationError";
    } catch (const SimulationError& error) {
        EXPECT_EQ(error.step(), 1);
        EXPECT_EQ(error.id_i(), 0);
        EXPECT_EQ(error.id_j(), 1);
    }
}

// ---- Settling criterion -------------------------------------------------------------------
// A body at rest in free space (no gravity, no floor): its kinetic energy is 0 from the start,
// so it settles once the window has filled (W steps) and the windowed mean has then stayed
// below the threshold for hold_time.

SimulationSettings free_space_settings() {
    SimulationSettings settings = table2_settings();
    settings.gravity = {0.0, 0.0, 0.0};  // the settling scale then takes standard gravity
    settings.floor = false;
    settings.max_time = 1.0;
    return settings;
}

TEST(EngineSettling, RestingBodySettlesAfterWindowAndHoldTime) {
    Simulation simulation(free_space_settings());
    simulation.add_particle(table2_shape(), {{0.1, 0.1, 0.5}, Quat{}});
    const RunSummary summary = simulation.run();
    ASSERT_EQ(summary.reason, StopReason::settled);
    const double dt = simulation.settings().time_step;
    const auto window = std::llround(0.2 * simulation.settings().hold_time / dt);
    const auto hold =
        static_cast<std::int64_t>(std::ceil(simulation.settings().hold_time / dt - 1e-9));
    EXPECT_NEAR(static_cast<double>(summary.total_steps), static_cast<double>(window + hold), 1.0);
    EXPECT_NE(simulation.settling_criterion().find("averaged over the last"), std::string::npos);
    // Restored from the settled state, the run is finished: no further step.
    Simulation resumed(free_space_settings());
    resumed.restore(simulation.state());
    const RunSummary again = resumed.run();
    EXPECT_EQ(again.reason, StopReason::settled);
    EXPECT_EQ(again.steps, 0);
}

TEST(EngineSettling, MovingBodyNeverSettles) {
    SimulationSettings settings = free_space_settings();
    settings.max_time = 0.3;
    Simulation simulation(settings);
    // 0.01 m/s drift: KE / (m g d_p) = 0.5 v^2 / (g d_p) = 5e-4, far above 1e-5.
    simulation.add_particle(table2_shape(), {{0.1, 0.1, 0.5}, Quat{}}, {0.01, 0.0, 0.0});
    EXPECT_EQ(simulation.run().reason, StopReason::time_limit);
}

// ---- Local damping during settling (settling.local_damping, model/local_damping.hpp) ------

// Falling freely, the windowed energy is far above the onset (0.2 m g d_p after 0.02 s), so the
// damping stays off and the fall is the exact constant-acceleration one (velocity Verlet).
TEST(EngineSettling, LocalDampingStaysOffAboveTheOnset) {
    SimulationSettings settings = table2_settings();
    settings.floor = false;
    settings.max_time = 0.1;
    settings.local_damping = 0.7;
    settings.damping_onset = 1e-2;
    Simulation simulation(settings);
    simulation.add_particle(table2_shape(), {{0.1, 0.1, 1.5}, Quat{}});
    bool ever_active = false;
    const RunSummary summary =
        simulation.run([&](const Simulation& s) { ever_active |= s.local_damping_active(); });
    EXPECT_EQ(summary.reason, StopReason::time_limit);
    EXPECT_FALSE(ever_active);
    const double t = simulation.time();
    EXPECT_NEAR(simulation.positions()[0].z, 1.5 - 0.5 * 9.81 * t * t, 1e-12);
    EXPECT_NEAR(simulation.velocities()[0].z, -9.81 * t, 1e-12);
}

// With the damping on from the moment the window is full, a cylinder set down face first comes
// to rest at the same static height as without it (the term vanishes at rest): the default
// contact's fixed point on the dome's top (support/resting_depth.hpp).
TEST(EngineSettling, LocalDampingKeepsTheStaticRestHeight) {
    SimulationSettings settings = table2_settings();
    ASSERT_EQ(settings.flat_smoothing, 1.0);
    settings.max_time = 1.0;
    settings.local_damping = 0.7;
    settings.damping_onset = 1e9;
    Simulation simulation(settings);
    const Cylinder shape = table2_shape();
    simulation.add_particle(shape, {{0.1, 0.1, 0.5 * shape.length + 1e-4}, Quat{}});
    const RunSummary summary = simulation.run();
    EXPECT_EQ(summary.reason, StopReason::settled);
    EXPECT_TRUE(simulation.local_damping_active());
    const Material& material = simulation.settings().material;
    const double delta = testing_support::resting_depth_of_the_cylinder(
        material.density * volume(shape) * 9.81, effective_youngs_modulus(material), shape.radius,
        1.0, 2.0 * shape.radius);
    EXPECT_NEAR(simulation.positions()[0].z, 0.5 * shape.length - delta, 1e-3 * delta);
    EXPECT_NE(simulation.settling_criterion().find("local damping 0.7"), std::string::npos);
}

// A small bed under the damping: 1 and 2 threads, and a run restored half-way, give the same
// bits as one uninterrupted run (the on/off decision is part of the saved state).
TEST(EngineDeterminism, LocalDampingKeepsThreadAndResumeBits) {
    Config config = small_pour_config(50, 0.05, 0.1);
    config.settling.local_damping = 0.3;
    config.settling.damping_onset = 1e9;
    const auto make = [&](int threads, std::int64_t max_steps) {
        Config c = config;
        c.run.max_steps = max_steps;
        return make_pour(c, threads);
    };
    Simulation one = make(1, 600);
    Simulation two = make(2, 600);
    bool active = false;
    one.run([&](const Simulation& s) { active |= s.local_damping_active(); });
    two.run();
    ASSERT_TRUE(active);
    ASSERT_GT(one.pair_contacts().size() + one.progress().wall_contacts, 0u);
    EXPECT_EQ(io::packing_csv(one), io::packing_csv(two));
    EXPECT_EQ(io::contacts_csv(one), io::contacts_csv(two));

    Simulation first = make(1, 300);
    first.run();
    Config rest = config;
    rest.run.max_steps = 600;
    Simulation resumed(pour_settings(rest, 1));  // empty: restore() fills it
    resumed.restore(first.state());
    resumed.run();
    EXPECT_EQ(resumed.step_count(), 600);
    EXPECT_EQ(io::packing_csv(one), io::packing_csv(resumed));
    EXPECT_EQ(io::contacts_csv(one), io::contacts_csv(resumed));
}

// ---- Narrow phase: the contact point follows a tiny move ------------------------------------
// Pair (1, 13) of a 60-particle pour (EnginePour below) at dt = 2e-4 s, steps 4000 and 4001: the
// poses move by ~2e-7 m and ~5e-5 rad and overlap and normal hardly change, so the band-edge
// contact point must move by less than 1e-4 m (500 x the bodies' move). With the support point
// as the contact point it hopped here by 6.1 mm (0.6 d_p); such hops, on ~3 % of the contacts
// each step, moved where the contact force acts and kicked the torques, which kept beds from
// settling (docs/contact_point.md).
TEST(EngineNarrowPhase, ContactPointIsContinuousUnderATinyMove) {
    const Cylinder shape{0.005, 0.01};
    const Pose i0{
        {0.039015479483778696, 0.012552016642365785, 0.032132436356598924},
        {0.83402787433090209, 0.15649954356743653, -0.47077726465004843, 0.24140042417294791}};
    const Pose j0{
        {0.045859364476817703, 0.020472290220273952, 0.029651042798285281},
        {0.27918520363722166, 0.35075034188060494, -0.83507754687952707, -0.31886566205590899}};
    const Pose i1{
        {0.03901531331934037, 0.012552087138909642, 0.032132239072094462},
        {0.83401263841058759, 0.15645449256694319, -0.47082494586427237, 0.2413892729160429}};
    const Pose j1{
        {0.045859379173665053, 0.020472131508074282, 0.029650981840179433},
        {0.27921480237997459, 0.35073721207854541, -0.83507345260953014, -0.31886491017683305}};
    const ContactGeometry before = collide(shape, i0, shape, j0);
    const ContactGeometry after = collide(shape, i1, shape, j1);
    ASSERT_TRUE(before.touching && after.touching);
    EXPECT_LT(norm(after.point - before.point), 1e-4);  // 1e-4 m is 500 x the move of the bodies
}

// ---- A small pour --------------------------------------------------------------------------
// 60 particles in a 0.045 m box (3.2 bounding diameters, the narrowest the neighbour grid takes
// with its skin): a few layers, kept small because the exact narrow phase costs ~10 us a pair.
// The settling criterion is the default one (mean kinetic energy, averaged over 0.02 s, below
// 1e-5 m g d_p for 0.1 s): a small pour must reach it within max_time. The bed rests at
// 2-6e-6 m g d_p with single-step spikes above 1e-5 (contact points that hop between two
// places, see the settling notes in simulation.hpp), which the window filters. The automatic
// step is used: at dt = 2e-4 s (2.3 x the automatic one, still stable) those hops keep the
// bed at 1.5-4e-5 m g d_p and it never settles at the default threshold.
TEST(EnginePour, SmallPourSettlesWithSmallOverlapAndPlausiblePacking) {
    Config config = small_pour_config(60, 0.045, 0.2);
    config.run.max_time = 2.0;
    Simulation simulation = make_pour(config, 2);
    const RunSummary summary = simulation.run();
    EXPECT_EQ(summary.reason, StopReason::settled) << "t = " << summary.simulated_time;
    EXPECT_LT(summary.max_overlap, 0.01 * config.particles.equivalent_diameter);
    const double fraction = io::crude_solid_fraction(simulation);
    EXPECT_GT(fraction, 0.35);  // crude measure: the rough top layer counts as bed
    EXPECT_LT(fraction, 0.75);
    for (const Vec3& x : simulation.positions()) EXPECT_GT(x.z, 0.0);
}

// A pour deep enough for the rocking that kept beds from settling: 100 particles in a 0.05 m box
// (about 4 layers, 280 contacts at rest, many of them a face or a band nearly flat on another
// body). With the support point as the contact point of the edge labels this bed never settles
// at the default threshold: its mean kinetic energy plateaus at 1.4-2.8e-5 m g d_p to t = 1.5 s
// (measured on the code before the contact-section point), driven by the point jumping between
// rim points under a tiny tilt. With the section centroid it settles at t = 0.51 s, at
// 2-4e-7 m g d_p, max overlap 6.5e-3 d_p (13 s wall on one shared core).
TEST(EnginePour, RockingProneBedSettlesAtTheDefaultThreshold) {
    Config config = small_pour_config(100, 0.05, 0.2);
    config.run.max_time = 1.0;
    Simulation simulation = make_pour(config, 1);
    const RunSummary summary = simulation.run();
    EXPECT_EQ(summary.reason, StopReason::settled) << "t = " << summary.simulated_time;
    EXPECT_LT(summary.relative_kinetic_energy, config.settling.kinetic_energy_threshold);
    EXPECT_LT(summary.max_overlap, 0.01 * config.particles.equivalent_diameter);
    EXPECT_GT(summary.pair_contacts, 200u);
}

}  // namespace
}  // namespace cylpack
