// Deterministic generators of random cylinder pairs near contact, by family of configuration.
//
// Sizes: equal-volume cylinders (the paper's and the engine's convention, V = pi d_p^3 / 4 with
// d_p = 10 mm unless told otherwise); L/D of each cylinder drawn independently, log-uniform over
// the family's range (0.1 to 6 unless the family needs disks or rods).
//
// Near contact: j is first placed exactly tangent to i, either along a ray from x_i at the
// reference touching distance (support_reference), or by making the support points of i and j in
// a chosen normal w coincide (for features the ray cannot aim at: rims, a disk on an edge). Then
// j is moved by `shift` along the placement direction towards i: shift > 0 overlaps, < 0
// separates. |shift| is up to 5% of min(R_i, L_i, R_j, L_j): uniform in three draws out of four,
// log-uniform down to 1e-9 of that in the fourth (shallow contacts, where loose GJK tolerances
// fail, and a few inside the 1e-9 d_p tangency band); the sign is + or - with equal odds, so
// about half the pairs overlap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/cylinder.hpp"

namespace cylpack::testing {

struct CylinderPair {
    Cylinder cylinder_i;
    Pose pose_i;
    Cylinder cylinder_j;
    Pose pose_j;
};

enum class PairFamily : std::uint8_t {
    generic,               // random axes, random approach direction
    parallel,              // a_j = a_i exactly (same quaternion), some along world axes
    nearly_parallel,       // a_j tilted from a_i by 1e-9 ... 1e-3 rad
    perpendicular,         // a_j perpendicular to a_i
    stacked_disks,         // disks face to face, coaxial or laterally offset, some slightly tilted
    edge_on_edge,          // rim point against rim point
    disk_straddling_edge,  // thin disk j whose band lies across an edge of i (both rims touch)
    crossing_rods,         // skew rods crossing near their ends
};

inline constexpr std::array<PairFamily, 8> all_pair_families{PairFamily::generic,
                                                             PairFamily::parallel,
                                                             PairFamily::nearly_parallel,
                                                             PairFamily::perpendicular,
                                                             PairFamily::stacked_disks,
                                                             PairFamily::edge_on_edge,
                                                             PairFamily::disk_straddling_edge,
                                                             PairFamily::crossing_rods};

std::string_view family_name(PairFamily family);

struct GeneratedPair {
    CylinderPair pair;
    PairFamily family = PairFamily::generic;
    std::size_t index = 0;    // within the family
    Vec3 tangent_position_j;  // where j touched i exactly, before the shift (m)
    Vec3 shift_direction;     // unit; pose_j.position = tangent_position_j - shift * this
    Vec3 tangent_normal;      // contact normal at the exact tangency, i towards j
    double shift = 0.0;       // m, > 0 towards overlap
};

// min(R_i, L_i, R_j, L_j): the smallest feature of the pair, which sets the overlap scale.
double smallest_feature(const CylinderPair& pair);

// The pair as one row of `cylpack contact` input (id,xi,...,Lj, 17 digits), to replay a failure.
std::string contact_input_row(std::size_t id, const CylinderPair& pair);

// `count` pairs of one family; pair k depends only on (family, seed, k), so any subset can be
// regenerated alone and the generation may run in parallel.
std::vector<GeneratedPair> generate_pairs(PairFamily family, std::size_t count, std::uint64_t seed,
                                          double volume_diameter = 0.01);

// Pair k alone (what generate_pairs computes for index k).
GeneratedPair generate_pair(PairFamily family, std::size_t index, std::uint64_t seed,
                            double volume_diameter = 0.01);

}  // namespace cylpack::testing
