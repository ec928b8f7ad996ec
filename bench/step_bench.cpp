// Step throughput of the engine on a settled bed, with the time per part of the step, and the
// narrow phase on the bed's own mix of candidate pairs.
//
// The bed is a run directory written by `cylpack pour` (config.toml and packing.csv), tiled
// CYLPACK_BED_TILE x CYLPACK_BED_TILE times across its periodic x/y box (a periodic packing tiled
// by its own period is again a periodic packing with the same contacts). bench/make_bed.sh pours
// 625 particles into a 50 x 50 mm box; tiled 4 x 4 that is a 10,000-particle bed in the paper's
// 200 x 200 mm box. Run:
//   bench/make_bed.sh /tmp/bed625
//   CYLPACK_BED=/tmp/bed625 CYLPACK_BED_TILE=4 build/bench/step_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// Counters: particle_steps (per second of wall time), and the share of each part of the step
// (integration, neighbour search, narrow phase, contact merge, contact law, reduction), from
// Simulation::timings().
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "engine/neighbor_grid.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/run_reader.hpp"
#include "io/simulation_config.hpp"

namespace cylpack {
namespace {

struct Bed {
    Config config;
    io::RunPacking packing;
    int tile = 1;
    std::string error;
};

const Bed& bed() {
    static const Bed loaded = [] {
        Bed b;
        const char* directory = std::getenv("CYLPACK_BED");
        if (directory == nullptr) {
            b.error = "set CYLPACK_BED to a run directory (bench/make_bed.sh makes one)";
            return b;
        }
        const char* tile = std::getenv("CYLPACK_BED_TILE");
        b.tile = tile != nullptr ? std::max(1, std::atoi(tile)) : 1;
        try {
            const std::filesystem::path dir(directory);
            b.config = load_config(dir / "config.toml", {});
            b.packing = io::read_packing_csv(dir / "packing.csv");
        } catch (const std::exception& e) {
            b.error = e.what();
        }
        return b;
    }();
    return loaded;
}

// The tiled bed as a simulation with the pour's own time step and material.
std::unique_ptr<Simulation> make_bed_simulation(const Bed& b, int threads, bool separation_cache) {
    Config config = b.config;
    const double width_x = config.box.width_x, width_y = config.box.width_y;
    config.box.width_x *= b.tile;
    config.box.width_y *= b.tile;
    config.run.threads = threads;
    SimulationSettings settings = simulation_settings(config, choose_time_step(b.config));
    settings.threads = threads;
    settings.separation_cache = separation_cache;
    settings.max_time = 1e9;
    // CYLPACK_BED_SKIN (m): the Verlet skin instead of the engine's default (the contacts, and
    // so the bits, do not depend on it; only the candidate count and the rebuilds do).
    if (const char* skin = std::getenv("CYLPACK_BED_SKIN")) settings.skin = std::atof(skin);
    auto simulation = std::make_unique<Simulation>(settings);
    const io::RunPacking& p = b.packing;
    for (int tx = 0; tx < b.tile; ++tx)
        for (int ty = 0; ty < b.tile; ++ty)
            for (std::size_t k = 0; k < p.poses.size(); ++k) {
                Pose pose = p.poses[k];
                pose.position += Vec3{tx * width_x, ty * width_y, 0.0};
                simulation->add_particle(p.shapes[k], pose, p.velocities[k],
                                         p.angular_velocities[k]);
            }
    return simulation;
}

void report(benchmark::State& state, const Simulation& s, std::int64_t steps) {
    const StepTimings& t = s.timings();
    const double total = t.total();
    state.counters["particle_steps"] = benchmark::Counter(
        static_cast<double>(steps) * static_cast<double>(s.size()), benchmark::Counter::kIsRate);
    const auto share = [total](double part) { return total > 0.0 ? 100.0 * part / total : 0.0; };
    state.counters["%integration"] = share(t.integration);
    state.counters["%neighbours"] = share(t.neighbor_search);
    state.counters["%narrow"] = share(t.narrow_phase);
    state.counters["%merge"] = share(t.contact_merge);
    state.counters["%law"] = share(t.contact_law);
    state.counters["%reduction"] = share(t.reduction);
    const double computations =
        static_cast<double>(std::max<std::int64_t>(1, t.force_computations));
    state.counters["candidates"] = static_cast<double>(t.candidate_pairs) / computations;
    state.counters["contacts"] = static_cast<double>(t.touching_pairs) / computations;
    state.counters["cached"] = static_cast<double>(t.cached_separations) / computations;
    state.counters["narrow_ns_per_candidate"] =
        t.candidate_pairs > 0 ? 1e9 * t.narrow_phase / static_cast<double>(t.candidate_pairs) : 0.0;
}

// Arguments: threads, separation cache on (1) or off (0).
void settled_bed_step(benchmark::State& state) {
    const Bed& b = bed();
    if (!b.error.empty()) {
        state.SkipWithError(b.error.c_str());
        return;
    }
    auto simulation = make_bed_simulation(b, static_cast<int>(state.range(0)), state.range(1) != 0);
    for (int k = 0; k < 20; ++k) simulation->step();  // first list build, hints filled
    simulation->reset_timings();
    std::int64_t steps = 0;
    for (auto _ : state) {
        simulation->step();
        ++steps;
    }
    report(state, *simulation, steps);
    state.counters["particles"] = static_cast<double>(simulation->size());
}
BENCHMARK(settled_bed_step)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "cache"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// The narrow phase alone on the bed's candidate pairs (cell grid with the engine's default skin),
// by class: 0 all candidates, 1 separated with bounding spheres overlapping, 2 touching. Without
// hints (the cost of a first encounter) unless the second argument is 1 (hints from one call
// before, as in the engine's following steps).
void settled_bed_narrow_phase(benchmark::State& state) {
    const Bed& b = bed();
    if (!b.error.empty()) {
        state.SkipWithError(b.error.c_str());
        return;
    }
    auto simulation = make_bed_simulation(b, 1, true);
    const std::size_t n = simulation->size();
    std::vector<double> radii(n);
    double largest = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        radii[p] = bounding_radius(Cylinder{simulation->radii()[p], simulation->lengths()[p]});
        largest = std::max(largest, radii[p]);
    }
    const PeriodicBox box = simulation->settings().box;
    NeighborGrid grid;
    grid.build(box, simulation->positions(), radii, 0.3 * largest);
    struct Job {
        Cylinder ci, cj;
        Pose pi, pj;
    };
    std::vector<Job> jobs;
    const int family = static_cast<int>(state.range(0));
    for (const CandidatePair& pair : grid.pairs()) {
        const Vec3 x_i = simulation->positions()[pair.i];
        const Job job{Cylinder{simulation->radii()[pair.i], simulation->lengths()[pair.i]},
                      Cylinder{simulation->radii()[pair.j], simulation->lengths()[pair.j]},
                      Pose{x_i, simulation->orientations()[pair.i]},
                      Pose{x_i + box.minimum_image(simulation->positions()[pair.j] - x_i),
                           simulation->orientations()[pair.j]}};
        const Vec3 d = job.pj.position - job.pi.position;
        const double reach = bounding_radius(job.ci) + bounding_radius(job.cj);
        const bool spheres_overlap = norm_squared(d) <= reach * reach;
        const bool touching = collide(job.ci, job.pi, job.cj, job.pj).touching;
        if (family == 0 || (family == 1 && spheres_overlap && !touching) ||
            (family == 2 && touching))
            jobs.push_back(job);
    }
    std::vector<SeparationHint> hints(jobs.size());
    const bool warm = state.range(1) != 0;
    if (warm)
        for (std::size_t k = 0; k < jobs.size(); ++k)
            collide(jobs[k].ci, jobs[k].pi, jobs[k].cj, jobs[k].pj, hints[k]);
    std::size_t k = 0;
    for (auto _ : state) {
        SeparationHint hint = warm ? hints[k] : SeparationHint{};
        benchmark::DoNotOptimize(collide(jobs[k].ci, jobs[k].pi, jobs[k].cj, jobs[k].pj, hint));
        if (++k == jobs.size()) k = 0;
    }
    state.counters["pairs"] = static_cast<double>(jobs.size());
}
BENCHMARK(settled_bed_narrow_phase)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"family", "warm"})
    ->MinTime(0.5);

}  // namespace
}  // namespace cylpack
