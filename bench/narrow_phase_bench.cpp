// Time per pair of the cylinder-cylinder and cylinder-plane narrow phase, by contact family.
//
// Each family is a fixed set of 4096 pairs built once (seeded), cycled through so that branch
// prediction cannot learn one pose. Run: build/narrow_phase_bench --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true (medians are what bench/README.md records).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "contact/cylinder_plane.hpp"

namespace cylpack {
namespace {

struct Pair {
    Cylinder cylinder_i, cylinder_j;
    Pose pose_i, pose_j;
};

constexpr int pairs_per_family = 4096;
constexpr double volume_diameter = 0.01;

Vec3 random_unit(std::mt19937_64& rng) {
    std::normal_distribution<double> normal(0.0, 1.0);
    return normalized(Vec3{normal(rng), normal(rng), normal(rng)});
}

Quat random_orientation(std::mt19937_64& rng) {
    return quat_from_z_to(random_unit(rng));
}

// Places j along a random direction from i at the centre distance where the pair first touches
// (bisection on collide), then moves it in by `depth_fraction` of min(R, L) to make an overlap.
Pair near_contact(std::mt19937_64& rng, Cylinder ci, Quat qi, Cylinder cj, Quat qj, Vec3 direction,
                  double depth_fraction) {
    Pair pair{ci, cj, {{0, 0, 0}, qi}, {{0, 0, 0}, qj}};
    double inside = 0.0, outside = bounding_radius(ci) + bounding_radius(cj) + 1e-6;
    for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (inside + outside);
        pair.pose_j.position = mid * direction;
        (collide(ci, pair.pose_i, cj, pair.pose_j).touching ? inside : outside) = mid;
    }
    const double scale =
        std::fmin(std::fmin(ci.radius, ci.length), std::fmin(cj.radius, cj.length));
    pair.pose_j.position = (outside - depth_fraction * scale) * direction;
    (void)rng;
    return pair;
}

std::vector<Pair> make_family(int family) {
    std::mt19937_64 rng(12345 + static_cast<unsigned>(family));
    std::uniform_real_distribution<double> log_ratio(std::log(0.15), std::log(5.5));
    std::uniform_real_distribution<double> depth(0.0, 0.02);
    std::vector<Pair> pairs;
    pairs.reserve(pairs_per_family);
    const Vec3 z{0, 0, 1};
    while (static_cast<int>(pairs.size()) < pairs_per_family) {
        const Cylinder ci = equal_volume_cylinder(volume_diameter, std::exp(log_ratio(rng)));
        const Cylinder cj = equal_volume_cylinder(volume_diameter, std::exp(log_ratio(rng)));
        const double reach = bounding_radius(ci) + bounding_radius(cj);
        switch (family) {
            case 0: {  // far apart: rejected by the bounding spheres
                const Vec3 x = (1.05 + depth(rng) * 20.0) * reach * random_unit(rng);
                pairs.push_back(
                    {ci, cj, {{}, random_orientation(rng)}, {x, random_orientation(rng)}});
                break;
            }
            case 1:  // bounding spheres overlap, bodies just apart
                pairs.push_back(near_contact(rng, ci, random_orientation(rng), cj,
                                             random_orientation(rng), random_unit(rng),
                                             -depth(rng)));
                break;
            case 2:  // random orientations, touching (the mix a poured bed produces)
                pairs.push_back(near_contact(rng, ci, random_orientation(rng), cj,
                                             random_orientation(rng), random_unit(rng),
                                             depth(rng)));
                break;
            case 3:  // stacked parallel disks: face-face
                pairs.push_back(near_contact(rng, ci, Quat{}, cj, Quat{},
                                             normalized(Vec3{0.2 * depth(rng), 0.0, 1.0}),
                                             depth(rng)));
                break;
            case 4: {  // parallel side by side: band-band-parallel
                pairs.push_back(near_contact(rng, ci, Quat{}, cj, Quat{},
                                             normalized(Vec3{1.0, 0.3, 0.0}), depth(rng)));
                break;
            }
            case 5: {  // crossed rods: band-band-skewed
                const Quat qj = quat_from_z_to({1, 0, 0});
                pairs.push_back(near_contact(rng, ci, Quat{}, cj, qj, normalized(Vec3{0, 1, 0.01}),
                                             depth(rng)));
                break;
            }
            case 6: {  // a tilted cylinder's edge on a face: face-edge
                const Quat qj = quat_from_z_to(normalized(Vec3{1, 0, 2}));
                pairs.push_back(near_contact(rng, ci, Quat{}, cj, qj, z, depth(rng)));
                break;
            }
            default: {  // edge against edge: rims facing along a diagonal
                const Quat qj = quat_from_z_to(normalized(Vec3{0.3, 1, 0.5}));
                const Vec3 direction =
                    normalized(Vec3{ci.radius, 0.1 * ci.radius, 0.5 * ci.length});
                pairs.push_back(near_contact(rng, ci, Quat{}, cj, qj, direction, depth(rng)));
                break;
            }
        }
    }
    return pairs;
}

const char* const family_names[] = {"separated_far", "separated_near", "touching_random",
                                    "stacked_disks", "parallel_bands", "crossed_rods",
                                    "edge_on_face",  "edge_on_edge"};

void cylinder_pair(benchmark::State& state) {
    const int family = static_cast<int>(state.range(0));
    const std::vector<Pair> pairs = make_family(family);
    std::size_t k = 0, touching = 0;
    for (auto _ : state) {
        const Pair& p = pairs[k];
        const ContactGeometry contact = collide(p.cylinder_i, p.pose_i, p.cylinder_j, p.pose_j);
        benchmark::DoNotOptimize(contact);
        touching += contact.touching;
        k = (k + 1) % pairs.size();
    }
    state.SetLabel(family_names[family]);
    state.counters["touching_fraction"] =
        static_cast<double>(touching) / static_cast<double>(state.iterations());
}
BENCHMARK(cylinder_pair)->DenseRange(0, 7);

void cylinder_wall(benchmark::State& state) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> height(-0.002, 0.006);
    std::vector<Pose> poses(pairs_per_family);
    for (Pose& pose : poses) pose = {{0, 0, height(rng)}, random_orientation(rng)};
    const Cylinder c = equal_volume_cylinder(volume_diameter, 1.0);
    const Plane floor{{0, 0, 0}, {0, 0, 1}};
    std::size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(collide(c, poses[k], floor));
        k = (k + 1) % poses.size();
    }
}
BENCHMARK(cylinder_wall);

}  // namespace
}  // namespace cylpack
