// Total energy (kinetic with the full inertia, gravity, Hertz elastic) of a pour over time, as a
// drift in % of the starting potential energy (docs/contact_point.md). Diagnostics: TRACE=1 prints
// the energy every step (AT_STEP=k: the contacts around step k), JUMPS=1 each contact's depth
// change against its gradient's prediction, CHECK=1 the depth against a brute-force minimum.
// Usage: energy_balance T_END REPORT_EVERY [key=value ...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "contact/smoothed_contact.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"
#include "model/hertz_mindlin.hpp"

using namespace cylpack;

static double total_energy(const Simulation& s, double& kinetic, double& potential,
                           double& elastic) {
    const Material m = s.settings().material;
    const double e_star = effective_youngs_modulus(m);
    kinetic = potential = elastic = 0.0;
    for (std::size_t p = 0; p < s.size(); ++p) {
        const double mass = s.inertias()[p].mass;
        kinetic += 0.5 * mass * dot(s.velocities()[p], s.velocities()[p]) +
                   0.5 * dot(s.angular_velocities()[p], s.angular_momenta()[p]);
        potential -= mass * dot(s.settings().gravity, s.positions()[p]);
    }
    for (const PairContact& c : s.pair_contacts()) {
        const double r = effective_radius(s.radii()[c.i], s.radii()[c.j]);
        const double d = c.geometry.overlap;
        elastic += (8.0 / 15.0) * e_star * std::sqrt(r) * d * d * std::sqrt(d);
    }
    for (const WallContact& c : s.wall_contacts()) {
        const double d = c.geometry.overlap;
        elastic += (8.0 / 15.0) * e_star * std::sqrt(s.radii()[c.particle]) * d * d * std::sqrt(d);
    }
    return kinetic + potential + elastic;
}

// Brute-force check of the engine's smoothed depth: the global minimum of f_s at the engine's
// angles over a Fibonacci grid refined by Newton, against the engine's depth.
static void check_contacts(const Simulation& sim, double kappa, long& checked, long& missed,
                           double& worst) {
    using namespace smoothed_detail;
    const int grid = 4000;
    for (const PairContact& c : sim.pair_contacts()) {
        const Cylinder ci{sim.radii()[c.i], sim.lengths()[c.i]},
            cj{sim.radii()[c.j], sim.lengths()[c.j]};
        const Vec3 xi = sim.positions()[c.i];
        const Vec3 xj = xi + sim.settings().box.minimum_image(sim.positions()[c.j] - xi);
        const Vec3 ai = normalized(axis(Pose{xi, sim.orientations()[c.i]}));
        const Vec3 aj = normalized(axis(Pose{xj, sim.orientations()[c.j]}));
        const double D = c.geometry.overlap;
        const FlatSmoothing si = depth_smoothing(ci, D, kappa).smoothing,
                            sj = depth_smoothing(cj, D, kappa).smoothing;
        const Vec3 d = xj - xi;
        double best = 1e9;
        Vec3 bn;
        std::vector<std::pair<double, Vec3>> seeds;
        for (int k = 0; k < grid; ++k) {
            const double z = 1.0 - (2.0 * k + 1.0) / grid;
            const double r = std::sqrt(1 - z * z), phi = k * 2.399963229728653;
            Vec3 n{r * std::cos(phi), r * std::sin(phi), z};
            if (dot(n, d) < 0) continue;
            seeds.push_back({smoothed_overlap(ci, ai, cj, aj, d, n, si, sj).value, n});
        }
        // also the special directions
        for (Vec3 n : {ai, -ai, aj, -aj, normalized(cross(ai, aj)), -normalized(cross(ai, aj)),
                       normalized(reject(d, ai)), normalized(reject(d, aj)), c.geometry.normal}) {
            if (!(norm(n) > 0.5) || dot(n, d) < 0) continue;
            seeds.push_back({smoothed_overlap(ci, ai, cj, aj, d, n, si, sj).value, n});
        }
        std::sort(seeds.begin(), seeds.end(), [](auto& a, auto& b) { return a.first < b.first; });
        for (std::size_t k = 0; k < std::min<std::size_t>(12, seeds.size()); ++k) {
            const SmoothedMinimum m =
                minimise_smoothed_overlap(ci, ai, cj, aj, d, seeds[k].second, si, sj);
            if (m.depth < best) {
                best = m.depth;
                bn = m.normal;
            }
        }
        ++checked;
        const double gap = D - best;
        if (gap > 1e-9 * D + 1e-14) {
            ++missed;
            if (gap / D > worst) worst = gap / D;
            if (std::getenv("CHECKV"))
                std::printf("missed: D %.4e best %.4e angle %.3e scen %s\n", D, best,
                            std::acos(std::fmin(1.0, dot(bn, c.geometry.normal))),
                            std::string(scenario_name(c.geometry.scenario)).c_str());
        }
    }
}

struct Snapshot {
    std::vector<Vec3> x;
    std::vector<Quat> q;
    std::map<std::pair<int, int>, ContactGeometry> contacts;
};
static Snapshot snapshot(const Simulation& s) {
    Snapshot out{s.positions(), s.orientations(), {}};
    for (const PairContact& c : s.pair_contacts()) out.contacts[{c.i, c.j}] = c.geometry;
    return out;
}
static Vec3 rotation_vector(Quat from, Quat to) {  // world-frame rotation taking from to to
    Quat d = to * conjugate(from);
    if (d.w < 0) d = {-d.w, -d.x, -d.y, -d.z};
    const Vec3 v{d.x, d.y, d.z};
    const double sn = norm(v);
    if (sn < 1e-300) return {};
    return (2.0 * std::atan2(sn, d.w) / sn) * v;
}
// Depth change of each persisting contact against the change its gradient predicts (trapezoid).
static void check_jumps(const Simulation& sim, const Snapshot& before, const Snapshot& after,
                        long long step) {
    for (const auto& [key, g1] : after.contacts) {
        auto it = before.contacts.find(key);
        if (it == before.contacts.end()) continue;
        const ContactGeometry& g0 = it->second;
        const int i = key.first, j = key.second;
        const PeriodicBox& box = sim.settings().box;
        auto predicted = [&](const ContactGeometry& g, Vec3 xi, Vec3 xj) {
            const Vec3 dxi = box.minimum_image(after.x[i] - before.x[i]);
            const Vec3 dxj = box.minimum_image(after.x[j] - before.x[j]);
            const Vec3 ri = g.point - xi, rj = g.point - xj;
            const Vec3 ti = rotation_vector(before.q[i], after.q[i]),
                       tj = rotation_vector(before.q[j], after.q[j]);
            return g.force_factor * (dot(g.normal, dxi - dxj) + dot(ti, cross(ri, g.normal)) -
                                     dot(tj, cross(rj, g.normal)));
        };
        const Vec3 xi0 = before.x[i], xj0 = xi0 + box.minimum_image(before.x[j] - xi0);
        const Vec3 xi1 = after.x[i], xj1 = xi1 + box.minimum_image(after.x[j] - xi1);
        const double pred = 0.5 * (predicted(g0, xi0, xj0) + predicted(g1, xi1, xj1));
        const double actual = g1.overlap - g0.overlap;
        const double residual = actual - pred;
        if (std::fabs(residual) > 1e-7 * 0.01)
            std::printf(
                "jump step %lld %d-%d %s->%s D %.4e->%.4e actual %+.3e pred %+.3e resid %+.3e "
                "n-angle %.3e\n",
                step, i, j, std::string(scenario_name(g0.scenario)).c_str(),
                std::string(scenario_name(g1.scenario)).c_str(), g0.overlap, g1.overlap, actual,
                pred, residual, std::acos(std::fmin(1.0, dot(g0.normal, g1.normal))));
    }
}

int main(int argc, char** argv) {
    if (argc < 3) return 2;
    const double t_end = std::atof(argv[1]);
    const double every = std::atof(argv[2]);
    std::vector<std::string> overrides;
    for (int k = 3; k < argc; ++k) overrides.push_back(argv[k]);
    const Config config = load_config(std::nullopt, overrides);
    SimulationSettings settings = simulation_settings(config, choose_time_step(config));
    settings.max_time = 1e9;
    settings.kinetic_energy_threshold = 0.0;
    Simulation sim(settings);
    sim.insert_particles(insertion_settings(config));
    sim.compute_forces();
    double k0, p0, e0;
    const double start = total_energy(sim, k0, p0, e0);
    std::printf("dt %.6e  N %zu  E0 %.10g (K %.6g P %.6g U %.6g)\n", settings.time_step, sim.size(),
                start, k0, p0, e0);
    double next = every;
    const bool trace = std::getenv("TRACE") != nullptr;
    double last = start;
    const bool jumps = std::getenv("JUMPS") != nullptr;
    Snapshot previous = snapshot(sim);
    while (sim.time() < t_end - 1e-12) {
        sim.step();
        if (jumps) {
            Snapshot now = snapshot(sim);
            check_jumps(sim, previous, now, sim.step_count());
            previous = std::move(now);
        }
        const long long check_from =
            std::getenv("CHECK_FROM") ? std::atoll(std::getenv("CHECK_FROM")) : 0;
        const long long check_to =
            std::getenv("CHECK_TO") ? std::atoll(std::getenv("CHECK_TO")) : -1;
        const bool check_now = (std::getenv("CHECK") && sim.step_count() % 50 == 0) ||
                               (sim.step_count() >= check_from && sim.step_count() <= check_to);
        if (check_now) {
            static long checked = 0, missed = 0;
            static double worst = 0;
            check_contacts(sim, settings.flat_smoothing, checked, missed, worst);
            if (sim.step_count() % 1000 == 0 || check_to >= 0)
                std::printf("check: %ld contacts, %ld with a lower minimum (worst %.3e of D)\n",
                            checked, missed, worst);
        }
        if (trace) {
            double k, p, u;
            const double e = total_energy(sim, k, p, u);
            const char* at_step = std::getenv("AT_STEP");
            if (!at_step) std::printf("E %lld %.12e\n", (long long)sim.step_count(), e);
            if (at_step && std::llabs(sim.step_count() - std::atoll(at_step)) <= 3) {
                std::printf("step %lld t %.5f dE %+.3e (%+.4f %%PE0):", (long long)sim.step_count(),
                            sim.time(), e - last, 100 * (e - last) / p0);
                for (const PairContact& c : sim.pair_contacts())
                    std::printf(" [%d-%d %s %.3e f%.4f]", c.i, c.j,
                                std::string(scenario_name(c.geometry.scenario)).c_str(),
                                c.geometry.overlap, c.geometry.force_factor);
                for (const WallContact& w : sim.wall_contacts())
                    std::printf(" [%d-%s %s %.3e f%.4f]", w.particle,
                                sim.container().names[w.wall].c_str(),
                                std::string(scenario_name(w.geometry.scenario)).c_str(),
                                w.geometry.overlap, w.geometry.force_factor);
                std::printf("\n");
            }
            last = e;
        }
        if (sim.time() >= next - 1e-12) {
            double k, p, u;
            const double e = total_energy(sim, k, p, u);
            std::printf(
                "t %.4f  E %.10g  drift %+.4f %%PE0  K %.4g U %.4g contacts %zu max_ov %.3g\n",
                sim.time(), e, 100.0 * (e - start) / p0, k, u, sim.pair_contacts().size(),
                sim.max_overlap());
            std::fflush(stdout);
            next += every;
        }
    }
    return 0;
}
