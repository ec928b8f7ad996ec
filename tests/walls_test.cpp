// Container walls (src/walls/): the walls of each shape, rest against a side wall and in a corner
// of a closed box against the analytic depth, the closed-box pour's insertion, thread-count and
// resume bits, and the energy of an undamped frictionless cylinder bouncing in a closed box.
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
#include "walls/container.hpp"

namespace cylpack {
namespace {

using testing::make_pour;
using testing::total_energy;

constexpr double pi = std::numbers::pi;

std::size_t wall_index(const Simulation& s, const std::string& name) {
    const std::vector<std::string>& names = s.container().names;
    const auto at = std::find(names.begin(), names.end(), name);
    EXPECT_NE(at, names.end()) << name;
    return static_cast<std::size_t>(at - names.begin());
}

// ---- The walls of each shape ----------------------------------------------------------------

TEST(Container, PeriodicBoxHasTheFloorAloneAndBoxFourSideWallsMore) {
    const Vec3 low{0.0, 0.0, 0.0}, high{0.2, 0.1, 2.0};
    const Container periodic = make_container(ContainerShape::periodic_box, low, high);
    ASSERT_EQ(periodic.names, std::vector<std::string>{"floor"});
    const Container box = make_container(ContainerShape::box, low, high);
    ASSERT_EQ(box.names, (std::vector<std::string>{"floor", "x0", "x1", "y0", "y1"}));
    // Each wall's plane passes through its face of the box with the normal into the box.
    const Vec3 inside{0.1, 0.05, 1.0};
    const double expected_distance[] = {1.0, 0.1, 0.1, 0.05, 0.05};
    for (std::size_t k = 0; k < box.walls.size(); ++k) {
        const Plane& plane = box.walls[k].plane;
        EXPECT_DOUBLE_EQ(norm(plane.normal), 1.0);
        EXPECT_DOUBLE_EQ(dot(inside - plane.point, plane.normal), expected_distance[k])
            << box.names[k];
    }
    EXPECT_TRUE(make_container(ContainerShape::box, low, high, false).names.front() == "x0");
    EXPECT_TRUE(container_is_periodic(ContainerShape::periodic_box));
    EXPECT_FALSE(container_is_periodic(ContainerShape::box));
}

TEST(Container, ConfigChoicesAreTheShapeNames) {
    const KeyDescriptor* key = find_config_key("container.shape");
    ASSERT_NE(key, nullptr);
    ASSERT_FALSE(key->choices.empty());
    for (std::string_view choice : key->choices) {
        const auto shape = container_shape_from_name(choice);
        ASSERT_TRUE(shape.has_value()) << choice;
        EXPECT_EQ(container_shape_name(*shape), choice);
    }
    EXPECT_EQ(Config{}.container.shape, "periodic_box");
    EXPECT_FALSE(container_shape_from_name("cube").has_value());
}

TEST(Container, SetTakesABareWordAndRefusesAnUnknownShape) {
    EXPECT_EQ(parse_config("", "test", {"container.shape=box"}).container.shape, "box");
    EXPECT_EQ(parse_config("[container]\nshape = \"box\"\n", "test").container.shape, "box");
    try {
        parse_config("", "test", {"container.shape=cube"});
        ADD_FAILURE() << "cube was accepted";
    } catch (const ConfigError& error) {
        EXPECT_NE(std::string(error.what()).find("container.shape"), std::string::npos)
            << error.what();
    }
}

TEST(Container, ClosedBoxIsNotPeriodic) {
    Config config;
    config.container.shape = "box";
    const SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    EXPECT_EQ(settings.container, ContainerShape::box);
    const Simulation simulation(settings);
    EXPECT_FALSE(simulation.settings().box.periodic_x);
    EXPECT_FALSE(simulation.settings().box.periodic_y);
    EXPECT_EQ(simulation.container().walls.size(), 5u);
}

// ---- Rest against a side wall and in a corner -----------------------------------------------
// Gravity turned towards a wall makes it the floor: the cylinder must come to rest at the depth
// the floor tests derive (support/resting_depth.hpp, independent of the engine), and the wall's
// normal force must carry the weight. Frictionless, so that no tangential force shares the
// load where several walls touch (a frictional corner is statically indeterminate).

SimulationSettings sideways_settings(double kappa, Vec3 gravity) {
    Config config;
    config.container.shape = "box";
    config.material.flat_smoothing = kappa;
    config.material.sliding_friction = 0.0;
    config.material.rolling_friction = 0.0;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = 1;
    settings.gravity = gravity;
    settings.floor = false;
    return settings;
}

Cylinder table2_shape() {
    return particle_shape(Config{}.particles);
}

// The depth of the cylinder below a wall that carries the weight w: the point law's for
// kappa = 0, the smoothed contact's fixed point otherwise (width 2R on a face, L on the band).
double rest_depth(const SimulationSettings& settings, double weight, const Cylinder& shape,
                  bool face) {
    const double e_star = effective_youngs_modulus(settings.material);
    return testing_support::resting_depth_of_the_cylinder(weight, e_star, shape.radius,
                                                          settings.flat_smoothing,
                                                          face ? 2.0 * shape.radius : shape.length);
}

void run_for(Simulation& s, double seconds) {
    const auto steps = static_cast<std::int64_t>(seconds / s.settings().time_step);
    for (std::int64_t k = 0; k < steps; ++k) s.step();
}

struct SideWall {
    const char* name;
    Vec3 normal;  // into the box
};

TEST(WallRest, CylinderRestsAgainstEachSideWallAtTheAnalyticDepth) {
    const SideWall walls[] = {
        {"x0", {1, 0, 0}}, {"x1", {-1, 0, 0}}, {"y0", {0, 1, 0}}, {"y1", {0, -1, 0}}};
    const Cylinder shape = table2_shape();
    for (const double kappa : {0.0, 1.0}) {
        for (const SideWall& wall : walls) {
            for (const bool face : {true, false}) {
                const double g = 9.81;
                const SimulationSettings settings = sideways_settings(kappa, -g * wall.normal);
                Simulation s(settings);
                // Face on the wall: the axis along the wall's normal; band: the axis along z.
                const Quat orientation =
                    face ? quat_from_z_to(wall.normal) : Quat{1.0, 0.0, 0.0, 0.0};
                const double reach = face ? 0.5 * shape.length : shape.radius;
                const Vec3 middle{0.1, 0.1, 1.0};
                const Vec3 surface = middle - 0.1 * wall.normal;  // a point of the wall
                s.add_particle(shape, {surface + (reach + 1e-5) * wall.normal, orientation});
                run_for(s, 0.3);
                const double mass = s.inertias()[0].mass;
                const double delta = rest_depth(settings, mass * g, shape, face);
                const std::string what = std::string(wall.name) + (face ? " face" : " band") +
                                         " kappa " + std::to_string(kappa);
                EXPECT_NEAR(dot(s.positions()[0] - surface, wall.normal), reach - delta,
                            1e-3 * delta)
                    << what;
                ASSERT_EQ(s.wall_contacts().size(), 1u) << what;
                const WallContact& c = s.wall_contacts()[0];
                EXPECT_EQ(c.wall, static_cast<std::int32_t>(wall_index(s, wall.name))) << what;
                EXPECT_EQ(c.geometry.scenario, face ? Scenario::face_plane : Scenario::band_plane)
                    << what;
                EXPECT_NEAR(dot(c.geometry.normal, -1.0 * wall.normal), 1.0, 1e-12) << what;
                EXPECT_NEAR(dot(c.force.force_on_i, wall.normal), mass * g, 1e-6 * mass * g)
                    << what;
            }
        }
    }
}

// The corner x = y = 0 of a closed box on the floor, gravity (-g, -g, -g): the cylinder, axis
// vertical, rests on its face on the floor and on its band against x0 and y0, three contacts at
// once, each carrying m g along its normal at its own analytic depth.
TEST(WallRest, CylinderInACornerRestsOnThreeWallsAtOnce) {
    const Cylinder shape = table2_shape();
    for (const double kappa : {0.0, 1.0}) {
        const double g = 9.81;
        SimulationSettings settings = sideways_settings(kappa, {-g, -g, -g});
        settings.floor = true;
        Simulation s(settings);
        s.add_particle(shape,
                       {{shape.radius + 1e-5, shape.radius + 1e-5, 0.5 * shape.length + 1e-5},
                        Quat{1.0, 0.0, 0.0, 0.0}});
        run_for(s, 0.3);
        const double mass = s.inertias()[0].mass;
        const double face_depth = rest_depth(settings, mass * g, shape, true);
        const double band_depth = rest_depth(settings, mass * g, shape, false);
        const Vec3 x = s.positions()[0];
        EXPECT_NEAR(x.z, 0.5 * shape.length - face_depth, 1e-3 * face_depth) << kappa;
        EXPECT_NEAR(x.x, shape.radius - band_depth, 1e-3 * band_depth) << kappa;
        EXPECT_NEAR(x.y, shape.radius - band_depth, 1e-3 * band_depth) << kappa;
        ASSERT_EQ(s.wall_contacts().size(), 3u) << kappa;
        const char* names[] = {"floor", "x0", "y0"};
        for (int k = 0; k < 3; ++k) {
            const WallContact& c = s.wall_contacts()[k];
            EXPECT_EQ(c.particle, 0);
            EXPECT_EQ(s.container().names[c.wall], names[k]);
            EXPECT_EQ(c.geometry.scenario, k == 0 ? Scenario::face_plane : Scenario::band_plane);
            EXPECT_NEAR(norm(c.force.force_on_i), mass * g, 1e-6 * mass * g) << names[k];
        }
        // The contacts.csv rows name their walls.
        const std::string csv = io::contacts_csv(s);
        for (const char* name : names)
            EXPECT_NE(csv.find(std::string(",") + name + "\n"), std::string::npos) << csv;
    }
}

// ---- A small pour in a closed box -----------------------------------------------------------

Config closed_box_pour(std::int64_t count = 50) {
    Config config;
    config.container.shape = "box";
    config.particles.count = count;
    config.box.width_x = config.box.width_y = 0.05;
    config.box.height = 0.1;
    return config;
}

std::size_t side_wall_contacts(const Simulation& s) {
    std::size_t count = 0;
    for (const WallContact& c : s.wall_contacts())
        count += s.container().names[c.wall] != "floor" ? 1 : 0;
    return count;
}

// Inserted up to the walls and touching none: every particle inside the box, none touching a
// wall by the exact contact, and some closer to a side wall than their bounding radius (a
// bounding-sphere rule would leave that band empty).
TEST(ClosedBoxPour, InsertionFillsTheBoxWithoutTouchingAWall) {
    const Config config = closed_box_pour(60);
    Simulation s = make_pour(config, 1);
    s.compute_forces();
    EXPECT_TRUE(s.wall_contacts().empty());
    const double r = bounding_radius(particle_shape(config.particles));
    int near_side = 0;
    for (const Vec3& x : s.positions()) {
        EXPECT_GT(x.x, 0.0);
        EXPECT_LT(x.x, config.box.width_x);
        EXPECT_GT(x.y, 0.0);
        EXPECT_LT(x.y, config.box.width_y);
        const double side =
            std::min({x.x, x.y, config.box.width_x - x.x, config.box.width_y - x.y});
        near_side += side < r ? 1 : 0;
    }
    EXPECT_GT(near_side, 0);
}

TEST(ClosedBoxPour, OneAndTwoThreadsGiveIdenticalBits) {
    const Config config = closed_box_pour();
    Simulation one = make_pour(config, 1);
    Simulation two = make_pour(config, 2);
    std::size_t side_contacts = 0;
    for (int k = 0; k < 1500; ++k) {
        one.step();
        two.step();
        side_contacts += side_wall_contacts(one);
    }
    ASSERT_GT(side_contacts, 0u);
    EXPECT_EQ(io::packing_csv(one), io::packing_csv(two));
    EXPECT_EQ(io::contacts_csv(one), io::contacts_csv(two));
    // No particle left the box.
    for (const Vec3& x : one.positions()) {
        EXPECT_GT(x.x, 0.0);
        EXPECT_LT(x.x, config.box.width_x);
        EXPECT_GT(x.y, 0.0);
        EXPECT_LT(x.y, config.box.width_y);
    }
}

// Stopped while particles touch the side walls, written to a checkpoint's bytes, read back and
// restored: the rest of the run is the same bits as the uninterrupted one.
TEST(ClosedBoxPour, ResumeThroughACheckpointIsBitIdentical) {
    Config config = closed_box_pour();
    config.run.max_steps = 2400;
    Simulation whole = make_pour(config, 1);
    whole.run();

    Config first_part = config;
    first_part.run.max_steps = 1200;
    Simulation first = make_pour(first_part, 2);
    first.run();
    ASSERT_GT(side_wall_contacts(first), 0u);
    const std::string bytes = io::serialize_checkpoint({to_toml(config), 1.0, first.state()});
    const io::Checkpoint loaded = io::parse_checkpoint(bytes, "memory");
    ASSERT_EQ(loaded.state.wall_contacts.size(), first.wall_contacts().size());
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.threads = 1;
    Simulation resumed(settings);
    resumed.restore(loaded.state);
    resumed.run();
    EXPECT_EQ(resumed.step_count(), 2400);
    EXPECT_EQ(io::packing_csv(whole), io::packing_csv(resumed));
    EXPECT_EQ(io::contacts_csv(whole), io::contacts_csv(resumed));
}

TEST(ClosedBoxPour, RestoreRefusesAWallContactOfAnUnknownWall) {
    Simulation s = make_pour(closed_box_pour(), 1);
    for (int k = 0; k < 10; ++k) s.step();
    SimulationState state = s.state();
    WallContact bad;
    bad.particle = 0;
    bad.wall = 5;  // the box has walls 0..4
    state.wall_contacts.insert(state.wall_contacts.begin(), bad);
    Simulation other(s.settings());
    try {
        other.restore(state);
        ADD_FAILURE() << "restored";
    } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("wall 5"), std::string::npos) << error.what();
    }
    EXPECT_EQ(other.size(), 0u);
}

// ---- Energy in a closed box -----------------------------------------------------------------
// energy_test.cpp's bouncing cylinder (one L/D = 1 cylinder, undamped and frictionless, energy-
// consistent contact, 1 s) in a closed box 30 mm wide, thrown sideways at 1 m/s so that it hits
// the side walls as well as the floor: the same bounds, the drift below 1.5 % of the starting
// potential energy above the floor for every seed, and falling more than 3-fold in the median
// at half the step.
double closed_box_bounce_drift(int seed, double time_step, std::size_t& side_steps) {
    const std::unique_ptr<Simulation> made =
        testing::thrown_cylinder(testing::thrown_cylinder_config("box", time_step), seed);
    Simulation& thrown = *made;
    double potential = 0.0;
    for (std::size_t p = 0; p < thrown.size(); ++p)
        potential += thrown.inertias()[p].mass * 9.81 * thrown.positions()[p].z;
    const double start = total_energy(thrown);
    while (thrown.time() < 1.0) {
        thrown.step();
        side_steps += side_wall_contacts(thrown) > 0 ? 1 : 0;
    }
    return 100.0 * std::fabs(total_energy(thrown) - start) / potential;
}

TEST(WallEnergy, BouncingCylinderInAClosedBoxKeepsItsEnergy) {
    const double dt = choose_time_step(Config{}).time_step;
    std::vector<double> coarse, fine;
    for (int seed = 1; seed <= 6; ++seed) {
        std::size_t side_steps = 0;
        coarse.push_back(closed_box_bounce_drift(seed, dt, side_steps));
        EXPECT_GT(side_steps, 40u) << seed;  // several side-wall impacts of ~15 steps
        fine.push_back(closed_box_bounce_drift(seed, 0.5 * dt, side_steps));
    }
    std::sort(coarse.begin(), coarse.end());
    std::sort(fine.begin(), fine.end());
    const double coarse_median = 0.5 * (coarse[2] + coarse[3]);
    const double fine_median = 0.5 * (fine[2] + fine[3]);
    std::printf("closed-box bounce drift: median %.4f %% (dt), %.4f %% (dt/2), largest %.4f %%\n",
                coarse_median, fine_median, coarse.back());
    EXPECT_LT(coarse.back(), 1.5);
    EXPECT_GT(coarse_median / fine_median, 3.0) << coarse_median << " " << fine_median;
}

}  // namespace
}  // namespace cylpack
