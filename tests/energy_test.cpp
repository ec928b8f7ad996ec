// The engine as a whole against energy conservation with the energy-consistent contact
// (material.flat_smoothing = 1): undamped, frictionless collisions and pours keep kinetic
// (translation and rotation with the full inertia) + gravity + Hertz elastic energy to the
// integrator's O(dt^2); damped beds of every shape family come to rest.
#include "support/energy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"
#include "model/hertz_mindlin.hpp"

namespace cylpack {
namespace {

using testing::total_energy;

Material conservative_material() {
    return {1e7, 0.3, 2500, 0.0, 0.0, 0.0, 0.0};
}

// Free collisions of two L/D = 1 cylinders at 2 m/s, random orientations, spins and offsets: the
// energy after the contact against before, for the automatic step of a 2 m pour and half of it.
// Velocity Verlet's error is O(dt^2) for a C^1 potential, so the mean error falls ~4-fold (it
// stays where a potential has kinks).
double mean_collision_error(double time_step, int collisions) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto unit = [&] {
        Vec3 v;
        do v = {u(rng), u(rng), u(rng)};
        while (norm(v) > 1.0 || norm(v) < 0.1);
        return normalized(v);
    };
    const Cylinder shape{0.005, 0.01};
    double sum = 0.0;
    int done = 0;
    for (int k = 0; k < collisions; ++k) {
        SimulationSettings settings;
        settings.material = conservative_material();
        settings.gravity = {};
        settings.floor = false;
        settings.box.high = {1, 1, 1};
        settings.time_step = time_step;
        settings.local_damping = 0.0;
        settings.kinetic_energy_threshold = 0.0;
        settings.max_time = 1e9;
        settings.flat_smoothing = 1.0;
        Simulation s(settings);
        const double reach = 2.0 * bounding_radius(shape);
        const Vec3 direction = unit();
        const Vec3 lateral = reject(unit(), direction) * (0.5 * reach * std::fabs(u(rng)));
        const Quat qi = normalized(Quat{u(rng), u(rng), u(rng), u(rng)});
        const Quat qj = normalized(Quat{u(rng), u(rng), u(rng), u(rng)});
        const Vec3 wi = 30.0 * u(rng) * unit(), wj = 30.0 * u(rng) * unit();
        const Vec3 centre{0.5, 0.5, 0.5};
        s.add_particle(shape, {centre - 0.6 * reach * direction, qi}, 1.0 * direction, wi);
        s.add_particle(shape, {centre + 0.6 * reach * direction + lateral, qj}, -1.0 * direction,
                       wj);
        s.compute_forces();
        const double before = total_energy(s);
        bool touched = false;
        for (int step = 0; step < 20000; ++step) {
            s.step();
            if (!s.pair_contacts().empty())
                touched = true;
            else if (touched)
                break;
        }
        if (!touched) continue;
        sum += std::fabs(total_energy(s) - before) / before;
        ++done;
    }
    EXPECT_GT(done, collisions / 2);
    return sum / done;
}

TEST(EnergyConservation, SingleCollisionsErrIsSecondOrderInTheStep) {
    const double coarse = mean_collision_error(8.65e-5, 120);
    const double fine = mean_collision_error(4.325e-5, 120);
    EXPECT_LT(coarse, 5e-3);                                 // measured 2.2e-3
    EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine;  // measured 4.8
}

// Undamped, frictionless, without local damping, with the energy-consistent contact, one thread.
Config conservative_config(int count, double aspect_ratio, double width, double height, int seed,
                           double time_step) {
    Config config;
    config.particles.count = count;
    config.particles.aspect_ratio = aspect_ratio;
    config.box.width_x = config.box.width_y = width;
    config.box.height = height;
    config.material.normal_damping = config.material.tangential_damping = 0.0;
    config.material.sliding_friction = config.material.rolling_friction = 0.0;
    config.material.flat_smoothing = 1.0;
    config.settling.local_damping = 0.0;
    config.run.seed = seed;
    config.run.threads = 1;
    config.run.time_step = time_step;
    return config;
}

Config pour_config(double aspect_ratio, int seed, double time_step) {
    return conservative_config(150, aspect_ratio, 0.05, 0.25, seed, time_step);
}

// A simulation of config without the settling stop, inserted, its forces computed at t = 0.
std::unique_ptr<Simulation> started(const Config& config) {
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.kinetic_energy_threshold = 0.0;
    auto s = std::make_unique<Simulation>(settings);
    s->insert_particles(insertion_settings(config));
    s->compute_forces();
    return s;
}

// Gravity's potential energy above the floor (J): the drift's unit in the measure.
double potential_above_floor(const Simulation& s) {
    double potential = 0.0;
    for (std::size_t p = 0; p < s.size(); ++p)
        potential += s.inertias()[p].mass * 9.81 * s.positions()[p].z;
    return potential;
}

// The drift of the total energy over a pour, in % of the starting potential energy above the
// floor (the measure): 150 cylinders falling 0.25 m into a 50 mm box, undamped and
// frictionless, for 0.35 s (~100 collision times of the Hertz contact, ~1e4 contact-steps).
double pour_drift(double aspect_ratio, int seed, double time_step) {
    const Config config = pour_config(aspect_ratio, seed, time_step);
    const auto s = started(config);
    const double potential = potential_above_floor(*s);
    const double start = total_energy(*s);
    std::int64_t contact_steps = 0;
    while (s->time() < 0.35) {
        s->step();
        contact_steps += static_cast<std::int64_t>(s->pair_contacts().size());
    }
    EXPECT_GT(contact_steps, 10000);
    return 100.0 * (total_energy(*s) - start) / potential;
}

// Before the energy-consistent contact this pour gained 42 % (L/D 1) and 49 % (L/D 0.25) of its
// potential energy by 0.35 s. Now it stays within 1 % at the automatic step for every seed and
// within 0.35 % at half of it (|drift| measured here, seeds 21 / 22 / 23: 0.60 / 0.06 / 0.34 % and
// 0.22 / 0.004 / 0.16 % at L/D 1; 0.22 / 0.08 / 0.07 % and 0.05 / 0.06 / 0.02 % at L/D 0.25).
// It does not fall 4-fold with the step as single collisions do
// (SingleCollisionsErrIsSecondOrderInTheStep): where the minimiser moves between two minima of
// the directional overlap the potential is continuous but has a concave kink, which velocity
// Verlet crosses with an O(dt) error of either sign, and a pour crosses many
// (docs/contact_point.md, "What is not yet smooth").
TEST(EnergyConservation, UndampedPoursKeepTheirEnergy) {
    for (const double aspect_ratio : {1.0, 0.25}) {
        const double dt = choose_time_step(pour_config(aspect_ratio, 21, 0.0)).time_step;
        for (int k = 0; k < 3; ++k) {
            EXPECT_LT(std::fabs(pour_drift(aspect_ratio, 21 + k, dt)), 1.0)
                << "L/D " << aspect_ratio << " seed " << 21 + k;
            EXPECT_LT(std::fabs(pour_drift(aspect_ratio, 21 + k, 0.5 * dt)), 0.35)
                << "L/D " << aspect_ratio << " seed " << 21 + k;
        }
    }
}

// With the contact damping on (Table 2: mu_n = mu_t = 0.3, friction on) the same pour may only
// lose energy: the total never rises above its start by more than the undamped pours' band at
// this step (1.5 % of the starting potential energy), checked at every step.
TEST(EnergyConservation, DampedPourNeverGainsBeyondTheUndampedBand) {
    Config config = pour_config(1.0, 21, 0.0);
    config.material = MaterialConfig{};
    config.material.flat_smoothing = 1.0;
    const auto s = started(config);
    const double potential = potential_above_floor(*s);
    const double start = total_energy(*s);
    double highest = -HUGE_VAL;
    while (s->time() < 0.35) {
        s->step();
        highest = std::max(highest, 100.0 * (total_energy(*s) - start) / potential);
    }
    EXPECT_LT(highest, 1.5);
    EXPECT_LT(100.0 * (total_energy(*s) - start) / potential, -50.0);  // the damping did act
}

// A dense cluster without gravity or floor: 36 cylinders of L/D 0.5 or 2 inserted at random in a
// 40 mm periodic cell 70 mm high (25 % solid, near random insertion's limit) with speeds up to
// 1 m/s, undamped and frictionless, for 0.2 s (> 100 collision times; the cluster spreads, so
// ~4,000 contact-steps): the total energy drifts by less than 0.5 % of the
// initial kinetic energy, and falls more than 3-fold at half the step (measured 0.038 -> 0.0003 %
// at L/D 0.5, 0.18 -> 0.008 % at L/D 2).
double cluster_drift(double aspect_ratio, double step_fraction) {
    Config config = conservative_config(36, aspect_ratio, 0.04, 0.07, 1, 0.0);
    config.insertion.initial_speed = 1.0;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.time_step *= step_fraction;
    settings.kinetic_energy_threshold = 0.0;
    settings.gravity = {};
    settings.floor = false;
    Simulation s(settings);
    s.insert_particles(insertion_settings(config));
    s.compute_forces();
    const double start = total_energy(s);
    std::int64_t contact_steps = 0;
    while (s.time() < 0.2) {
        s.step();
        contact_steps += static_cast<std::int64_t>(s.pair_contacts().size());
    }
    EXPECT_GT(contact_steps, 3000 / step_fraction);
    return 100.0 * std::fabs(total_energy(s) - start) / start;
}

TEST(EnergyConservation, DenseClusterKeepsItsEnergy) {
    for (const double aspect_ratio : {0.5, 2.0}) {
        const double coarse = cluster_drift(aspect_ratio, 1.0);
        const double fine = cluster_drift(aspect_ratio, 0.5);
        EXPECT_LT(coarse, 0.5) << aspect_ratio;
        EXPECT_GT(coarse / fine, 3.0) << aspect_ratio << ": " << coarse << " " << fine;
    }
}

// One cylinder (L/D 1) dropped from 0.1 m on the floor at a random orientation and spin,
// undamped and frictionless, bouncing, rocking and rolling for 1 s: its energy drift, over six
// seeds, falls with the step as velocity Verlet's O(dt^2) does (measured medians 0.29 % at the
// automatic step, 0.032 % at half of it; largest 0.67 %). Before the energy-consistent contact
// one seed in six gained 11.7 %, at the kink where the deepest point jumped between rims.
double bounce_drift(int seed, double time_step) {
    const auto s = started(conservative_config(1, 1.0, 0.05, 0.1, seed, time_step));
    const double potential = potential_above_floor(*s);
    const double start = total_energy(*s);
    int floor_steps = 0;
    while (s->time() < 1.0) {
        s->step();
        floor_steps += s->wall_geometry(0).touching ? 1 : 0;
    }
    EXPECT_GT(floor_steps, 40) << seed;  // several bounces of ~15 steps
    return 100.0 * std::fabs(total_energy(*s) - start) / potential;
}

TEST(EnergyConservation, BouncingCylinderDriftFallsWithTheStep) {
    const double dt = choose_time_step(Config{}).time_step;
    std::vector<double> coarse, fine;
    for (int seed = 1; seed <= 6; ++seed) {
        coarse.push_back(bounce_drift(seed, dt));
        fine.push_back(bounce_drift(seed, 0.5 * dt));
    }
    std::sort(coarse.begin(), coarse.end());
    std::sort(fine.begin(), fine.end());
    const double coarse_median = 0.5 * (coarse[2] + coarse[3]);
    const double fine_median = 0.5 * (fine[2] + fine[3]);
    EXPECT_LT(coarse.back(), 1.5);
    EXPECT_GT(coarse_median / fine_median, 3.0) << coarse_median << " " << fine_median;
}

// Damped beds of disks, L/D = 1 and rods come to rest by the default criterion, with and without
// local damping.
void expect_settles(double aspect_ratio, double local_damping) {
    Config config;
    config.particles.count = 40;
    config.particles.aspect_ratio = aspect_ratio;
    config.box.width_x = config.box.width_y = aspect_ratio > 2.0 ? 0.07 : 0.045;
    config.box.height = 0.1;
    config.material.flat_smoothing = 1.0;
    config.settling.local_damping = local_damping;
    config.run.threads = 1;
    config.run.max_time = 4.0;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    Simulation s(settings);
    s.insert_particles(insertion_settings(config));
    const RunSummary summary = s.run();
    EXPECT_EQ(summary.reason, StopReason::settled)
        << "L/D " << aspect_ratio << " local damping " << local_damping << ": t = " << s.time()
        << " s, KE/(m g d_p) " << s.relative_kinetic_energy();
    std::printf("L/D %.2f local damping %.1f: stopped at t = %.3f s\n", aspect_ratio, local_damping,
                s.time());
}

TEST(EnergyConsistentRest, DampedBedsOfEveryShapeComeToRest) {
    for (const double aspect_ratio : {0.25, 1.0, 4.0}) {
        expect_settles(aspect_ratio, 0.3);
        expect_settles(aspect_ratio, 0.0);
    }
}

}  // namespace
}  // namespace cylpack
