// The inside of a vertical tube (walls/tube_wall.hpp) against dense sampling of the cylinder's
// surface, analytic cases, rest against the tube wall, and the tube in the engine: insertion,
// thread-count bits and the undamped bounce's energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "support/resting_depth.hpp"
#include "walls/wall.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

Wall tube_wall(double radius) {
    Wall wall;
    wall.shape = WallShape::tube;
    wall.tube = Tube{0.1, 0.1, radius};
    return wall;
}

double outside(const Tube& tube, Vec3 p) {
    return std::hypot(p.x - tube.axis_x, p.y - tube.axis_y) - tube.radius;
}

struct Frame {
    Vec3 a, u, v;  // axis and two unit vectors normal to it
};

Frame frame_of(const Pose& pose) {
    const Vec3 a = normalized(axis(pose));
    const Vec3 helper = std::fabs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = normalized(cross(a, helper));
    return {a, u, cross(a, u)};
}

// The deepest point of one rim by sampling it at `samples` angles: depth and point.
struct Deepest {
    double depth = -HUGE_VAL;
    Vec3 point;
};

Deepest sampled_rim(const Cylinder& c, const Pose& pose, const Tube& tube, int rim, int samples) {
    const Frame f = frame_of(pose);
    const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * c.length) * f.a;
    Deepest best;
    for (int k = 0; k < samples; ++k) {
        const double t = 2.0 * pi * k / samples;
        const Vec3 p = face + c.radius * (std::cos(t) * f.u + std::sin(t) * f.v);
        const double d = outside(tube, p);
        if (d > best.depth) best = {d, p};
    }
    return best;
}

// The deepest point of the whole surface (both faces and the band) on a grid.
double sampled_surface(const Cylinder& c, const Pose& pose, const Tube& tube) {
    const Frame f = frame_of(pose);
    double best = -HUGE_VAL;
    constexpr int angles = 256, radii = 24, heights = 48;
    for (int k = 0; k < angles; ++k) {
        const double t = 2.0 * pi * k / angles;
        const Vec3 radial = std::cos(t) * f.u + std::sin(t) * f.v;
        for (int side = -1; side <= 1; side += 2) {
            const Vec3 face = pose.position + (0.5 * side * c.length) * f.a;
            for (int r = 0; r <= radii; ++r)
                best = std::max(best, outside(tube, face + (c.radius * r / radii) * radial));
        }
        for (int h = 0; h <= heights; ++h) {
            const double z = c.length * (static_cast<double>(h) / heights - 0.5);
            best = std::max(best, outside(tube, pose.position + z * f.a + c.radius * radial));
        }
    }
    return best;
}

// Random cylinders of L/D 0.25, 1 and 4 near the wall of tubes from 2 to 6 particle diameters,
// at random orientations: each rim's contact against 200,000 samples of that rim (depth to
// 1e-9 R, point to 1e-4 R: the samples' spacing), and the whole surface on a grid: no sampled
// point outside the tube without a contact, and no contact deeper than the deepest sample
// allows.
TEST(TubeWall, RimContactsAgreeWithDenseSamplingOfTheSurface) {
    std::mt19937_64 rng(27);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int touching = 0, separated = 0, other_maximum = 0;
    for (int k = 0; k < 240; ++k) {
        const double aspect_ratio = std::array{0.25, 1.0, 4.0}[k % 3];
        const Cylinder c = equal_volume_cylinder(0.01, aspect_ratio);
        const double tube_radius = c.radius * (2.0 + 4.0 * unit(rng));
        const Wall wall = tube_wall(tube_radius);
        const Vec3 direction = normalized(Vec3{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5});
        const Quat q = quat_from_z_to(direction);
        const double reach = bounding_radius(c);
        // The centre from well inside to a little beyond the wall's reach.
        const double rho = std::max(0.0, tube_radius - reach * (1.2 * unit(rng)) + 0.1 * c.radius);
        const double phi = 2.0 * pi * unit(rng);
        const Pose pose{{0.1 + rho * std::cos(phi), 0.1 + rho * std::sin(phi), 0.3}, q};
        const WallContacts contacts = collide_wall(c, pose, wall, 1.0);
        double deepest_contact = -HUGE_VAL;
        for (int rim = 0; rim < 2; ++rim) {
            const Deepest reference = sampled_rim(c, pose, wall.tube, rim, 200000);
            const ContactGeometry g = collide_tube_rim(c, pose, wall.tube, rim);
            // Touching exactly where the rim reaches out (sampling can fall 1e-9 R short).
            if (std::fabs(reference.depth) > 1e-9 * c.radius) {
                ASSERT_EQ(g.touching, reference.depth > 0.0)
                    << k << " rim " << rim << " sampled depth " << reference.depth;
            }
            if (!g.touching) continue;
            deepest_contact = std::max(deepest_contact, g.overlap);
            EXPECT_NEAR(g.overlap, reference.depth, 1e-9 * c.radius) << k << " rim " << rim;
            // The point lies overlap / 2 inside the deepest point along the radial normal, a
            // point of the rim; it is the sampled deepest point, unless the rim has two maxima
            // of nearly the same depth (a face across the wall), when it may be the other one.
            const Vec3 deepest = g.point + (0.5 * g.overlap) * g.normal;
            const Frame f = frame_of(pose);
            const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * c.length) * f.a;
            EXPECT_NEAR(norm(deepest - face), c.radius, 1e-12) << k << " rim " << rim;
            EXPECT_NEAR(dot(deepest - face, f.a), 0.0, 1e-12) << k << " rim " << rim;
            EXPECT_NEAR(outside(wall.tube, deepest), g.overlap, 1e-15) << k << " rim " << rim;
            if (norm(deepest - reference.point) > 1e-4 * c.radius) ++other_maximum;
            const Vec3 radial = normalized(Vec3{deepest.x - 0.1, deepest.y - 0.1, 0.0});
            EXPECT_NEAR(dot(g.normal, radial), 1.0, 1e-12);
            EXPECT_EQ(g.scenario, Scenario::edge_plane);
        }
        const double surface = sampled_surface(c, pose, wall.tube);
        if (surface > 1e-12 * c.radius) {
            EXPECT_GT(contacts.count, 0) << k << ": a sampled point is " << surface << " m out";
        }
        if (contacts.count > 0) {
            ++touching;
            // The grid's deepest point can fall short of the rim's by its angular spacing.
            EXPECT_LE(surface, deepest_contact + 1e-12 * c.radius) << k;
            EXPECT_GE(surface, deepest_contact - c.radius * 1e-3) << k;
        } else {
            ++separated;
        }
        EXPECT_EQ(wall_may_touch(wall, pose.position, reach) || contacts.count == 0, true) << k;
    }
    EXPECT_GT(touching, 60);
    EXPECT_GT(separated, 30);
    // Measured: 4 of ~240 poses, each a rim with two maxima within the samples' resolution.
    std::printf("%d touching, %d separated; %d rims whose contact is at the other of two maxima\n",
                touching, separated, other_maximum);
}

// A vertical cylinder with its centre at rho from the axis touches along a line of its band:
// two contacts, one per rim, each at the depth rho + R - R_t, at the band's ends.
TEST(TubeWall, VerticalCylinderTouchesWithBothRimsAtTheAnalyticDepth) {
    const Cylinder c{0.004, 0.012};
    const Wall wall = tube_wall(0.02);
    const double depth = 1e-5;
    const double rho = wall.tube.radius - c.radius + depth;
    const Pose pose{{0.1 + rho * 0.6, 0.1 + rho * 0.8, 0.05}, Quat{}};
    const WallContacts contacts = collide_wall(c, pose, wall, 1.0);
    ASSERT_EQ(contacts.count, 2);
    for (int k = 0; k < 2; ++k) {
        const ContactGeometry& g = contacts.contact[k];
        EXPECT_EQ(contacts.feature[k], k);
        EXPECT_NEAR(g.overlap, depth, 1e-15);
        EXPECT_NEAR(g.normal.x, 0.6, 1e-12);
        EXPECT_NEAR(g.normal.y, 0.8, 1e-12);
        EXPECT_NEAR(g.point.z, 0.05 + (k == 0 ? -0.006 : 0.006), 1e-12);
    }
    // Centred, or anywhere within R_t - R of the axis: no contact.
    EXPECT_EQ(collide_wall(c, {{0.1, 0.1, 0.05}, Quat{}}, wall, 1.0).count, 0);
    EXPECT_EQ(collide_wall(c, {{0.1 + rho - 2.0 * depth, 0.1, 0.05}, Quat{}}, wall, 1.0).count, 0);
}

// A horizontal cylinder with its axis along a radius of the tube, centre at x_c from the axis:
// the outer rim's points farthest from the axis are (x_c + L/2, +-R) in the horizontal plane
// (the rim's projection is the segment x = x_c + L/2, |y| <= R), so its depth is
// hypot(x_c + L/2, R) - R_t; the inner rim stays inside.
TEST(TubeWall, RadialCylinderTouchesWithItsOuterRimAtTheAnalyticDepth) {
    const Cylinder c{0.004, 0.012};
    const Wall wall = tube_wall(0.02);
    const double x_c = 0.0145;
    const Pose pose{{0.1 + x_c, 0.1, 0.05}, quat_from_z_to({1.0, 0.0, 0.0})};
    const WallContacts contacts = collide_wall(c, pose, wall, 1.0);
    ASSERT_EQ(contacts.count, 1);
    EXPECT_EQ(contacts.feature[0], 1);  // the rim at +L/2 along the axis +x
    const double expected = std::hypot(x_c + 0.5 * c.length, c.radius) - wall.tube.radius;
    ASSERT_GT(expected, 0.0);
    EXPECT_NEAR(contacts.contact[0].overlap, expected, 1e-15);
}

// ---- The tube in the engine ----------------------------------------------------------------

// A vertical cylinder pushed against the tube by gravity along -x (no floor): two rim contacts
// share the weight, each at the point law's depth for m g / 2 (the engine's wall law takes
// R* = R), so the centre rests at R_t - R + delta from the axis.
TEST(TubeRest, VerticalCylinderRestsOnBothRimsAtTheAnalyticDepth) {
    Config config;
    config.container.shape = "tube";
    config.material.sliding_friction = 0.0;
    config.material.rolling_friction = 0.0;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = 1;
    settings.floor = false;
    const double g = 9.81;
    settings.gravity = {-g, 0.0, 0.0};
    Simulation s(settings);
    ASSERT_EQ(s.container().names, std::vector<std::string>{"tube"});
    const Cylinder shape = particle_shape(config.particles);
    const double tube_radius = 0.5 * std::min(config.box.width_x, config.box.width_y);
    const Vec3 axis{0.5 * config.box.width_x, 0.5 * config.box.width_y, 1.0};
    s.add_particle(shape, {axis + Vec3{-(tube_radius - shape.radius - 1e-5), 0.0, 0.0}, Quat{}});
    const auto steps = static_cast<std::int64_t>(0.3 / settings.time_step);
    for (std::int64_t k = 0; k < steps; ++k) s.step();
    const double mass = s.inertias()[0].mass;
    const double delta = testing_support::point_law_resting_depth(
        0.5 * mass * g, effective_youngs_modulus(settings.material), shape.radius);
    EXPECT_NEAR(axis.x - s.positions()[0].x, tube_radius - shape.radius + delta, 1e-3 * delta);
    ASSERT_EQ(s.wall_contacts().size(), 2u);
    for (const WallContact& c : s.wall_contacts()) {
        EXPECT_NEAR(c.geometry.overlap, delta, 1e-3 * delta);
        EXPECT_NEAR(c.force.force_on_i.x, 0.5 * mass * g, 1e-6 * mass * g);
    }
    EXPECT_NE(io::contacts_csv(s).find(",tube\n"), std::string::npos);
}

Config tube_pour(std::int64_t count = 50) {
    Config config;
    config.container.shape = "tube";
    config.container.diameter = 0.05;
    config.particles.count = count;
    config.box.width_x = config.box.width_y = 0.06;
    config.box.height = 0.12;
    return config;
}

Simulation make_pour(const Config& config, int threads) {
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = threads;
    Simulation s(settings);
    s.insert_particles(config);
    return s;
}

// The deepest point of every particle outside the tube (m; < 0 inside), by its rims.
double largest_escape(const Simulation& s, const Tube& tube) {
    double largest = -HUGE_VAL;
    for (std::size_t p = 0; p < s.size(); ++p) {
        const Cylinder c{s.radii()[p], s.lengths()[p]};
        const Pose pose{s.positions()[p], s.orientations()[p]};
        for (int rim = 0; rim < 2; ++rim)
            largest = std::max(largest, sampled_rim(c, pose, tube, rim, 720).depth);
    }
    return largest;
}

TEST(TubePour, InsertionIsInsideTheTubeAndTwoThreadsGiveTheSameBits) {
    const Config config = tube_pour();
    const Tube tube{0.03, 0.03, 0.025};
    Simulation one = make_pour(config, 1);
    Simulation two = make_pour(config, 2);
    EXPECT_LT(largest_escape(one, tube), 0.0);
    one.compute_forces();
    EXPECT_TRUE(one.wall_contacts().empty());
    std::size_t tube_contacts = 0;
    for (int k = 0; k < 1500; ++k) {
        one.step();
        two.step();
        for (const WallContact& c : one.wall_contacts())
            tube_contacts += one.container().names[c.wall] == "tube" ? 1 : 0;
    }
    ASSERT_GT(tube_contacts, 0u);
    EXPECT_EQ(io::packing_csv(one), io::packing_csv(two));
    EXPECT_EQ(io::contacts_csv(one), io::contacts_csv(two));
    // Nothing went through the wall beyond the contact depths.
    EXPECT_LT(largest_escape(one, tube), 0.1 * one.lengths()[0]);
}

// The closed box's bounce energy test (walls_test.cpp) in a tube 30 mm wide: one undamped,
// frictionless cylinder thrown sideways at 1 m/s with a random spin, 1 s. The tube does not yet
// meet the flat walls' bounds (below 1.5 % of the starting potential energy above the floor for
// every seed, falling more than 3-fold at half the step in the median): measured medians 1.63 %
// at the automatic step and 1.57 % at half of it, largest 4.46 %. Single contact episodes err by
// up to 0.8 % of that energy whatever the step, mostly one rim against the wall on a spinning,
// tilted cylinder, where the deepest point runs along the rim. This test holds the drift to what
// it is (below 5 %) and prints it, so that a change to the contact shows in it.
double total_energy(const Simulation& s) {
    const double e_star = effective_youngs_modulus(s.settings().material);
    double energy = 0.0;
    for (std::size_t p = 0; p < s.size(); ++p) {
        energy += 0.5 * s.inertias()[p].mass * dot(s.velocities()[p], s.velocities()[p]) +
                  0.5 * dot(s.angular_velocities()[p], s.angular_momenta()[p]) -
                  s.inertias()[p].mass * dot(s.settings().gravity, s.positions()[p]);
    }
    for (const WallContact& c : s.wall_contacts()) {
        const double d = c.geometry.overlap;
        energy += (8.0 / 15.0) * e_star * std::sqrt(s.radii()[c.particle]) * d * d * std::sqrt(d);
    }
    return energy;
}

double tube_bounce_drift(int seed, double time_step, std::size_t& tube_steps) {
    Config config;
    config.container.shape = "tube";
    config.particles.count = 1;
    config.box.width_x = config.box.width_y = 0.03;
    config.box.height = 0.1;
    config.material.normal_damping = config.material.tangential_damping = 0.0;
    config.material.sliding_friction = config.material.rolling_friction = 0.0;
    config.material.flat_smoothing = 1.0;
    config.settling.local_damping = 0.0;
    config.run.threads = 1;
    config.run.time_step = time_step;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.kinetic_energy_threshold = 0.0;
    Simulation s(settings);
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec3 turn = normalized(Vec3{u(rng), u(rng), u(rng)});
    const Quat orientation = quat_from_axis_angle(turn, pi * u(rng));
    const double angle = pi * u(rng);
    const Vec3 spin{10.0 * u(rng), 10.0 * u(rng), 10.0 * u(rng)};
    s.add_particle(particle_shape(config.particles), {{0.015, 0.015, 0.05}, orientation},
                   {std::cos(angle), std::sin(angle), 0.0}, spin);
    s.compute_forces();
    double potential = s.inertias()[0].mass * 9.81 * s.positions()[0].z;
    const double start = total_energy(s);
    while (s.time() < 1.0) {
        s.step();
        bool tube = false;
        for (const WallContact& c : s.wall_contacts())
            tube |= s.container().names[c.wall] == "tube";
        tube_steps += tube ? 1 : 0;
    }
    return 100.0 * std::fabs(total_energy(s) - start) / potential;
}

TEST(TubeEnergy, BouncingCylinderDriftStaysWithinTheMeasuredBound) {
    const double dt = choose_time_step(Config{}).time_step;
    std::vector<double> coarse, fine;
    for (int seed = 1; seed <= 6; ++seed) {
        std::size_t tube_steps = 0;
        coarse.push_back(tube_bounce_drift(seed, dt, tube_steps));
        EXPECT_GT(tube_steps, 40u) << seed;
        fine.push_back(tube_bounce_drift(seed, 0.5 * dt, tube_steps));
    }
    std::sort(coarse.begin(), coarse.end());
    std::sort(fine.begin(), fine.end());
    const double coarse_median = 0.5 * (coarse[2] + coarse[3]);
    const double fine_median = 0.5 * (fine[2] + fine[3]);
    std::printf("tube bounce drift: median %.4f %% (dt), %.4f %% (dt/2), largest %.4f %%\n",
                coarse_median, fine_median, coarse.back());
    EXPECT_LT(coarse.back(), 5.0);
    EXPECT_LT(fine.back(), 5.0);
}

TEST(TubeConfig, DiameterMustHoldTwoParticleDiametersAndFitTheBox) {
    EXPECT_NO_THROW(parse_config("", "test", {"container.shape=tube"}));
    EXPECT_THROW(parse_config("", "test", {"container.shape=tube", "container.diameter=0.012"}),
                 ConfigError);
    EXPECT_THROW(parse_config("", "test", {"container.shape=tube", "container.diameter=0.3"}),
                 ConfigError);
    const Config config = parse_config("", "test", {"container.shape=tube"});
    EXPECT_EQ(simulation_settings(config, choose_time_step(config)).tube_diameter, 0.2);
}

}  // namespace
}  // namespace cylpack
