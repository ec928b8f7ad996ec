// The narrow phase on a real pour's successive steps: the poses of every particle at ten
// consecutive steps of three phases of one pour (falling, the bed forming, the bed at rest),
// replayed in order with each pair's separation hint carried from one step to the next, as the
// engine does. A bed at rest makes any warm start trivially right; moving poses do not.
//
// The pour is made once at start-up: the default config (so the default contact model) with
// CYLPACK_REPLAY_COUNT particles (default 1,000) in a 63 mm box, one thread, seed 1; the phases
// are the ten steps after t = 0.3 s, after t = 0.7 s and after t = 1.4 s (the bed settles at
// 1.30 s with the default contact).
// Run:
//   build/bench/pour_replay_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Arguments: phase (0 falling, 1 forming, 2 at rest), model (0 collide, the exact contact with the
// contact-section point; 1 the energy-consistent contact of material.flat_smoothing = 1, full
// search every step; 2 the same with the engine's warm start, warm_smoothed_contact, for pairs
// that touched at the step before), family (0 every candidate pair, 2 the touching ones).
// items_per_second counts the pairs of the family (1e9 / it: ns per pair); pairs_per_step, and
// t_s the phase's start. Model 2 also reports warm_fraction (the touching pairs the warm start
// accepted) and, from a check against the full search on the same frames before timing,
// max_depth_error (the largest |D_warm - D_full| / D_full), max_normal_error (rad) and
// disagreements (pairs one says touch and the other not).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "contact/smoothed_contact.hpp"
#include "engine/neighbor_grid.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"

namespace cylpack {
namespace {

constexpr int frames_per_phase = 10;
constexpr int phase_count = 3;

struct Frame {
    std::vector<Vec3> positions;
    std::vector<Vec3> axes;
};

struct Replay {
    std::vector<Cylinder> shapes;
    PeriodicBox box;
    Frame frames[phase_count][frames_per_phase];
    std::vector<CandidatePair> pairs[phase_count];  // from each phase's first frame
    double phase_time[phase_count] = {};
};

Frame frame_of(const Simulation& s) {
    Frame f{s.positions(), {}};
    f.axes.reserve(s.size());
    for (std::size_t p = 0; p < s.size(); ++p)
        f.axes.push_back(normalized(axis(Pose{s.positions()[p], s.orientations()[p]})));
    return f;
}

const Replay& replay() {
    static const Replay made = [] {
        Replay r;
        const char* count = std::getenv("CYLPACK_REPLAY_COUNT");
        const Config config =
            load_config(std::nullopt,
                        {"particles.count=" + std::string(count ? count : "1000"),
                         "box.width_x=0.063", "box.width_y=0.063", "run.seed=1", "run.threads=1"});
        SimulationSettings settings = simulation_settings(config, choose_time_step(config));
        settings.max_time = 1e9;
        Simulation s(settings);
        s.insert_particles(insertion_settings(config));
        for (std::size_t p = 0; p < s.size(); ++p)
            r.shapes.push_back({s.radii()[p], s.lengths()[p]});
        r.box = settings.box;
        const double starts[phase_count] = {0.3, 0.7, 1.4};
        for (int phase = 0; phase < phase_count; ++phase) {
            while (s.time() < starts[phase]) s.step();
            r.phase_time[phase] = s.time();
            for (int k = 0; k < frames_per_phase; ++k) {
                r.frames[phase][k] = frame_of(s);
                s.step();
            }
            // Candidates: bounding spheres within a skin that covers the ten steps' motion.
            std::vector<double> radii(s.size());
            double largest = 0.0;
            for (std::size_t p = 0; p < s.size(); ++p) {
                radii[p] = bounding_radius(r.shapes[p]);
                largest = std::max(largest, radii[p]);
            }
            NeighborGrid grid;
            grid.build(r.box, r.frames[phase][0].positions, radii, 0.5 * largest);
            r.pairs[phase] = grid.pairs();
        }
        return r;
    }();
    return made;
}

// Per pair, what the engine carries for the warm start: the last step's contact and certificate.
struct WarmState {
    ContactGeometry last;
    WarmStart warm;
    int frame = -1;  // the frame `last` belongs to
};

// Each particle's motion bound from frame `from` to frame `to` (warm_smoothed_contact).
std::vector<double> motion_bounds(const Replay& r, const Frame& from, const Frame& to) {
    std::vector<double> bound(r.shapes.size());
    for (std::size_t p = 0; p < bound.size(); ++p)
        bound[p] = support_motion_bound(bounding_radius(r.shapes[p]),
                                        r.box.minimum_image(to.positions[p] - from.positions[p]),
                                        from.axes[p], to.axes[p]);
    return bound;
}

// The warm contact: from the pair's state where it touched at the frame before, else the full
// search. Counts the warm starts accepted.
ContactGeometry warm_contact(const Replay& r, const Frame& f, int frame, int previous_frame,
                             const std::vector<double>& motion, const CandidatePair& pair,
                             SeparationHint& hint, WarmState& state, std::int64_t& warm) {
    const Vec3 x_i = f.positions[pair.i];
    const Vec3 x_j = x_i + r.box.minimum_image(f.positions[pair.j] - x_i);
    const Cylinder& ci = r.shapes[pair.i];
    const Cylinder& cj = r.shapes[pair.j];
    ContactGeometry g;
    if (state.frame == previous_frame && state.last.touching &&
        warm_smoothed_contact(ci, x_i, f.axes[pair.i], cj, x_j, f.axes[pair.j], state.last,
                              state.warm, motion[pair.i] + motion[pair.j], 1.0, g)) {
        state.last = g;
        state.frame = frame;
        ++warm;
        return g;
    }
    g = smoothed_collide_with_axes(ci, x_i, f.axes[pair.i], cj, x_j, f.axes[pair.j], hint, 1.0,
                                   &state.warm);
    state.last = g;
    state.frame = frame;
    return g;
}

ContactGeometry contact(const Replay& r, const Frame& f, const CandidatePair& pair, bool smoothed,
                        SeparationHint& hint) {
    const Vec3 x_i = f.positions[pair.i];
    const Vec3 x_j = x_i + r.box.minimum_image(f.positions[pair.j] - x_i);
    const Cylinder& ci = r.shapes[pair.i];
    const Cylinder& cj = r.shapes[pair.j];
    return smoothed ? smoothed_collide_with_axes(ci, x_i, f.axes[pair.i], cj, x_j, f.axes[pair.j],
                                                 hint, 1.0)
                    : collide_with_axes(ci, x_i, f.axes[pair.i], cj, x_j, f.axes[pair.j], hint);
}

void pour_replay(benchmark::State& state) {
    const Replay& r = replay();
    const int phase = static_cast<int>(state.range(0));
    const bool smoothed = state.range(1) != 0;
    const bool warm_start = state.range(1) == 2;
    const bool touching_only = state.range(2) == 2;
    const std::vector<CandidatePair>& pairs = r.pairs[phase];
    // Per frame, the pairs of the family (touching ones from a cold call on that frame's poses).
    std::vector<std::vector<std::size_t>> members(frames_per_phase);
    for (int k = 0; k < frames_per_phase; ++k)
        for (std::size_t p = 0; p < pairs.size(); ++p) {
            SeparationHint cold;
            if (!touching_only || contact(r, r.frames[phase][k], pairs[p], smoothed, cold).touching)
                members[k].push_back(p);
        }
    std::vector<SeparationHint> hints(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p)  // hints as the step before the first frame
        benchmark::DoNotOptimize(contact(r, r.frames[phase][0], pairs[p], smoothed, hints[p]));
    std::vector<std::vector<double>> motion(frames_per_phase);
    for (int k = 0; k < frames_per_phase; ++k)
        motion[k] = motion_bounds(r, r.frames[phase][(k + frames_per_phase - 1) % frames_per_phase],
                                  r.frames[phase][k]);
    std::vector<WarmState> warm_states(pairs.size());
    std::int64_t warm = 0, warm_touching = 0;
    if (warm_start) {  // the warm start against the full search, two rounds of the ten frames
        double depth_error = 0.0, normal_error = 0.0;
        std::int64_t disagreements = 0;
        std::vector<SeparationHint> check_hints(pairs.size());
        for (int round = 0; round < 2 * frames_per_phase; ++round) {
            const int k = round % frames_per_phase;
            const int previous = (k + frames_per_phase - 1) % frames_per_phase;
            for (std::size_t p = 0; p < pairs.size(); ++p) {
                const ContactGeometry g =
                    warm_contact(r, r.frames[phase][k], k, previous, motion[k], pairs[p],
                                 check_hints[p], warm_states[p], warm);
                SeparationHint cold;
                const ContactGeometry full = contact(r, r.frames[phase][k], pairs[p], true, cold);
                if (g.touching != full.touching) {
                    ++disagreements;
                } else if (g.touching) {
                    depth_error =
                        std::max(depth_error, std::fabs(g.overlap - full.overlap) / full.overlap);
                    normal_error = std::max(normal_error,
                                            std::acos(std::min(1.0, dot(g.normal, full.normal))));
                }
            }
        }
        state.counters["max_depth_error"] = depth_error;
        state.counters["max_normal_error"] = normal_error;
        state.counters["disagreements"] = static_cast<double>(disagreements);
        warm = 0;
        warm_states.assign(pairs.size(), WarmState{});
        for (std::size_t p = 0; p < pairs.size(); ++p)  // the state the step before frame 0 leaves
            warm_contact(r, r.frames[phase][frames_per_phase - 1], frames_per_phase - 1,
                         frames_per_phase - 2, motion[frames_per_phase - 1], pairs[p], hints[p],
                         warm_states[p], warm);
        warm = 0;
    }
    int frame = 0;
    std::int64_t evaluated = 0;
    for (auto _ : state) {
        const Frame& f = r.frames[phase][frame];
        if (warm_start) {
            const int previous = (frame + frames_per_phase - 1) % frames_per_phase;
            for (const std::size_t p : members[frame])
                benchmark::DoNotOptimize(warm_contact(r, f, frame, previous, motion[frame],
                                                      pairs[p], hints[p], warm_states[p], warm));
            if (touching_only) warm_touching += static_cast<std::int64_t>(members[frame].size());
        } else {
            for (const std::size_t p : members[frame]) {
                benchmark::DoNotOptimize(contact(r, f, pairs[p], smoothed, hints[p]));
            }
        }
        evaluated += static_cast<std::int64_t>(members[frame].size());
        frame = (frame + 1) % frames_per_phase;
    }
    if (warm_start && warm_touching > 0)
        state.counters["warm_fraction"] =
            static_cast<double>(warm) / static_cast<double>(warm_touching);
    state.SetItemsProcessed(evaluated);  // items_per_second: pairs; 1e9 / it is ns per pair
    std::size_t total = 0;
    for (const auto& m : members) total += m.size();
    state.counters["pairs_per_step"] = static_cast<double>(total) / frames_per_phase;
    state.counters["t_s"] = r.phase_time[phase];
}
BENCHMARK(pour_replay)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}, {0, 2}})
    ->ArgNames({"phase", "model", "family"})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5);

}  // namespace
}  // namespace cylpack
