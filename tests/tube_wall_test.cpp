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
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "io/simulation_config.hpp"
#include "support/energy.hpp"
#include "support/pour.hpp"
#include "support/resting_depth.hpp"
#include "walls/wall.hpp"

namespace cylpack {
namespace {

using testing::make_pour;
using testing::total_energy;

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

// One rim sampled at `samples` angles: its local maxima of the distance outside the tube, deepest
// first, and the highest local minimum (the saddle between two maxima).
struct SampledRim {
    std::vector<double> maxima;  // depths, m, deepest first
    std::vector<Vec3> points;    // of maxima
    double saddle = -HUGE_VAL;   // m
    double deepest() const { return maxima.front(); }
};

SampledRim sampled_rim(const Cylinder& c, const Pose& pose, const Tube& tube, int rim,
                       int samples) {
    const Frame f = frame_of(pose);
    const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * c.length) * f.a;
    std::vector<double> depth(samples);
    std::vector<Vec3> point(samples);
    for (int k = 0; k < samples; ++k) {
        const double t = 2.0 * pi * k / samples;
        point[k] = face + c.radius * (std::cos(t) * f.u + std::sin(t) * f.v);
        depth[k] = outside(tube, point[k]);
    }
    SampledRim result;
    std::vector<std::pair<double, Vec3>> maxima;
    for (int k = 0; k < samples; ++k) {
        const double before = depth[(k + samples - 1) % samples], after = depth[(k + 1) % samples];
        if (depth[k] >= before && depth[k] > after) maxima.push_back({depth[k], point[k]});
        if (depth[k] <= before && depth[k] < after)
            result.saddle = std::max(result.saddle, depth[k]);
    }
    if (maxima.empty()) maxima.push_back({depth[0], point[0]});  // a level rim
    std::sort(maxima.begin(), maxima.end(),
              [](const auto& x, const auto& y) { return x.first > y.first; });
    for (const auto& [d, p] : maxima) {
        result.maxima.push_back(d);
        result.points.push_back(p);
    }
    return result;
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
    int touching = 0, separated = 0, two_maxima = 0, unresolved = 0, flat_maxima = 0;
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
            const SampledRim reference = sampled_rim(c, pose, wall.tube, rim, 200000);
            const TubeRimContacts hits = collide_tube_rim(c, pose, wall.tube, rim);
            int expected = 0;
            for (double d : reference.maxima) expected += d > 0.0 ? 1 : 0;
            // Touching exactly where the rim reaches out (sampling can fall 1e-9 R short).
            if (std::fabs(reference.deepest()) > 1e-9 * c.radius) {
                ASSERT_EQ(hits.count > 0, reference.deepest() > 0.0)
                    << k << " rim " << rim << " sampled depth " << reference.deepest();
            }
            if (hits.count != expected) {
                // Only two maxima too close to tell apart: the second barely rises above the
                // saddle between them.
                ++unresolved;
                EXPECT_EQ(expected, 2) << k << " rim " << rim;
                if (expected == 2) {
                    EXPECT_LT(reference.maxima[1] - reference.saddle, 1e-6 * c.radius)
                        << k << " rim " << rim;
                }
            }
            for (int m = 0; m < hits.count; ++m) {
                const ContactGeometry& g = hits.contact[m];
                deepest_contact = std::max(deepest_contact, g.overlap);
                if (m < static_cast<int>(reference.maxima.size())) {
                    EXPECT_NEAR(g.overlap, reference.maxima[m], 1e-9 * c.radius)
                        << k << " rim " << rim << " maximum " << m;
                }
                // The point lies overlap / 2 inside the deepest point along the radial normal,
                // a point of the rim.
                const Vec3 deepest = g.point + (0.5 * g.overlap) * g.normal;
                const Frame f = frame_of(pose);
                const Vec3 face = pose.position + ((rim == 0 ? -0.5 : 0.5) * c.length) * f.a;
                EXPECT_NEAR(norm(deepest - face), c.radius, 1e-12) << k << " rim " << rim;
                EXPECT_NEAR(dot(deepest - face, f.a), 0.0, 1e-12) << k << " rim " << rim;
                EXPECT_NEAR(outside(wall.tube, deepest), g.overlap, 1e-15) << k << " rim " << rim;
                const Vec3 radial = normalized(Vec3{deepest.x - 0.1, deepest.y - 0.1, 0.0});
                EXPECT_NEAR(dot(g.normal, radial), 1.0, 1e-12);
                EXPECT_EQ(g.scenario, Scenario::edge_plane);
                if (m < static_cast<int>(reference.points.size()) &&
                    norm(deepest - reference.points[m]) > 1e-4 * c.radius)
                    ++flat_maxima;  // a maximum so flat that 1e-9 R of depth spans 1e-4 R
            }
            if (hits.count == 2) {
                ++two_maxima;
                if (reference.saddle > 1e-9 * c.radius) {
                    EXPECT_TRUE(hits.saddle.touching) << k << " rim " << rim;
                    EXPECT_NEAR(hits.saddle.overlap, reference.saddle, 1e-9 * c.radius) << k;
                } else if (reference.saddle < -1e-9 * c.radius) {
                    EXPECT_FALSE(hits.saddle.touching) << k << " rim " << rim;
                }
            }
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
    EXPECT_GT(two_maxima, 5);
    EXPECT_LE(unresolved, 2);
    std::printf(
        "%d touching, %d separated; %d rims with two maxima outside the tube, %d with two "
        "maxima too close to resolve, %d points on a flat maximum\n",
        touching, separated, two_maxima, unresolved, flat_maxima);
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
        EXPECT_EQ(contacts.feature[k], 2 * k);  // the deepest maximum of rim k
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
// the outer rim's projection is the segment x = x_c + L/2, |y| <= R, whose points farthest from
// the axis are its two ends, at the depth hypot(x_c + L/2, R) - R_t: two contacts (features 2 and
// 3), with the saddle between them at the segment's middle, x_c + L/2 - R_t deep. The inner rim
// stays inside.
TEST(TubeWall, FaceTurnedTowardsTheWallTouchesAtBothEndsWithTheSaddleBetween) {
    const Cylinder c{0.004, 0.012};
    const Wall wall = tube_wall(0.02);
    const double x_c = 0.0145;
    const Pose pose{{0.1 + x_c, 0.1, 0.05}, quat_from_z_to({1.0, 0.0, 0.0})};
    const WallContacts contacts = collide_wall(c, pose, wall, 1.0);
    ASSERT_EQ(contacts.count, 2);
    const double expected = std::hypot(x_c + 0.5 * c.length, c.radius) - wall.tube.radius;
    ASSERT_GT(expected, 0.0);
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(contacts.feature[k], 2 + k);
        EXPECT_NEAR(contacts.contact[k].overlap, expected, 1e-15);
        const Vec3 deepest = contacts.contact[k].point +
                             (0.5 * contacts.contact[k].overlap) * contacts.contact[k].normal;
        EXPECT_NEAR(std::fabs(deepest.y - 0.1), c.radius, 1e-12);  // an end of the segment
    }
    EXPECT_FALSE(contacts.saddle[0].touching);
    ASSERT_TRUE(contacts.saddle[1].touching);
    EXPECT_NEAR(contacts.saddle[1].overlap, x_c + 0.5 * c.length - wall.tube.radius, 1e-15);
    EXPECT_NEAR(contacts.saddle[1].normal.x, 1.0, 1e-15);
}

// The energy of a rim is continuous in the pose where its second maximum appears: turning that
// face through the angles where the rim's projection changes from one maximum to two, the sum
// U(d_1) + U(d_2) - U(d_s) over the rim changes by no more than its smooth variation. Measured:
// the largest change per step is 0.03 % of the largest energy; without the saddle's term it is
// 37 %, where the second maximum appears outside the tube.
TEST(TubeWall, RimEnergyIsContinuousWhereASecondMaximumAppears) {
    const Cylinder c{0.004, 0.012};
    const Wall wall = tube_wall(0.02);
    const double x_c = 0.0145;
    const auto energy = [&](double tilt, double turn) {
        const Quat q = quat_from_axis_angle({0.0, 0.0, 1.0}, turn) *
                       quat_from_axis_angle({0.0, 1.0, 0.0}, 0.5 * pi - tilt);
        const WallContacts w = collide_wall(c, {{0.1 + x_c, 0.1, 0.05}, q}, wall, 1.0);
        double e = 0.0;
        for (int k = 0; k < w.count; ++k) {
            const double d = w.contact[k].overlap;
            e += d * d * std::sqrt(d);
            if (w.saddle[k].touching) {
                const double s = w.saddle[k].overlap;
                e -= s * s * std::sqrt(s);
            }
        }
        return e;
    };
    int counts_changed = 0;
    int last_count = -1;
    const int steps = 4000;
    double largest_jump = 0.0, scale = 0.0;
    for (const double turn : {0.0, 0.05, 0.2}) {
        double previous = energy(0.0, turn);
        for (int k = 1; k <= steps; ++k) {
            const double tilt = 0.6 * k / steps;
            const double e = energy(tilt, turn);
            const Quat q = quat_from_axis_angle({0.0, 0.0, 1.0}, turn) *
                           quat_from_axis_angle({0.0, 1.0, 0.0}, 0.5 * pi - tilt);
            const int count = collide_wall(c, {{0.1 + x_c, 0.1, 0.05}, q}, wall, 1.0).count;
            if (last_count >= 0 && count != last_count) ++counts_changed;
            last_count = count;
            largest_jump = std::max(largest_jump, std::fabs(e - previous));
            scale = std::max(scale, e);
            previous = e;
        }
    }
    EXPECT_GT(counts_changed, 0);
    // Steps of 1.5e-4 rad: a smooth energy changes by a small part of itself per step.
    EXPECT_LT(largest_jump, 0.01 * scale);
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

// The deepest point of every particle outside the tube (m; < 0 inside), by its rims.
double largest_escape(const Simulation& s, const Tube& tube) {
    double largest = -HUGE_VAL;
    for (std::size_t p = 0; p < s.size(); ++p) {
        const Cylinder c{s.radii()[p], s.lengths()[p]};
        const Pose pose{s.positions()[p], s.orientations()[p]};
        for (int rim = 0; rim < 2; ++rim)
            largest = std::max(largest, sampled_rim(c, pose, tube, rim, 720).deepest());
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

// Stopped while particles touch the tube, written to a checkpoint's bytes, read back and restored
// on another thread count: the rest of the run is the same bits as the uninterrupted one.
TEST(TubePour, ResumeThroughACheckpointIsBitIdentical) {
    Config config = tube_pour();
    config.run.max_steps = 2400;
    Simulation whole = make_pour(config, 1);
    whole.run();
    Config first_part = config;
    first_part.run.max_steps = 1200;
    Simulation first = make_pour(first_part, 2);
    first.run();
    std::size_t tube_contacts = 0;
    for (const WallContact& c : first.wall_contacts())
        tube_contacts += first.container().names[c.wall] == "tube" ? 1 : 0;
    ASSERT_GT(tube_contacts, 0u);
    const std::string bytes = io::serialize_checkpoint({to_toml(config), 1.0, first.state()});
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = 1;
    Simulation resumed(settings);
    resumed.restore(io::parse_checkpoint(bytes, "memory").state);
    resumed.run();
    EXPECT_EQ(resumed.step_count(), 2400);
    EXPECT_EQ(io::packing_csv(whole), io::packing_csv(resumed));
    EXPECT_EQ(io::contacts_csv(whole), io::contacts_csv(resumed));
}

// The closed box's bounce energy test (walls_test.cpp) in a tube 30 mm wide: one undamped,
// frictionless cylinder thrown sideways at 1 m/s with a random spin, 1 s, six seeds: the drift
// below 1.5 % of the starting potential energy above the floor for every seed. Measured: medians
// 0.19 % at the automatic step and 0.18 % at half of it, largest 0.53 %. The totals are sums of
// ~50 contact episodes' errors of either sign on chaotic paths, so their median does not fall
// with the step as cleanly as the closed box's did; each episode's does, which is what the
// integrator's order says: the mean |change of the energy| over a contact episode (from the first
// touching step to the first free one) falls 5-fold at half the step (0.071 % over 321 episodes,
// 0.014 % over 337). Before the saddle term (walls/tube_wall.hpp), with one contact at each rim's
// deepest point, the episodes where that point changed ends erred by up to 0.8 % whatever the
// step, and the drift reached 4.5 %.
struct BounceError {
    double drift = 0.0;        // |E(1 s) - E(0)|, % of the potential energy above the floor
    double episode_sum = 0.0;  // sum over contact episodes of |their change of E|, same unit
    int episodes = 0;
    std::size_t tube_steps = 0;  // steps touching the tube
};

BounceError tube_bounce(int seed, double time_step) {
    const std::unique_ptr<Simulation> thrown =
        testing::thrown_cylinder(testing::thrown_cylinder_config("tube", time_step), seed);
    Simulation& s = *thrown;
    const double potential = s.inertias()[0].mass * 9.81 * s.positions()[0].z;
    const double start = total_energy(s);
    BounceError result;
    double before = start;
    bool in_contact = false;
    while (s.time() < 1.0) {
        s.step();
        bool tube = false;
        for (const WallContact& c : s.wall_contacts())
            tube |= s.container().names[c.wall] == "tube";
        result.tube_steps += tube ? 1 : 0;
        if (!s.wall_contacts().empty()) {
            in_contact = true;
        } else if (in_contact) {
            const double e = total_energy(s);
            result.episode_sum += 100.0 * std::fabs(e - before) / potential;
            ++result.episodes;
            before = e;
            in_contact = false;
        }
    }
    result.drift = 100.0 * std::fabs(total_energy(s) - start) / potential;
    return result;
}

TEST(TubeEnergy, BouncingCylinderInATubeKeepsItsEnergy) {
    const double dt = choose_time_step(Config{}).time_step;
    std::vector<double> coarse, fine;
    double coarse_sum = 0.0, fine_sum = 0.0;
    int coarse_episodes = 0, fine_episodes = 0;
    for (int seed = 1; seed <= 6; ++seed) {
        const BounceError a = tube_bounce(seed, dt);
        const BounceError b = tube_bounce(seed, 0.5 * dt);
        EXPECT_GT(a.tube_steps, 40u) << seed;  // several impacts on the tube of ~15 steps
        coarse.push_back(a.drift);
        fine.push_back(b.drift);
        coarse_sum += a.episode_sum;
        fine_sum += b.episode_sum;
        coarse_episodes += a.episodes;
        fine_episodes += b.episodes;
    }
    std::sort(coarse.begin(), coarse.end());
    std::sort(fine.begin(), fine.end());
    const double coarse_episode = coarse_sum / coarse_episodes;
    const double fine_episode = fine_sum / fine_episodes;
    std::printf(
        "tube bounce drift: median %.4f %% (dt), %.4f %% (dt/2), largest %.4f %%; mean "
        "|change| per contact episode %.5f %% (%d episodes), %.5f %% (%d)\n",
        0.5 * (coarse[2] + coarse[3]), 0.5 * (fine[2] + fine[3]), coarse.back(), coarse_episode,
        coarse_episodes, fine_episode, fine_episodes);
    EXPECT_LT(coarse.back(), 1.5);
    EXPECT_LT(fine.back(), 1.5);
    EXPECT_GT(coarse_episode / fine_episode, 3.0) << coarse_episode << " " << fine_episode;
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
