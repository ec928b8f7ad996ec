// The DEM time loop (simulation.hpp): insertion, contact bookkeeping, reduction, integration.
#include "engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder.hpp"
#include "contact/smoothed_contact.hpp"
#include "model/gravity.hpp"
#include "model/local_damping.hpp"

namespace cylpack {
namespace {

// The Verlet skin when none is given is chosen at every rebuild of the neighbour list, as a
// fraction of the largest bounding radius between these two: wide enough that the fastest
// particle, at its speed then, takes skin_rebuild_steps steps to use half of it, so a pour
// (~6 m/s, dt ~ 1e-4 s) rebuilds every few steps at the widest skin, and a formed bed, whose
// particles barely move, keeps few candidates at the narrowest. The skin cannot change a
// contact, only which separated pairs are candidates, and a settled bed of long rods, whose
// bounding spheres are mostly empty, keeps far fewer of them at the narrowest skin
// (bench/README.md, "What a rod bed spends outside the touching pairs").
constexpr double default_skin_fraction = 0.3;
constexpr double minimum_skin_fraction = 0.05;
constexpr double skin_rebuild_steps = 20.0;

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

bool finite(Vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Uniform double in [0, 1) from the top 53 bits: the same numbers for every standard library,
// unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// A unit vector uniform on the sphere (Archimedes: z uniform in [-1, 1]).
Vec3 random_unit_vector(std::mt19937_64& rng) {
    const double z = 2.0 * uniform01(rng) - 1.0;
    const double phi = 2.0 * std::numbers::pi * uniform01(rng);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

}  // namespace

const char* stop_reason_name(StopReason reason) {
    switch (reason) {
        case StopReason::settled:
            return "settled";
        case StopReason::time_limit:
            return "time limit";
        case StopReason::step_limit:
            return "step limit";
    }
    return "time limit";
}

Simulation::Simulation(const SimulationSettings& settings) : settings_(settings) {
    if (!container_is_periodic(settings_.container)) {
        settings_.box.periodic_x = false;
        settings_.box.periodic_y = false;
    }
    container_ = make_container(settings_.container, settings_.box.low, settings_.box.high,
                                settings_.floor, settings_.tube_diameter);
    threads_ = settings.threads > 0 ? settings.threads : omp_get_max_threads();
    if (!(settings.time_step > 0.0) || !std::isfinite(settings.time_step)) {
        throw SetupError(
            format("time step must be positive and finite, got %.17g s", settings.time_step));
    }
    const double window =
        settings.settling_window_fraction * settings.hold_time / settings.time_step;
    settling_window_.assign(
        static_cast<std::size_t>(std::max(1.0, std::round(std::min(window, 1e8)))), 0.0);
}

std::int64_t Simulation::add_particle(const Cylinder& shape, const Pose& pose, Vec3 velocity,
                                      Vec3 angular_velocity) {
    const auto id = static_cast<std::int64_t>(position_.size());
    const RigidBodyInertia inertia = rigid_body_inertia(shape, settings_.material.density);
    id_.push_back(id);
    position_.push_back(pose.position);
    velocity_.push_back(velocity);
    orientation_.push_back(pose.orientation);
    angular_momentum_.push_back(
        angular_momentum_from_angular_velocity(pose.orientation, angular_velocity, inertia));
    angular_velocity_.push_back(angular_velocity);
    radius_.push_back(shape.radius);
    length_.push_back(shape.length);
    bounding_radius_.push_back(bounding_radius(shape));
    kinetic_energy_of_.push_back(0.0);
    inertia_.push_back(inertia);
    force_.push_back({});
    torque_.push_back({});
    smallest_dimension_ = std::min(smallest_dimension_, smallest_dimension(shape));
    mean_mass_ += (inertia.mass - mean_mass_) / static_cast<double>(position_.size());
    forces_ready_ = false;
    return id;
}

void Simulation::insert_particles(const InsertionSettings& insertion) {
    const Cylinder shape = insertion.shape;
    const double r = bounding_radius(shape);
    const auto count = static_cast<std::size_t>(insertion.count);
    const double width_x = insertion.width_x, width_y = insertion.width_y;
    const double z_low = insertion.fill_bottom + r, z_high = insertion.height - r;
    if (!(z_high > z_low)) {
        throw SetupError(
            format("insertion: the fill region from %.6g m to %.6g m is lower than "
                   "one bounding diameter %.6g m",
                   insertion.fill_bottom, insertion.height, 2.0 * r));
    }
    // No two cylinders overlap (the exact narrow phase decides wherever bounding spheres meet,
    // so rods and disks can be placed far beyond the jamming of their bounding spheres, which
    // for L/D = 4 already exceed the paper's 2 m box); a hash grid of edge >= 2r, each direction
    // split into whole cells so that the periodic wrap of cells is exact in x/y. In a closed
    // container a place is also refused where the cylinder touches a wall (the exact contact).
    const double diameter = 2.0 * r;
    const int nx = std::max(1, static_cast<int>(width_x / diameter));
    const int ny = std::max(1, static_cast<int>(width_y / diameter));
    const int nz = std::max(1, static_cast<int>((z_high - z_low) / diameter));
    const double cell_x = width_x / nx, cell_y = width_y / ny, cell_z = (z_high - z_low) / nz;
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny * nz);
    const auto cell_of = [&](int cx, int cy, int cz) -> std::vector<std::uint32_t>& {
        return cells[(static_cast<std::size_t>(cz) * ny + cy) * nx + cx];
    };
    std::vector<Pose> placed;
    placed.reserve(count);
    const Container& container = container_;
    const bool periodic = container_is_periodic(settings_.container);
    PeriodicBox box{{0.0, 0.0, 0.0}, {width_x, width_y, insertion.height}, periodic, periodic};

    std::mt19937_64 rng(static_cast<std::uint64_t>(insertion.seed));
    // Random sequential addition slows down sharply near its jamming fraction; this many tries
    // per particle lets it get close before giving up with a message.
    constexpr std::int64_t attempts_per_particle = 20000;
    std::int64_t attempts = 0;
    for (std::size_t k = 0; k < count; ++k) {
        bool done = false;
        for (std::int64_t a = 0; a < attempts_per_particle && !done; ++a) {
            ++attempts;
            const Vec3 x{width_x * uniform01(rng), width_y * uniform01(rng),
                         z_low + (z_high - z_low) * uniform01(rng)};
            const Pose pose{x, quat_from_z_to(random_unit_vector(rng))};
            const int cx = std::min(nx - 1, static_cast<int>(x.x / cell_x));
            const int cy = std::min(ny - 1, static_cast<int>(x.y / cell_y));
            const int cz = std::min(nz - 1, static_cast<int>((x.z - z_low) / cell_z));
            bool free = true;
            if (!periodic) {
                for (const Wall& wall : container.walls)
                    if (collide_wall(shape, pose, wall, 0.0).count > 0) free = false;
            }
            for (int dz = -1; dz <= 1 && free; ++dz) {
                const int z = cz + dz;
                if (z < 0 || z >= nz) continue;
                for (int dy = -1; dy <= 1 && free; ++dy) {
                    if (!periodic && (cy + dy < 0 || cy + dy >= ny)) continue;
                    const int y = (cy + dy + ny) % ny;
                    for (int dx = -1; dx <= 1 && free; ++dx) {
                        if (!periodic && (cx + dx < 0 || cx + dx >= nx)) continue;
                        const int xx = (cx + dx + nx) % nx;
                        for (std::uint32_t other : cell_of(xx, y, z)) {
                            const Pose image{x + box.minimum_image(placed[other].position - x),
                                             placed[other].orientation};
                            if (collide(shape, pose, shape, image).touching) {
                                free = false;
                                break;
                            }
                        }
                    }
                }
            }
            if (!free) continue;
            cell_of(cx, cy, cz).push_back(static_cast<std::uint32_t>(placed.size()));
            placed.push_back(pose);
            done = true;
        }
        if (!done) {
            const double fill_height = insertion.height - insertion.fill_bottom;
            const bool tube = settings_.container == ContainerShape::tube;
            const double tube_diameter = settings_.tube_diameter;
            const double region = (tube ? 0.25 * std::numbers::pi * tube_diameter * tube_diameter
                                        : width_x * width_y) *
                                  fill_height;
            const std::string where =
                tube ? format("the tube of diameter %.4g m x %.4g m", tube_diameter, fill_height)
                     : format("%.4g x %.4g x %.4g m", width_x, width_y, fill_height);
            throw SetupError(format(
                "insertion: placed only %zu of %zu particles in the fill region %s (from "
                "insertion.fill_bottom = %.4g m to box.height = %.4g m) after %lld "
                "random tries; the requested cylinders would fill %.1f %% of it, and random "
                "placement of randomly oriented cylinders jams far below dense packing: raise "
                "box.height or lower particles.count",
                placed.size(), count, where.c_str(), insertion.fill_bottom, insertion.height,
                static_cast<long long>(attempts),
                100.0 * static_cast<double>(count) * volume(shape) / region));
        }
    }
    // Velocities drawn after all poses, per particle in id order.
    for (std::size_t k = 0; k < count; ++k) {
        const Vec3 direction = random_unit_vector(rng);
        const double speed = insertion.initial_speed * uniform01(rng);
        add_particle(shape, placed[k], speed * direction, {});
    }
}

double Simulation::relative_kinetic_energy() const {
    if (position_.empty()) return 0.0;
    const double g = norm(settings_.gravity) > 0.0 ? norm(settings_.gravity) : standard_gravity;
    const double scale = mean_mass_ * g * settings_.equivalent_diameter;
    return kinetic_energy_ / static_cast<double>(position_.size()) / scale;
}

double Simulation::next_skin() const {
    if (settings_.skin > 0.0) return settings_.skin;
    const std::size_t count = position_.size();
    const auto signed_count = static_cast<std::ptrdiff_t>(count);
    const double largest =
        count > 0 ? *std::max_element(bounding_radius_.begin(), bounding_radius_.end()) : 0.0;
    double fastest_squared = 0.0;  // a maximum: the same for any thread count
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : fastest_squared)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p)
        fastest_squared = std::max(fastest_squared, norm_squared(velocity_[p]));
    const double wanted =
        2.0 * skin_rebuild_steps * std::sqrt(fastest_squared) * settings_.time_step;
    const double skin =
        std::clamp(wanted, minimum_skin_fraction * largest, default_skin_fraction * largest);
    // The periodic grid needs each width >= 2 (2 r_max + skin); config validation only asks for
    // two bounding diameters, so in a box that narrow the skin shrinks to fit (down to 0: a
    // rebuild every step, still exact). A closed box has no periodic width.
    const PeriodicBox& box = settings_.box;
    if (!box.periodic_x && !box.periodic_y) return skin;
    const Vec3 size = box.size();
    const double room =
        0.5 * std::min(box.periodic_x ? size.x : size.y, box.periodic_y ? size.y : size.x) -
        2.0 * largest;
    return std::min(skin, std::max(0.0, 0.999 * room));
}

void Simulation::compute_forces() {
    const std::size_t count = position_.size();
    const auto signed_count = static_cast<std::ptrdiff_t>(count);
    const double dt = settings_.time_step;
    const Material material = settings_.material;
    const PeriodicBox box = settings_.box;

    // 2. Neighbour list, rebuilt only when the skin is used up.
    using clock = std::chrono::steady_clock;
    auto mark = clock::now();
    const auto lap = [&mark](double& seconds) {
        const auto now = clock::now();
        seconds += std::chrono::duration<double>(now - mark).count();
        mark = now;
    };
    if (grid_.needs_rebuild(position_)) {
        skin_ = next_skin();
        const bool carry = settings_.separation_cache && grid_built_ &&
                           candidate_hint_.size() == grid_.pairs().size();
        if (carry) {
            previous_candidates_ = grid_.pairs();
            std::swap(previous_hint_, candidate_hint_);
        }
        try {
            grid_.build(box, position_, bounding_radius_, skin_, threads_);
        } catch (const std::invalid_argument& error) {
            throw SetupError(error.what());
        }
        grid_built_ = true;
        ++rebuilds_;
        // The hints of the pairs in both lists, by one merge of the two sorted lists.
        const std::vector<CandidatePair>& fresh = grid_.pairs();
        candidate_hint_.assign(fresh.size(), SeparationHint{});
        if (carry) {
            std::size_t old = 0;
            for (std::size_t k = 0; k < fresh.size(); ++k) {
                while (old < previous_candidates_.size() &&
                       pair_less(previous_candidates_[old], fresh[k]))
                    ++old;
                if (old == previous_candidates_.size()) break;
                if (previous_candidates_[old].i == fresh[k].i &&
                    previous_candidates_[old].j == fresh[k].j)
                    candidate_hint_[k] = previous_hint_[old];
            }
        }
    }
    const std::vector<CandidatePair>& candidates = grid_.pairs();
    const auto candidate_count = static_cast<std::ptrdiff_t>(candidates.size());
    // After a restore (the hints are not in the state) or with the cache off: no hints.
    if (candidate_hint_.size() != candidates.size() || !settings_.separation_cache)
        candidate_hint_.assign(candidates.size(), SeparationHint{});
    lap(timings_.neighbor_search);

    // 3. Narrow phase per candidate, with the pair's separation hint (which cannot change the
    // result, only skip the search), in blocks of candidates taken dynamically by the threads.
    // Each block writes its touching pairs, in candidate order, packed at the front of its own
    // stretch of touching_: the merge below then reads them sequentially instead of picking ~1
    // in 10 out of a per-candidate array (a rod bed has 40-60 candidates per particle), which
    // was a cache miss per contact.

    // Each particle's unit axis once, as collide() would compute it for every pair it is in, and
    // how far its support extents can have moved since the last force computation.
    unit_axis_.resize(count);
    const bool warm_start =
        settings_.warm_start && settings_.flat_smoothing > 0.0 && last_position_.size() == count;
    motion_bound_.resize(count);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        unit_axis_[p] = normalized(axis(Pose{position_[p], orientation_[p]}));
        motion_bound_[p] =
            warm_start ? support_motion_bound(bounding_radius_[p],
                                              box.minimum_image(position_[p] - last_position_[p]),
                                              last_unit_axis_[p], unit_axis_[p])
                       : HUGE_VAL;
    }
    last_position_ = position_;
    last_unit_axis_ = unit_axis_;
    constexpr std::ptrdiff_t narrow_block = 256;
    const std::ptrdiff_t block_count = (candidate_count + narrow_block - 1) / narrow_block;
    touching_.resize(candidates.size());
    merge_offset_.assign(static_cast<std::size_t>(block_count) + 1, 0);
    const bool use_hints = settings_.separation_cache;
    const double smoothing = settings_.flat_smoothing;
    std::int64_t cached_separations = 0, warm_starts = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) \
    reduction(+ : cached_separations, warm_starts)
    for (std::ptrdiff_t b = 0; b < block_count; ++b) {
        const std::ptrdiff_t first = b * narrow_block;
        const std::ptrdiff_t end = std::min(candidate_count, first + narrow_block);
        std::ptrdiff_t packed = first;
        // The last step's contacts (sorted by (i, j), as the candidates are), walked alongside.
        auto last = contacts_.cbegin();
        if (warm_start && first < end)
            last = std::lower_bound(contacts_.cbegin(), contacts_.cend(), candidates[first],
                                    [](const PairContact& c, const CandidatePair& p) {
                                        return c.i < p.i || (c.i == p.i && c.j < p.j);
                                    });
        for (std::ptrdiff_t k = first; k < end; ++k) {
            const CandidatePair pair = candidates[k];
            const Vec3 x_i = position_[pair.i];
            const Vec3 x_j = x_i + box.minimum_image(position_[pair.j] - x_i);
            SeparationHint& hint = candidate_hint_[k];
            const SeparationHint before = hint;
            const Cylinder shape_i{radius_[pair.i], length_[pair.i]};
            const Cylinder shape_j{radius_[pair.j], length_[pair.j]};
            TouchingPair& out = touching_[packed];
            if (warm_start) {
                while (last != contacts_.cend() &&
                       (last->i < pair.i || (last->i == pair.i && last->j < pair.j)))
                    ++last;
                if (last != contacts_.cend() && last->i == pair.i && last->j == pair.j) {
                    out.warm = last->warm;
                    if (warm_smoothed_contact(shape_i, x_i, unit_axis_[pair.i], shape_j, x_j,
                                              unit_axis_[pair.j], last->geometry, out.warm,
                                              motion_bound_[pair.i] + motion_bound_[pair.j],
                                              smoothing, out.geometry)) {
                        out.i = pair.i;
                        out.j = pair.j;
                        ++packed;
                        ++warm_starts;
                        continue;
                    }
                }
            }
            const ContactGeometry geometry =
                smoothing > 0.0
                    ? smoothed_collide_with_axes(shape_i, x_i, unit_axis_[pair.i], shape_j, x_j,
                                                 unit_axis_[pair.j], hint, smoothing, &out.warm)
                    : collide_with_axes(shape_i, x_i, unit_axis_[pair.i], shape_j, x_j,
                                        unit_axis_[pair.j], hint);
            if (geometry.touching) {
                out.i = pair.i;
                out.j = pair.j;
                out.geometry = geometry;
                if (smoothing <= 0.0) out.warm = WarmStart{};  // the exact contact keeps none
                ++packed;
            }
            if (!use_hints) hint = SeparationHint{};
            // A nonzero hint left as it was proved the separation (or the bounding spheres were
            // apart); counted for the diagnostics only.
            if ((before.x != 0.0f || before.y != 0.0f || before.z != 0.0f) && before.x == hint.x &&
                before.y == hint.y && before.z == hint.z)
                ++cached_separations;
        }
        merge_offset_[b + 1] = static_cast<std::size_t>(packed - first);
    }
    lap(timings_.narrow_phase);
    ++timings_.force_computations;
    timings_.candidate_pairs += candidate_count;
    timings_.cached_separations += cached_separations;
    timings_.warm_starts += warm_starts;

    // Touching pairs in (i, j) order, with the history of the same pair from the last step
    // (both arrays sorted by (i, j)). A prefix sum over the blocks places their touching pairs,
    // and each block merges them with the previous contacts from the first one not below its
    // first pair, in parallel. Every contact lands in the same slot with the same history
    // whatever the blocks and threads (Chrono DEM-Engine style).
    std::swap(contacts_, previous_contacts_);
    for (std::ptrdiff_t b = 0; b < block_count; ++b) merge_offset_[b + 1] += merge_offset_[b];
    contacts_.resize(merge_offset_[block_count]);
    const auto before = [](const PairContact& c, const TouchingPair& p) {
        return c.i < p.i || (c.i == p.i && c.j < p.j);
    };
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t b = 0; b < block_count; ++b) {
        const std::size_t count_in_block = merge_offset_[b + 1] - merge_offset_[b];
        if (count_in_block == 0) continue;
        const TouchingPair* packed = touching_.data() + b * narrow_block;
        std::size_t slot = merge_offset_[b];
        auto old = std::lower_bound(previous_contacts_.begin(), previous_contacts_.end(), packed[0],
                                    before);
        for (std::size_t t = 0; t < count_in_block; ++t) {
            const TouchingPair& pair = packed[t];
            PairContact& contact = contacts_[slot++];
            contact.i = pair.i;
            contact.j = pair.j;
            contact.geometry = pair.geometry;
            contact.warm = pair.warm;
            while (old != previous_contacts_.end() && before(*old, pair)) ++old;
            contact.history_before =
                old != previous_contacts_.end() && old->i == pair.i && old->j == pair.j
                    ? old->force.history
                    : ContactHistory{};
        }
    }
    const auto contact_count = static_cast<std::ptrdiff_t>(contacts_.size());
    timings_.touching_pairs += contact_count;
    lap(timings_.contact_merge);

    // 4. Contact law per contact and against the floor.
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t k = 0; k < contact_count; ++k) {
        PairContact& c = contacts_[k];
        const Vec3 x_i = position_[c.i];
        const Vec3 x_j = x_i + box.minimum_image(position_[c.j] - x_i);
        const BodyState body_i{x_i, velocity_[c.i], angular_velocity_[c.i], inertia_[c.i].mass,
                               radius_[c.i]};
        const BodyState body_j{x_j, velocity_[c.j], angular_velocity_[c.j], inertia_[c.j].mass,
                               radius_[c.j]};
        c.force = contact_force(c.geometry, body_i, body_j, material, c.history_before, dt);
    }
    // Every particle against every wall, in parallel: its touching contacts packed at the front
    // of its own stretch of wall_found_, in (wall, feature) order.
    const std::size_t wall_count = container_.walls.size();
    const std::size_t wall_stretch = wall_count * max_wall_features;
    const Wall* walls = container_.walls.data();
    const double wall_smoothing = settings_.flat_smoothing;
    // A saddle's force is the elastic part of the contact law alone (walls/wall.hpp).
    Material elastic = material;
    elastic.normal_damping = elastic.tangential_damping = 0.0;
    elastic.sliding_friction = elastic.rolling_friction = 0.0;
    wall_found_.resize(count * wall_stretch);
    wall_contact_start_.assign(count + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        const Cylinder shape{radius_[p], length_[p]};
        const Pose pose{position_[p], orientation_[p]};
        WallContact* found = wall_found_.data() + p * wall_stretch;
        std::uint32_t touching = 0;
        for (std::size_t w = 0; w < wall_count; ++w) {
            if (!wall_may_touch(walls[w], position_[p], bounding_radius_[p])) continue;
            const WallContacts hits = collide_wall(shape, pose, walls[w], wall_smoothing);
            for (int k = 0; k < hits.count; ++k) {
                WallContact& c = found[touching++];
                c.particle = static_cast<std::int32_t>(p);
                c.wall = static_cast<std::int32_t>(w);
                c.feature = hits.feature[k];
                c.geometry = hits.contact[k];
                // The saddle's elastic force, kept in c.force until the contact's own is known.
                c.saddle_overlap = hits.saddle[k].touching ? hits.saddle[k].overlap : 0.0;
                c.force = c.saddle_overlap > 0.0
                              ? contact_force_wall(
                                    hits.saddle[k],
                                    BodyState{position_[p], velocity_[p], angular_velocity_[p],
                                              inertia_[p].mass, radius_[p]},
                                    WallState{}, elastic, ContactHistory{}, dt)
                              : ContactForce{};
            }
        }
        wall_contact_start_[p + 1] = touching;
    }
    for (std::size_t p = 0; p < count; ++p) wall_contact_start_[p + 1] += wall_contact_start_[p];
    // Placed in (particle, wall, feature) order, each with the history of the same key from the
    // last step's sorted array, and its force: every contact in the same slot with the same
    // history for any thread count.
    std::swap(wall_contacts_, previous_wall_contacts_);
    wall_contacts_.resize(wall_contact_start_[count]);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        const std::uint32_t first = wall_contact_start_[p], end = wall_contact_start_[p + 1];
        if (first == end) continue;
        const WallContact* found = wall_found_.data() + p * wall_stretch;
        auto old = std::lower_bound(previous_wall_contacts_.begin(), previous_wall_contacts_.end(),
                                    found[0], wall_contact_less);
        const BodyState body{position_[p], velocity_[p], angular_velocity_[p], inertia_[p].mass,
                             radius_[p]};
        for (std::uint32_t slot = first; slot < end; ++slot) {
            WallContact& c = wall_contacts_[slot];
            c = found[slot - first];
            while (old != previous_wall_contacts_.end() && wall_contact_less(*old, c)) ++old;
            c.history_before = old != previous_wall_contacts_.end() &&
                                       old->particle == c.particle && old->wall == c.wall &&
                                       old->feature == c.feature
                                   ? old->force.history
                                   : ContactHistory{};
            const ContactForce saddle = c.force;
            c.force =
                contact_force_wall(c.geometry, body, WallState{}, material, c.history_before, dt);
            if (c.saddle_overlap > 0.0) {  // pulls towards the wall where the saddle lies out
                c.force.force_on_i -= saddle.force_on_i;
                c.force.torque_on_i -= saddle.torque_on_i;
            }
        }
    }

    lap(timings_.contact_law);

    // 5. CSR index: for each particle its contacts in array order, built serially.
    particle_contact_start_.assign(count + 1, 0);
    for (const PairContact& c : contacts_) {
        ++particle_contact_start_[c.i + 1];
        ++particle_contact_start_[c.j + 1];
    }
    for (std::size_t p = 0; p < count; ++p)
        particle_contact_start_[p + 1] += particle_contact_start_[p];
    particle_contact_fill_.assign(particle_contact_start_.begin(),
                                  particle_contact_start_.end() - 1);
    particle_contact_entry_.resize(2 * contacts_.size());
    for (std::size_t k = 0; k < contacts_.size(); ++k) {
        const auto entry = static_cast<std::uint32_t>(2 * k);
        particle_contact_entry_[particle_contact_fill_[contacts_[k].i]++] = entry;
        particle_contact_entry_[particle_contact_fill_[contacts_[k].j]++] = entry + 1;
    }
    lap(timings_.contact_merge);
    const Vec3 gravity = settings_.gravity;
    const double damping = local_damping_active() ? settings_.local_damping : 0.0;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        Vec3 force = inertia_[p].mass * gravity;
        Vec3 torque{};
        for (std::uint32_t w = wall_contact_start_[p]; w < wall_contact_start_[p + 1]; ++w) {
            const ContactForce& f = wall_contacts_[w].force;
            force += f.force_on_i;
            // The first assigned rather than added to zero: the same bits as the floor-only
            // reduction of earlier versions, down to the sign of a zero torque.
            torque = w == wall_contact_start_[p] ? f.torque_on_i : torque + f.torque_on_i;
        }
        for (std::uint32_t e = particle_contact_start_[p]; e < particle_contact_start_[p + 1];
             ++e) {
            const std::uint32_t entry = particle_contact_entry_[e];
            const ContactForce& f = contacts_[entry >> 1].force;
            if ((entry & 1u) == 0) {
                force += f.force_on_i;
                torque += f.torque_on_i;
            } else {
                force -= f.force_on_i;
                torque += f.torque_on_j;
            }
        }
        if (damping > 0.0) {  // against the half-step velocities, as the kick will use them
            force = locally_damped(force, velocity_[p], damping);
            torque = locally_damped(torque, angular_velocity_[p], damping);
        }
        force_[p] = force;
        torque_[p] = torque;
    }

    max_overlap_ = 0.0;
    for (const PairContact& c : contacts_)
        max_overlap_ = std::max(max_overlap_, c.geometry.overlap);
    for (const WallContact& c : wall_contacts_)
        max_overlap_ = std::max(max_overlap_, c.geometry.overlap);
    forces_ready_ = true;
    lap(timings_.reduction);
}

void Simulation::update_kinetic_energy() {
    // Serial sum in id order: a parallel reduction would change the bits with the thread count,
    // and the settling decision depends on them.
    double total = 0.0;
    for (double e : kinetic_energy_of_) total += e;
    kinetic_energy_ = total;
}

void Simulation::check_safety() const {
    for (std::size_t p = 0; p < position_.size(); ++p) {
        if (!finite(position_[p]) || !finite(velocity_[p]) || !finite(angular_momentum_[p]) ||
            !finite(force_[p]) || !finite(torque_[p])) {
            throw SimulationError(
                format("non-finite state of particle %lld at step %lld (t = %.6g s)",
                       static_cast<long long>(id_[p]), static_cast<long long>(step_count_), time_),
                step_count_, id_[p], -1);
        }
    }
    const double limit = settings_.max_relative_overlap * smallest_dimension_;
    if (!(max_overlap_ > limit)) return;
    for (const PairContact& c : contacts_) {
        if (c.geometry.overlap > limit) {
            throw SimulationError(
                format("overlap %.6g m between particles %d and %d (%s) at step %lld (t = %.6g s) "
                       "exceeds %.2g of the smallest particle dimension %.6g m: the time step "
                       "%.3e s is too large for these impacts or the material too soft",
                       c.geometry.overlap, c.i, c.j,
                       std::string(scenario_name(c.geometry.scenario)).c_str(),
                       static_cast<long long>(step_count_), time_, settings_.max_relative_overlap,
                       smallest_dimension_, settings_.time_step),
                step_count_, c.i, c.j);
        }
    }
    for (const WallContact& c : wall_contacts_) {
        if (c.geometry.overlap > limit) {
            throw SimulationError(
                format("overlap %.6g m between particle %lld and the wall %s at step %lld (t = "
                       "%.6g s) exceeds %.2g of the smallest particle dimension %.6g m",
                       c.geometry.overlap, static_cast<long long>(id_[c.particle]),
                       container_.names[c.wall].c_str(), static_cast<long long>(step_count_), time_,
                       settings_.max_relative_overlap, smallest_dimension_),
                step_count_, id_[c.particle], -1);
        }
    }
}

void Simulation::step() {
    const std::size_t count = position_.size();
    const auto signed_count = static_cast<std::ptrdiff_t>(count);
    const double dt = settings_.time_step;
    if (!forces_ready_) compute_forces();  // the forces of the initial state, once

    const PeriodicBox box = settings_.box;
    auto start = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        const RigidBodyState state{position_[p], velocity_[p], orientation_[p],
                                   angular_momentum_[p]};
        const RigidBodyState next = first_half_step(state, inertia_[p], force_[p], torque_[p], dt);
        position_[p] = box.wrap(next.position);
        velocity_[p] = next.velocity;
        orientation_[p] = next.orientation;
        angular_momentum_[p] = next.angular_momentum;
        angular_velocity_[p] = angular_velocity_world(next, inertia_[p]);
    }

    timings_.integration +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    compute_forces();
    start = std::chrono::steady_clock::now();

#pragma omp parallel for schedule(static) num_threads(threads_)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        const RigidBodyState state{position_[p], velocity_[p], orientation_[p],
                                   angular_momentum_[p]};
        const RigidBodyState next = second_half_step(state, inertia_[p], force_[p], torque_[p], dt);
        velocity_[p] = next.velocity;
        angular_momentum_[p] = next.angular_momentum;
        angular_velocity_[p] = angular_velocity_world(next, inertia_[p]);
        kinetic_energy_of_[p] = cylpack::kinetic_energy(next, inertia_[p]);
    }
    ++step_count_;
    // t = n dt rather than a running sum, so a resumed run has the same clock bit for bit.
    time_ = static_cast<double>(step_count_) * dt;
    update_kinetic_energy();
    check_safety();
    timings_.integration +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool Simulation::settling_held() const {
    return hold_start_step_ >= 0 &&
           static_cast<double>(step_count_ - hold_start_step_) * settings_.time_step >=
               settings_.hold_time;
}

double Simulation::windowed_relative_kinetic_energy() const {
    return settling_window_sum_;
}

bool Simulation::local_damping_active() const {
    // Decided from the settling window as the last step left it: part of the saved state, so a
    // resumed run decides the same. Off until the window is full (the pour has not begun).
    return settings_.local_damping > 0.0 &&
           settling_window_count_ >= static_cast<std::int64_t>(settling_window_.size()) &&
           settling_window_sum_ < settings_.damping_onset;
}

std::string Simulation::settling_criterion() const {
    std::string text = format(
        "mean kinetic energy per particle, averaged over the last %zu steps (%.4g s), "
        "below %.3g m g d_p for %.4g s",
        settling_window_.size(), static_cast<double>(settling_window_.size()) * settings_.time_step,
        settings_.kinetic_energy_threshold, settings_.hold_time);
    if (settings_.local_damping > 0.0) {
        text += format(
            "; local damping %.3g of each force and torque while that mean is below "
            "%.3g m g d_p",
            settings_.local_damping, settings_.damping_onset);
    }
    return text;
}

bool Simulation::settled_now() {
    // The ring holds the last W relative kinetic energies; the mean is summed afresh in ring
    // order each step (W adds, nothing next to the narrow phase) so that no running sum drifts.
    const auto window = static_cast<std::int64_t>(settling_window_.size());
    settling_window_[static_cast<std::size_t>(settling_window_count_ % window)] =
        relative_kinetic_energy();
    ++settling_window_count_;
    if (settling_window_count_ < window) {
        hold_start_step_ = -1;
        return false;
    }
    double sum = 0.0;
    for (double e : settling_window_) sum += e;
    settling_window_sum_ = sum / static_cast<double>(window);
    if (settling_window_sum_ < settings_.kinetic_energy_threshold) {
        if (hold_start_step_ < 0) hold_start_step_ = step_count_;
        return settling_held();
    }
    hold_start_step_ = -1;
    return false;
}

SimulationState Simulation::state() const {
    SimulationState s;
    s.step_count = step_count_;
    s.time_step = settings_.time_step;
    s.radius = radius_;
    s.length = length_;
    s.position = position_;
    s.velocity = velocity_;
    s.angular_momentum = angular_momentum_;
    s.angular_velocity = angular_velocity_;
    s.orientation = orientation_;
    s.force = force_;
    s.torque = torque_;
    s.particle_kinetic_energy = kinetic_energy_of_;
    s.pair_contacts = contacts_;
    s.wall_contacts = wall_contacts_;
    s.forces_ready = forces_ready_;
    s.grid_built = grid_built_;
    s.skin = skin_;
    if (grid_built_) s.grid_positions_at_build = grid_.positions_at_build();
    s.neighbor_rebuilds = rebuilds_;
    s.kinetic_energy = kinetic_energy_;
    s.max_overlap = max_overlap_;
    s.settling_window = settling_window_;
    s.settling_window_count = settling_window_count_;
    s.settling_window_sum = settling_window_sum_;
    s.hold_start_step = hold_start_step_;
    return s;
}

void Simulation::restore(const SimulationState& s) {
    const auto refuse = [](const std::string& what) {
        throw std::invalid_argument("cannot restore the simulation state: " + what);
    };
    if (!position_.empty()) refuse("the simulation already has particles");
    if (s.time_step != settings_.time_step)
        refuse(format("its time step %.17g s differs from the settings' %.17g s", s.time_step,
                      settings_.time_step));
    if (s.step_count < 0) refuse("negative step count");
    const std::size_t n = s.position.size();
    const auto check_size = [&](std::size_t size, const char* name) {
        if (size != n) refuse(format("%s has %zu entries for %zu particles", name, size, n));
    };
    check_size(s.radius.size(), "radius");
    check_size(s.length.size(), "length");
    check_size(s.velocity.size(), "velocity");
    check_size(s.angular_momentum.size(), "angular_momentum");
    check_size(s.angular_velocity.size(), "angular_velocity");
    check_size(s.orientation.size(), "orientation");
    check_size(s.force.size(), "force");
    check_size(s.torque.size(), "torque");
    check_size(s.particle_kinetic_energy.size(), "particle_kinetic_energy");
    if (s.grid_built) check_size(s.grid_positions_at_build.size(), "grid_positions_at_build");
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        refuse("more particles than an int32 id holds");
    for (std::size_t k = 0; k < s.pair_contacts.size(); ++k) {
        const PairContact& c = s.pair_contacts[k];
        if (c.i < 0 || c.j <= c.i || static_cast<std::size_t>(c.j) >= n)
            refuse(format("pair contact %zu has ids (%d, %d) for %zu particles", k, c.i, c.j, n));
        if (k > 0) {
            const PairContact& b = s.pair_contacts[k - 1];
            if (!(b.i < c.i || (b.i == c.i && b.j < c.j)))
                refuse(format("pair contacts are not sorted by (i, j) at entry %zu", k));
        }
    }
    for (std::size_t k = 0; k < s.wall_contacts.size(); ++k) {
        const WallContact& c = s.wall_contacts[k];
        if (c.particle < 0 || static_cast<std::size_t>(c.particle) >= n || c.wall < 0 ||
            static_cast<std::size_t>(c.wall) >= container_.walls.size() || c.feature < 0 ||
            c.feature >= max_wall_features)
            refuse(
                format("wall contact %zu has particle %d, wall %d and feature %d for %zu "
                       "particles and %zu walls",
                       k, c.particle, c.wall, c.feature, n, container_.walls.size()));
        if (k > 0 && !wall_contact_less(s.wall_contacts[k - 1], c))
            refuse(format("wall contacts are not sorted by (particle, wall, feature) at entry %zu",
                          k));
    }
    for (std::size_t p = 0; p < n; ++p) {
        if (!(s.radius[p] > 0.0) || !(s.length[p] > 0.0))
            refuse(format("particle %zu has radius %.17g m and length %.17g m", p, s.radius[p],
                          s.length[p]));
    }
    // The grid build below must not throw once members have been taken over.
    if (!s.grid_positions_at_build.empty())
        check_size(s.grid_positions_at_build.size(), "grid_positions_at_build");
    for (std::size_t p = 0; p < n; ++p) {
        if (!finite(s.position[p]) ||
            (!s.grid_positions_at_build.empty() && !finite(s.grid_positions_at_build[p])))
            refuse(format("particle %zu has a non-finite position", p));
    }
    if (s.grid_built && !(std::isfinite(s.skin) && s.skin >= 0.0))
        refuse(format("neighbour skin %.17g m", s.skin));
    if (s.settling_window.size() != settling_window_.size())
        refuse(format("settling window of %zu entries, the settings give %zu",
                      s.settling_window.size(), settling_window_.size()));

    // All checked: from here on nothing throws except allocation.
    for (std::size_t p = 0; p < n; ++p) {
        add_particle(Cylinder{s.radius[p], s.length[p]}, Pose{s.position[p], s.orientation[p]});
    }
    velocity_ = s.velocity;
    angular_momentum_ = s.angular_momentum;
    angular_velocity_ = s.angular_velocity;
    force_ = s.force;
    torque_ = s.torque;
    kinetic_energy_of_ = s.particle_kinetic_energy;
    contacts_ = s.pair_contacts;
    wall_contacts_ = s.wall_contacts;
    if (s.forces_ready) {
        // The poses of the last force computation, as an uninterrupted run holds them.
        last_position_ = position_;
        last_unit_axis_.resize(n);
        for (std::size_t p = 0; p < n; ++p)
            last_unit_axis_[p] = normalized(axis(Pose{position_[p], orientation_[p]}));
    }
    skin_ = s.skin;
    grid_built_ = s.grid_built;
    if (grid_built_) {
        // The pair list is a pure function of the positions at the build, so this gives the
        // list the interrupted run held; needs_rebuild then compares against the same positions.
        grid_.build(settings_.box, s.grid_positions_at_build, bounding_radius_, skin_, threads_);
    }
    rebuilds_ = s.neighbor_rebuilds;
    forces_ready_ = s.forces_ready;
    step_count_ = s.step_count;
    time_ = static_cast<double>(step_count_) * settings_.time_step;
    kinetic_energy_ = s.kinetic_energy;
    max_overlap_ = s.max_overlap;
    settling_window_ = s.settling_window;
    settling_window_count_ = s.settling_window_count;
    settling_window_sum_ = s.settling_window_sum;
    hold_start_step_ = s.hold_start_step;
}

const WallContact* Simulation::find_wall_contact(std::size_t particle, std::size_t wall,
                                                 int feature) const {
    WallContact key;
    key.particle = static_cast<std::int32_t>(particle);
    key.wall = static_cast<std::int32_t>(wall);
    key.feature = feature;
    const auto at =
        std::lower_bound(wall_contacts_.begin(), wall_contacts_.end(), key, wall_contact_less);
    if (at == wall_contacts_.end() || wall_contact_less(key, *at)) return nullptr;
    return &*at;
}

ContactGeometry Simulation::wall_geometry(std::size_t particle, std::size_t wall) const {
    const WallContact* c = find_wall_contact(particle, wall);
    return c ? c->geometry : ContactGeometry{};
}

Scenario Simulation::scenario_of(const PairContact& c) const {
    const Vec3 x_i = position_[c.i];
    const Vec3 x_j = x_i + settings_.box.minimum_image(position_[c.j] - x_i);
    SeparationHint hint;
    const ContactGeometry exact = collide_with_axes(
        Cylinder{radius_[c.i], length_[c.i]}, x_i, normalized(axis(Pose{x_i, orientation_[c.i]})),
        Cylinder{radius_[c.j], length_[c.j]}, x_j, normalized(axis(Pose{x_j, orientation_[c.j]})),
        hint, false);
    // A smoothed contact can outlast the exact one by rounding as the bodies part.
    return exact.touching ? exact.scenario : c.geometry.scenario;
}

Progress Simulation::progress() const {
    Progress p;
    p.step = step_count_;
    p.time = time_;
    p.kinetic_energy = kinetic_energy_;
    p.relative_kinetic_energy = relative_kinetic_energy();
    p.pair_contacts = contacts_.size();
    p.wall_contacts = wall_contacts_.size();
    p.max_overlap = max_overlap_;
    return p;
}

std::optional<StopReason> Simulation::stop_before_step() const {
    // A run restored from a checkpoint taken when it had settled is finished already.
    if (settling_held()) return StopReason::settled;
    if (settings_.max_steps > 0 && step_count_ >= settings_.max_steps)
        return StopReason::step_limit;
    // The time limit in whole steps, so that it does not depend on rounding of a running sum.
    const auto time_steps =
        static_cast<std::int64_t>(std::ceil(settings_.max_time / settings_.time_step - 1e-9));
    if (step_count_ >= time_steps) return StopReason::time_limit;
    return std::nullopt;
}

RunSummary Simulation::run(const std::function<void(const Simulation&)>& after_step) {
    const auto start = std::chrono::steady_clock::now();
    RunSummary summary;
    const std::int64_t first_step = step_count_;
    while (true) {
        if (const std::optional<StopReason> stop = stop_before_step()) {
            summary.reason = *stop;
            break;
        }
        step();
        if (after_step) after_step(*this);
        if (settled_now()) {
            summary.reason = StopReason::settled;
            break;
        }
    }
    summary.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.steps = step_count_ - first_step;
    summary.total_steps = step_count_;
    summary.simulated_time = time_;
    if (summary.wall_time > 0.0) {
        summary.steps_per_second = static_cast<double>(summary.steps) / summary.wall_time;
        summary.particle_steps_per_second =
            summary.steps_per_second * static_cast<double>(position_.size());
    }
    const Progress p = progress();
    summary.max_overlap = max_overlap_;
    summary.kinetic_energy = kinetic_energy_;
    summary.relative_kinetic_energy = p.relative_kinetic_energy;
    summary.particle_count = position_.size();
    summary.pair_contacts = p.pair_contacts;
    summary.wall_contacts = p.wall_contacts;
    summary.neighbor_rebuilds = rebuilds_;
    return summary;
}

}  // namespace cylpack
