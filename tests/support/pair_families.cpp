// Random near-contact cylinder pairs per family (see pair_families.hpp for the distributions).
#include "support/pair_families.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "support/support_reference.hpp"

namespace cylpack::testing {
namespace {

constexpr double pi = std::numbers::pi;

using Rng = std::mt19937_64;

// SplitMix64 finaliser: decorrelates the per-pair seeds (seed, family, index) for mt19937_64.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

double uniform(Rng& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double log_uniform(Rng& rng, double lo, double hi) {
    return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}
bool coin(Rng& rng, double p = 0.5) {
    return uniform(rng, 0.0, 1.0) < p;
}

Vec3 random_unit(Rng& rng) {
    std::normal_distribution<double> normal;
    for (;;) {
        const Vec3 v{normal(rng), normal(rng), normal(rng)};
        if (norm(v) > 1e-6) return normalized(v);
    }
}
Quat random_rotation(Rng& rng) {
    std::normal_distribution<double> normal;
    return normalized(Quat{normal(rng), normal(rng), normal(rng), normal(rng)});
}
Vec3 random_perpendicular(Rng& rng, Vec3 axis) {
    for (;;) {
        const Vec3 v = reject(random_unit(rng), axis);
        if (norm(v) > 1e-3) return normalized(v);
    }
}
Vec3 axis_of(Quat q) {
    return rotate(q, Vec3{0.0, 0.0, 1.0});
}

Cylinder random_cylinder(Rng& rng, double volume_diameter, double min_ratio, double max_ratio) {
    return equal_volume_cylinder(volume_diameter, log_uniform(rng, min_ratio, max_ratio));
}

// Signed shift towards overlap, scaled by the smallest feature (see the header).
double random_shift(Rng& rng, double feature) {
    const double scale = 0.05 * feature;
    const double magnitude =
        coin(rng, 0.25) ? scale * log_uniform(rng, 1e-9, 1.0) : scale * uniform(rng, 1e-9, 1.0);
    return coin(rng) ? magnitude : -magnitude;
}

// Places j along unit u from x_i at the reference touching distance, then shifts it.
void place_along_ray(Rng& rng, GeneratedPair& g, Vec3 u) {
    CylinderPair& p = g.pair;
    const auto ref_i = reference::make_ref_cylinder(p.pose_i.position, p.pose_i.orientation,
                                                    p.cylinder_i.radius, p.cylinder_i.length);
    const auto ref_j = reference::make_ref_cylinder(Vec3{}, p.pose_j.orientation,
                                                    p.cylinder_j.radius, p.cylinder_j.length);
    const reference::RayTouch touch = reference::reference_touching_distance(ref_i, ref_j, u);
    g.tangent_position_j = p.pose_i.position + touch.distance * u;
    g.tangent_normal = touch.normal;
    g.shift_direction = u;
    g.shift = random_shift(rng, smallest_feature(p));
    p.pose_j.position = g.tangent_position_j - g.shift * u;
}

// Support point of a centred cylinder in unit direction w (a rim point for generic w).
Vec3 support_point(const Cylinder& c, Vec3 axis, Vec3 w) {
    const double along = dot(w, axis);
    return (0.5 * c.length * (along >= 0.0 ? 1.0 : -1.0)) * axis +
           c.radius * normalized(reject(w, axis));
}

// Places j so that the support points of i in w and of j in -w coincide: the plane through
// them perpendicular to w then separates the bodies, which touch there with normal w.
void place_by_support(Rng& rng, GeneratedPair& g, Vec3 w) {
    CylinderPair& p = g.pair;
    const Vec3 a_i = axis_of(p.pose_i.orientation);
    const Vec3 a_j = axis_of(p.pose_j.orientation);
    g.tangent_position_j = p.pose_i.position + support_point(p.cylinder_i, a_i, w) +
                           support_point(p.cylinder_j, a_j, w);
    g.tangent_normal = w;
    g.shift_direction = w;
    g.shift = random_shift(rng, smallest_feature(p));
    p.pose_j.position = g.tangent_position_j - g.shift * w;
}

// Approach directions for parallel-ish pairs: a third near broadside (band against band), a
// third random, a third near the axis (face against face or edge).
Vec3 parallel_approach(Rng& rng, Vec3 axis) {
    const double pick = uniform(rng, 0.0, 1.0);
    if (pick < 1.0 / 3.0) {
        const Vec3 side = random_perpendicular(rng, axis);
        return coin(rng) ? side : normalized(side + uniform(rng, -0.3, 0.3) * axis);
    }
    if (pick < 2.0 / 3.0) return random_unit(rng);
    return normalized((coin(rng) ? 1.0 : -1.0) * axis +
                      uniform(rng, 0.0, 0.5) * random_perpendicular(rng, axis));
}

void generate_into(GeneratedPair& g, Rng& rng, double dp) {
    CylinderPair& p = g.pair;
    p.pose_i.position = {uniform(rng, -5.0, 5.0) * dp, uniform(rng, -5.0, 5.0) * dp,
                         uniform(rng, -5.0, 5.0) * dp};
    switch (g.family) {
        case PairFamily::generic: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 6.0);
            p.pose_i.orientation = random_rotation(rng);
            p.pose_j.orientation = random_rotation(rng);
            place_along_ray(rng, g, random_unit(rng));
            break;
        }
        case PairFamily::parallel: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 6.0);
            // World-aligned axes are where a narrow phase's special cases usually live.
            static constexpr std::array<Quat, 3> aligned{
                Quat{1.0, 0.0, 0.0, 0.0},
                Quat{std::numbers::sqrt2 / 2, std::numbers::sqrt2 / 2, 0.0, 0.0},
                Quat{std::numbers::sqrt2 / 2, 0.0, std::numbers::sqrt2 / 2, 0.0}};
            p.pose_i.orientation = coin(rng, 0.3)
                                       ? aligned[static_cast<std::size_t>(uniform(rng, 0.0, 2.999))]
                                       : random_rotation(rng);
            p.pose_j.orientation = p.pose_i.orientation;
            place_along_ray(rng, g, parallel_approach(rng, axis_of(p.pose_i.orientation)));
            break;
        }
        case PairFamily::nearly_parallel: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 6.0);
            p.pose_i.orientation = random_rotation(rng);
            const double phi = uniform(rng, 0.0, 2.0 * pi);
            const Vec3 tilt_axis{std::cos(phi), std::sin(phi),
                                 0.0};  // body frame, perpendicular to z
            p.pose_j.orientation =
                normalized(p.pose_i.orientation *
                           quat_from_axis_angle(tilt_axis, log_uniform(rng, 1e-9, 1e-3)));
            place_along_ray(rng, g, parallel_approach(rng, axis_of(p.pose_i.orientation)));
            break;
        }
        case PairFamily::perpendicular: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 6.0);
            p.pose_i.orientation = random_rotation(rng);
            p.pose_j.orientation =
                normalized(p.pose_i.orientation * quat_from_axis_angle({1.0, 0.0, 0.0}, pi / 2) *
                           quat_from_axis_angle({0.0, 0.0, 1.0}, uniform(rng, 0.0, 2.0 * pi)));
            place_along_ray(rng, g, random_unit(rng));
            break;
        }
        case PairFamily::stacked_disks: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 0.5);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 0.5);
            p.pose_i.orientation = random_rotation(rng);
            p.pose_j.orientation = p.pose_i.orientation;
            if (coin(rng, 1.0 / 3.0)) {
                const double phi = uniform(rng, 0.0, 2.0 * pi);
                p.pose_j.orientation = normalized(
                    p.pose_i.orientation * quat_from_axis_angle({std::cos(phi), std::sin(phi), 0.0},
                                                                log_uniform(rng, 1e-9, 1e-2)));
            }
            const Vec3 a = axis_of(p.pose_i.orientation);
            const double side = coin(rng) ? 1.0 : -1.0;
            Vec3 u = side * a;  // coaxial
            if (coin(rng, 2.0 / 3.0)) {
                const double lateral =
                    uniform(rng, 0.0, 0.95) * (p.cylinder_i.radius + p.cylinder_j.radius);
                const double axial = 0.5 * (p.cylinder_i.length + p.cylinder_j.length);
                u = normalized(side * axial * a + lateral * random_perpendicular(rng, a));
            }
            place_along_ray(rng, g, u);
            break;
        }
        case PairFamily::edge_on_edge: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 6.0);
            p.pose_i.orientation = random_rotation(rng);
            p.pose_j.orientation = random_rotation(rng);
            const Vec3 a_i = axis_of(p.pose_i.orientation);
            const Vec3 a_j = axis_of(p.pose_j.orientation);
            // A normal well inside both rims' normal cones, so both supports are rim points.
            Vec3 w;
            do {
                w = random_unit(rng);
            } while (std::fabs(dot(w, a_i)) < 0.1 || std::fabs(dot(w, a_i)) > 0.995 ||
                     std::fabs(dot(w, a_j)) < 0.1 || std::fabs(dot(w, a_j)) > 0.995);
            place_by_support(rng, g, w);
            break;
        }
        case PairFamily::disk_straddling_edge: {
            p.cylinder_i = random_cylinder(rng, dp, 0.1, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 0.1, 0.3);
            p.pose_i.orientation = random_rotation(rng);
            const Vec3 a_i = axis_of(p.pose_i.orientation);
            const Vec3 radial = random_perpendicular(rng, a_i);
            const Vec3 tangent = cross(a_i, radial);
            const double face = coin(rng) ? 1.0 : -1.0;
            const double theta = uniform(rng, 0.05, pi / 2 - 0.05);
            const Vec3 w = normalized(std::cos(theta) * face * a_i + std::sin(theta) * radial);
            // The disk's axis along the edge tangent (its band across the edge), or turned
            // about w by a little, which keeps the band touching the edge.
            Vec3 a_j = tangent;
            if (coin(rng)) {
                const double tilt = log_uniform(rng, 1e-6, 1e-1);
                a_j = std::cos(tilt) * tangent + std::sin(tilt) * cross(w, tangent);
            }
            p.pose_j.orientation =
                normalized(quat_from_z_to(normalized(a_j)) *
                           quat_from_axis_angle({0.0, 0.0, 1.0}, uniform(rng, 0.0, 2.0 * pi)));
            place_by_support(rng, g, w);
            break;
        }
        case PairFamily::crossing_rods: {
            p.cylinder_i = random_cylinder(rng, dp, 2.0, 6.0);
            p.cylinder_j = random_cylinder(rng, dp, 2.0, 6.0);
            p.pose_i.orientation = random_rotation(rng);
            const Vec3 a_i = axis_of(p.pose_i.orientation);
            const double crossing_angle = uniform(rng, pi / 9.0, pi / 2.0);
            const Vec3 a_j_target = std::cos(crossing_angle) * a_i +
                                    std::sin(crossing_angle) * random_perpendicular(rng, a_i);
            p.pose_j.orientation =
                normalized(quat_from_z_to(normalized(a_j_target)) *
                           quat_from_axis_angle({0.0, 0.0, 1.0}, uniform(rng, 0.0, 2.0 * pi)));
            const Vec3 a_j = axis_of(p.pose_j.orientation);
            // Axis points near the ends (some just past them, so the rims and faces take part),
            // offset along the common perpendicular by the sum of the radii.
            const double s_i =
                (coin(rng) ? 0.5 : -0.5) * p.cylinder_i.length * uniform(rng, 0.6, 1.05);
            const double s_j =
                (coin(rng) ? 0.5 : -0.5) * p.cylinder_j.length * uniform(rng, 0.6, 1.05);
            const Vec3 m = (coin(rng) ? 1.0 : -1.0) * normalized(cross(a_i, a_j));
            place_along_ray(rng, g,
                            normalized(s_i * a_i - s_j * a_j +
                                       (p.cylinder_i.radius + p.cylinder_j.radius) * m));
            break;
        }
    }
}

}  // namespace

std::string_view family_name(PairFamily family) {
    switch (family) {
        case PairFamily::generic:
            return "generic";
        case PairFamily::parallel:
            return "parallel";
        case PairFamily::nearly_parallel:
            return "nearly_parallel";
        case PairFamily::perpendicular:
            return "perpendicular";
        case PairFamily::stacked_disks:
            return "stacked_disks";
        case PairFamily::edge_on_edge:
            return "edge_on_edge";
        case PairFamily::disk_straddling_edge:
            return "disk_straddling_edge";
        case PairFamily::crossing_rods:
            return "crossing_rods";
    }
    return "unknown";
}

std::string contact_input_row(std::size_t id, const CylinderPair& p) {
    char line[1024];
    std::snprintf(line, sizeof line,
                  "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                  id, p.pose_i.position.x, p.pose_i.position.y, p.pose_i.position.z,
                  p.pose_i.orientation.w, p.pose_i.orientation.x, p.pose_i.orientation.y,
                  p.pose_i.orientation.z, p.cylinder_i.radius, p.cylinder_i.length,
                  p.pose_j.position.x, p.pose_j.position.y, p.pose_j.position.z,
                  p.pose_j.orientation.w, p.pose_j.orientation.x, p.pose_j.orientation.y,
                  p.pose_j.orientation.z, p.cylinder_j.radius, p.cylinder_j.length);
    return line;
}

double smallest_feature(const CylinderPair& pair) {
    return std::min({pair.cylinder_i.radius, pair.cylinder_i.length, pair.cylinder_j.radius,
                     pair.cylinder_j.length});
}

GeneratedPair generate_pair(PairFamily family, std::size_t index, std::uint64_t seed,
                            double volume_diameter) {
    Rng rng(mix(mix(seed ^ (static_cast<std::uint64_t>(family) << 56)) + index));
    GeneratedPair g;
    g.family = family;
    g.index = index;
    generate_into(g, rng, volume_diameter);
    return g;
}

std::vector<GeneratedPair> generate_pairs(PairFamily family, std::size_t count, std::uint64_t seed,
                                          double volume_diameter) {
    std::vector<GeneratedPair> pairs(count);
    const auto n = static_cast<long>(count);
#pragma omp parallel for schedule(dynamic, 64)
    for (long k = 0; k < n; ++k)
        pairs[static_cast<std::size_t>(k)] =
            generate_pair(family, static_cast<std::size_t>(k), seed, volume_diameter);
    return pairs;
}

}  // namespace cylpack::testing
