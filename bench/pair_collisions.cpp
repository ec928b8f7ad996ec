// Energy error of single free-flight collisions of two cylinders, or of one on the floor (FLOOR=1),
// undamped and frictionless, per contact label (ALL=1 prints each). KAPPA sets
// material.flat_smoothing (default 1).
// Usage: pair_collisions COUNT ASPECT DT_SCALE
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "engine/simulation.hpp"
#include "geometry/cylinder.hpp"
#include "model/hertz_mindlin.hpp"

using namespace cylpack;

static double energy(const Simulation& s) {
    const double e_star = effective_youngs_modulus(s.settings().material);
    double e = 0;
    for (std::size_t p = 0; p < s.size(); ++p)
        e += 0.5 * s.inertias()[p].mass * dot(s.velocities()[p], s.velocities()[p]) +
             0.5 * dot(s.angular_velocities()[p], s.angular_momenta()[p]);
    for (const WallContact& c : s.wall_contacts()) {
        const ContactGeometry& g = c.geometry;
        e += (8.0 / 15.0) * e_star * std::sqrt(s.radii()[c.particle]) * g.overlap * g.overlap *
             std::sqrt(g.overlap);
    }
    for (const PairContact& c : s.pair_contacts()) {
        const double r = effective_radius(s.radii()[c.i], s.radii()[c.j]);
        const double d = c.geometry.overlap;
        e += (8.0 / 15.0) * e_star * std::sqrt(r) * d * d * std::sqrt(d);
    }
    return e;
}

int main(int argc, char** argv) {
    if (argc < 4) return 2;
    const int count = std::atoi(argv[1]);
    const double aspect = std::atof(argv[2]);
    const double dt_scale = std::atof(argv[3]);
    const double dp = 0.01;
    const double diameter = dp * std::cbrt(1.0 / aspect);
    const Cylinder shape{0.5 * diameter, aspect * diameter};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    auto rand_unit = [&]() {
        Vec3 v;
        do {
            v = {u(rng), u(rng), u(rng)};
        } while (norm(v) > 1 || norm(v) < 0.1);
        return normalized(v);
    };
    auto rand_quat = [&]() {
        Quat q{u(rng), u(rng), u(rng), u(rng)};
        return normalized(q);
    };
    double sum_abs = 0, sum = 0;
    int done = 0;
    const bool floor = std::getenv("FLOOR") != nullptr;
    for (int k = 0; k < count; ++k) {
        SimulationSettings st;
        st.material = {1e7, 0.3, 2500, 0, 0, 0, 0};
        st.gravity = {0, 0, 0};
        st.floor = floor;
        st.box.low = {0, 0, 0};
        st.box.high = {1, 1, 1};
        st.time_step = 8.65e-5 * dt_scale;
        st.local_damping = 0;
        st.kinetic_energy_threshold = 0;
        st.max_time = 1e9;
        st.flat_smoothing = 1.0;
        if (const char* kappa = std::getenv("KAPPA")) st.flat_smoothing = std::atof(kappa);
        Simulation sim(st);
        const Vec3 c{0.5, 0.5, 0.5};
        const double reach = 2 * bounding_radius(shape);
        const Vec3 dir = rand_unit();
        const Vec3 lateral = reject(rand_unit(), dir) * (0.5 * reach * std::fabs(u(rng)));
        const double speed = 2.0;
        const Quat qi = rand_quat(), qj = rand_quat();
        const Vec3 wi = 30.0 * u(rng) * rand_unit(), wj = 30.0 * u(rng) * rand_unit();
        if (floor) {
            sim.add_particle(shape, Pose{Vec3{0.5, 0.5, 0.6 * reach}, qi},
                             Vec3{0.3 * u(rng), 0.3 * u(rng), -speed}, wi);
        } else {
            sim.add_particle(shape, Pose{c - 0.6 * reach * dir, qi}, 0.5 * speed * dir, wi);
            sim.add_particle(shape, Pose{c + 0.6 * reach * dir + lateral, qj}, -0.5 * speed * dir,
                             wj);
        }
        sim.compute_forces();
        auto in_contact = [&]() {
            return !sim.pair_contacts().empty() || (floor && sim.wall_geometry(0).touching);
        };
        if (in_contact()) continue;
        const double e0 = energy(sim);
        bool touched = false;
        int steps = 0;
        std::string label = "none";
        double maxov = 0;
        while (steps < 200000) {
            sim.step();
            ++steps;
            if (in_contact()) {
                touched = true;
                const ContactGeometry g =
                    floor ? sim.wall_geometry(0) : sim.pair_contacts()[0].geometry;
                if (g.overlap > maxov) {
                    maxov = g.overlap;
                    label = std::string(scenario_name(g.scenario));
                }
            } else if (touched)
                break;
            if (!touched && steps > 5000) break;
        }
        if (!touched) continue;
        const double e1 = energy(sim);
        const double rel = (e1 - e0) / e0;
        sum_abs += std::fabs(rel);
        sum += rel;
        ++done;
        if (std::getenv("ALL") || std::fabs(rel) > 1e-3)
            std::printf("%d %s maxov %.3e rel %+.3e\n", k, label.c_str(), maxov, rel);
    }
    std::printf("collisions %d mean |dE/E| %.3e mean dE/E %+.3e\n", done, sum_abs / done,
                sum / done);
}
