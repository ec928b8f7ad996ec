#include "support/energy.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "io/simulation_config.hpp"

namespace cylpack::testing {

double total_energy(const Simulation& s) {
    const double e_star = effective_youngs_modulus(s.settings().material);
    const auto hertz = [&](double r, double d) {
        return (8.0 / 15.0) * e_star * std::sqrt(r) * d * d * std::sqrt(d);
    };
    double energy = 0.0;
    for (std::size_t p = 0; p < s.size(); ++p) {
        energy += 0.5 * s.inertias()[p].mass * dot(s.velocities()[p], s.velocities()[p]) +
                  0.5 * dot(s.angular_velocities()[p], s.angular_momenta()[p]) -
                  s.inertias()[p].mass * dot(s.settings().gravity, s.positions()[p]);
    }
    for (const WallContact& c : s.wall_contacts())
        energy += hertz(s.radii()[c.particle], c.geometry.overlap) -
                  hertz(s.radii()[c.particle], c.saddle_overlap);
    for (const PairContact& c : s.pair_contacts())
        energy += hertz(effective_radius(s.radii()[c.i], s.radii()[c.j]), c.geometry.overlap);
    return energy;
}

Config thrown_cylinder_config(const std::string& shape, double time_step) {
    Config config;
    config.container.shape = shape;
    config.particles.count = 1;
    config.box.width_x = config.box.width_y = 0.03;
    config.box.height = 0.1;
    config.material.normal_damping = config.material.tangential_damping = 0.0;
    config.material.sliding_friction = config.material.rolling_friction = 0.0;
    config.material.flat_smoothing = 1.0;
    config.settling.local_damping = 0.0;
    config.run.threads = 1;
    config.run.time_step = time_step;
    return config;
}

std::unique_ptr<Simulation> thrown_cylinder(const Config& config, int seed) {
    constexpr double pi = std::numbers::pi;
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.kinetic_energy_threshold = 0.0;
    auto s = std::make_unique<Simulation>(settings);
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec3 turn = normalized(Vec3{u(rng), u(rng), u(rng)});
    const Quat orientation = quat_from_axis_angle(turn, pi * u(rng));
    const double angle = pi * u(rng);
    const Vec3 spin{10.0 * u(rng), 10.0 * u(rng), 10.0 * u(rng)};
    s->add_particle(particle_shape(config.particles), {{0.015, 0.015, 0.05}, orientation},
                    {std::cos(angle), std::sin(angle), 0.0}, spin);
    s->compute_forces();
    return s;
}

}  // namespace cylpack::testing
