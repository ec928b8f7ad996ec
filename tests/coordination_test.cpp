// Coordination number and contact-scenario fractions against hand-counted contact lists.
#include "analysis/coordination.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "support/pair_families.hpp"
#include "support/support_reference.hpp"
#include "support/surface_sampling.hpp"

namespace cylpack::analysis {
namespace {

ContactRecord contact(int i, int j, Scenario scenario, double point_z = 0.0) {
    ContactRecord c;
    c.i = i;
    c.j = j;
    c.scenario = scenario;
    c.point = {0.0, 0.0, point_z};
    return c;
}

// Five particles: 0, 1, 2 in the slab [1, 2), 3 below it, 4 above it.
const std::vector<Vec3> positions = {
    {0.0, 0.0, 1.2}, {0.1, 0.0, 1.5}, {0.2, 0.0, 1.9}, {0.3, 0.0, 0.5}, {0.4, 0.0, 2.5}};

TEST(Coordination, CountsDistinctPartnersAndSkipsWall) {
    const std::vector<ContactRecord> contacts = {
        contact(0, 1, Scenario::face_face),
        contact(0, 2, Scenario::band_edge),
        contact(1, 2, Scenario::edge_edge),
        contact(2, 3, Scenario::face_edge),
        contact(0, wall_id, Scenario::face_plane),
        contact(3, wall_id, Scenario::edge_plane),
        contact(3, 4, Scenario::face_band),
        contact(4, 3, Scenario::face_band),  // one pair twice
        contact(2, 4, Scenario::band_band_skewed)};
    EXPECT_EQ(contact_partner_counts(contacts, positions.size()),
              (std::vector<int>{2, 2, 4, 2, 2}));

    const CoordinationStatistics s = coordination_statistics(positions, contacts, Slab{1.0, 2.0});
    EXPECT_EQ(s.particle_count, 3);
    EXPECT_DOUBLE_EQ(s.mean_coordination, 8.0 / 3.0);
    EXPECT_EQ(s.count_by_coordination, (std::vector<int>{0, 0, 2, 0, 1}));
    ASSERT_EQ(s.fraction_by_coordination.size(), 5u);
    EXPECT_DOUBLE_EQ(s.fraction_by_coordination[2], 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(s.fraction_by_coordination[4], 1.0 / 3.0);
    // CN = 2, 2, 4: variance 8/9.
    EXPECT_NEAR(s.standard_deviation, std::sqrt(8.0 / 9.0), 1e-12);
    EXPECT_EQ(s.rattler_count, 0);
}

TEST(Coordination, RattlersAndEmptySlab) {
    const std::vector<ContactRecord> contacts = {contact(3, 4, Scenario::face_face),
                                                 contact(0, wall_id, Scenario::face_plane)};
    const CoordinationStatistics s = coordination_statistics(positions, contacts, Slab{1.0, 2.0});
    EXPECT_EQ(s.particle_count, 3);
    EXPECT_EQ(s.rattler_count, 3);
    EXPECT_DOUBLE_EQ(s.mean_coordination, 0.0);
    EXPECT_EQ(s.count_by_coordination, (std::vector<int>{3}));

    const CoordinationStatistics empty =
        coordination_statistics(positions, contacts, Slab{10.0, 11.0});
    EXPECT_EQ(empty.particle_count, 0);
    EXPECT_TRUE(empty.count_by_coordination.empty());
}

TEST(Coordination, RejectsIdsOutsideThePacking) {
    const std::vector<ContactRecord> bad = {contact(0, 7, Scenario::face_face)};
    EXPECT_THROW(contact_partner_counts(bad, positions.size()), std::invalid_argument);
    const std::vector<ContactRecord> self = {contact(2, 2, Scenario::face_face)};
    EXPECT_THROW(contact_partner_counts(self, positions.size()), std::invalid_argument);
}

TEST(ScenarioFractions, CountsContactsWhosePointIsInTheSlab) {
    const Slab slab{1.0, 2.0};
    std::vector<ContactRecord> contacts = {
        contact(0, 1, Scenario::face_edge, 1.1), contact(0, 2, Scenario::face_edge, 1.2),
        contact(1, 2, Scenario::face_edge, 1.3), contact(2, 3, Scenario::band_edge, 1.4),
        contact(2, 4, Scenario::band_band_parallel, 1.5),
        contact(1, 4, Scenario::band_band_skewed, 1.6),
        contact(0, 4, Scenario::band_band_skewed, 1.7), contact(1, 3, Scenario::face_face, 1.8),
        contact(0, 3, Scenario::face_band, 1.9), contact(3, 4, Scenario::edge_edge, 1.0),
        // Outside the slab: the top edge is open, and below.
        contact(0, 1, Scenario::face_face, 2.0), contact(0, 1, Scenario::face_face, 0.9),
        // Wall contacts never count, even with a pair label.
        contact(0, wall_id, Scenario::face_plane, 1.5),
        contact(1, wall_id, Scenario::face_face, 1.5),
        // A particle pair without a pair label is reported, not counted.
        contact(2, 3, Scenario::none, 1.5)};
    const ScenarioFractions f = scenario_fractions(contacts, slab);
    EXPECT_EQ(f.total_contacts, 10);
    EXPECT_EQ(f.unlabelled_contacts, 1);
    EXPECT_EQ(f.face_edge_count, 3);
    EXPECT_EQ(f.band_edge_count, 1);
    EXPECT_EQ(f.band_band_count, 3);
    EXPECT_EQ(f.band_band_parallel_count, 1);
    EXPECT_EQ(f.band_band_skewed_count, 2);
    EXPECT_EQ(f.face_face_count, 1);
    EXPECT_EQ(f.face_band_count, 1);
    EXPECT_EQ(f.edge_edge_count, 1);
    EXPECT_DOUBLE_EQ(f.face_edge, 0.3);
    EXPECT_DOUBLE_EQ(f.band_band, 0.3);
    EXPECT_DOUBLE_EQ(f.band_band_parallel + f.band_band_skewed, f.band_band);
    EXPECT_NEAR(f.face_face + f.face_band + f.face_edge + f.band_band + f.band_edge + f.edge_edge,
                1.0, 1e-15);
}

// Gap-tolerant CN against gaps set by hand: a stacked pair (faces g0 apart) and a side-by-side
// pair (bands g0 apart) count as neighbours exactly for gaps above g0; the side-by-side pair
// straddles the periodic x boundary, which must not matter.
TEST(CoordinationWithinGap, CountsPairsExactlyFromTheirGap) {
    const Cylinder c{0.005, 0.01};
    const double g0 = 3e-5, width = 0.1;
    const Quat up = quat_from_z_to({0, 0, 1});
    const std::vector<Cylinder> shapes(4, c);
    const std::vector<Pose> poses = {
        {{0.05, 0.05, 0.005}, up},
        {{0.05, 0.05, 0.015 + g0}, up},                     // on 0, faces g0 apart
        {{0.002, 0.02, 0.005}, up},                         // beside 3 across x = 0:
        {{width + 0.002 - (0.01 + g0), 0.02, 0.005}, up}};  // centres 2 R + g0 apart
    const Slab all{0.0, 1.0};
    const std::vector<double> gaps = {0.0, 0.5 * g0, 0.99 * g0, 1.01 * g0, 3.0 * g0};
    const std::vector<std::optional<double>> mean =
        mean_coordination_within_gaps(shapes, poses, width, width, all, gaps);
    ASSERT_EQ(mean.size(), gaps.size());
    for (const std::optional<double>& m : mean) ASSERT_TRUE(m.has_value());
    EXPECT_EQ(*mean[0], 0.0);
    EXPECT_EQ(*mean[1], 0.0);
    EXPECT_EQ(*mean[2], 0.0);
    EXPECT_EQ(*mean[3], 1.0);  // every particle has its one partner
    EXPECT_EQ(*mean[4], 1.0);
    // Only particles with their centre in the slab are averaged: 1 alone (partner 0).
    const auto slab_only = mean_coordination_within_gaps(shapes, poses, width, width, {0.012, 1.0},
                                                         std::vector<double>{1.01 * g0});
    ASSERT_TRUE(slab_only[0].has_value());
    EXPECT_EQ(*slab_only[0], 1.0);
}

// A gap is left without a value exactly where the grown cylinders' bounding radius r exceeds a
// quarter of the box width: R = 5 mm, L = 10 mm grown by g/2 and g give r = (5 mm + g/2) sqrt 2,
// so a 28.5 mm box holds g up to 2 (28.5 / (4 sqrt 2) - 5 mm) = 0.0771 mm.
TEST(CoordinationWithinGap, GapsTheBoxCannotHoldHaveNoValue) {
    const std::vector<Cylinder> shapes(2, Cylinder{0.005, 0.01});
    const Quat up = quat_from_z_to({0, 0, 1});
    // Stacked, faces 0.05 mm apart.
    const std::vector<Pose> poses = {{{0.01, 0.01, 0.005}, up}, {{0.01, 0.01, 0.01505}, up}};
    const double limit = 2.0 * (0.0285 / (4.0 * std::sqrt(2.0)) - 0.005);
    const std::vector<double> gaps = {0.99 * limit, 1.01 * limit, 0.0};
    const auto mean =
        mean_coordination_within_gaps(shapes, poses, 0.0285, 0.0285, {0.0, 1.0}, gaps);
    ASSERT_EQ(mean.size(), 3u);
    ASSERT_TRUE(mean[0].has_value());
    EXPECT_EQ(*mean[0], 1.0);  // 0.0763 mm > 0.05 mm: neighbours
    EXPECT_FALSE(mean[1].has_value());
    ASSERT_TRUE(mean[2].has_value());
    EXPECT_EQ(*mean[2], 0.0);
}

// The candidate search misses no pair: on a random loose cloud, counts per gap equal an O(N^2)
// loop over every pair at the minimum image with the same grown cylinders.
TEST(CoordinationWithinGap, MatchesAllPairsBruteForce) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double width = 0.06;
    std::vector<Cylinder> shapes;
    std::vector<Pose> poses;
    for (int k = 0; k < 150; ++k) {
        shapes.push_back({0.004 + 0.002 * unit(rng), 0.003 + 0.012 * unit(rng)});
        const Vec3 axis = normalized(Vec3{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5});
        poses.push_back(
            {{width * unit(rng), width * unit(rng), 0.05 * unit(rng)}, quat_from_z_to(axis)});
    }
    const std::vector<double> gaps = {0.0, 5e-4, 2e-3};
    const Slab slab{0.01, 0.04};
    const std::vector<std::optional<double>> mean =
        mean_coordination_within_gaps(shapes, poses, width, width, slab, gaps);
    for (const std::optional<double>& m : mean) ASSERT_TRUE(m.has_value());
    for (std::size_t g = 0; g < gaps.size(); ++g) {
        std::vector<int> partners(shapes.size(), 0);
        for (std::size_t i = 0; i < shapes.size(); ++i) {
            for (std::size_t j = i + 1; j < shapes.size(); ++j) {
                Vec3 d = poses[j].position - poses[i].position;
                d.x -= width * std::round(d.x / width);
                d.y -= width * std::round(d.y / width);
                const Cylinder a{shapes[i].radius + 0.5 * gaps[g], shapes[i].length + gaps[g]};
                const Cylinder b{shapes[j].radius + 0.5 * gaps[g], shapes[j].length + gaps[g]};
                if (collide(a, poses[i], b, Pose{poses[i].position + d, poses[j].orientation})
                        .touching) {
                    ++partners[i];
                    ++partners[j];
                }
            }
        }
        double sum = 0.0;
        int members = 0;
        for (std::size_t k = 0; k < shapes.size(); ++k) {
            if (!slab.contains(poses[k].position.z)) continue;
            sum += partners[k];
            ++members;
        }
        ASSERT_GT(members, 0);
        EXPECT_DOUBLE_EQ(*mean[g], sum / members) << "gap " << gaps[g];
        if (g > 0) {
            EXPECT_GE(*mean[g], *mean[g - 1]);
        }
    }
    EXPECT_GT(*mean[2], *mean[0]);  // the cloud is dense enough for the gaps to matter
}

// Across a rim the rule admits more than the gap: two equal cylinders with parallel axes whose
// rims face each other corner to corner, the closest points (R, 0, L/2) of i and (R + s/sqrt2, 0,
// L/2 + s/sqrt2) of j, are s apart; grown by g/2 (radius) and g/2 (each face), they overlap in x
// and in z exactly while s / sqrt2 < g, i.e. s < sqrt2 g, not s < g.
TEST(CoordinationWithinGap, RimToRimCountsUpToSqrtTwoTimesTheGap) {
    const Cylinder c{0.005, 0.01};
    const double g = 1e-4, width = 0.1;
    const Quat up = quat_from_z_to({0, 0, 1});
    const std::vector<Cylinder> shapes(2, c);
    const auto mean_at = [&](double s) {
        const double step = s / std::numbers::sqrt2;
        const std::vector<Pose> poses = {
            {{0.03, 0.05, 0.02}, up},
            {{0.03 + 2.0 * c.radius + step, 0.05, 0.02 + c.length + step}, up}};
        const auto mean = mean_coordination_within_gaps(shapes, poses, width, width, {0.0, 1.0},
                                                        std::vector<double>{g});
        EXPECT_TRUE(mean[0].has_value());
        return mean[0].value_or(-1.0);
    };
    EXPECT_EQ(mean_at(0.99 * g), 1.0);
    EXPECT_EQ(mean_at(1.2 * g), 1.0);   // surfaces further apart than the gap, still counted
    EXPECT_EQ(mean_at(1.41 * g), 1.0);  // sqrt 2 = 1.41421...
    EXPECT_EQ(mean_at(1.42 * g), 0.0);
}

// The sampled reference itself on pairs whose answer is known: faces, bands and rims 10 um apart
// or 10 um into each other (a band on a face, a line contact, is its costliest case), and a
// small cylinder wholly inside a large one (whose surface holds no point of the small one's).
TEST(SurfaceSampling, SettlesPairsOfKnownAnswer) {
    using reference::SampledVerdict;
    const Quat up = quat_from_z_to({0, 0, 1});
    const Quat across = quat_from_z_to({1, 0, 0});
    const double r = 0.005, l = 0.01, e = 1e-5, resolution = 1e-9;
    const auto verdict = [&](Vec3 x_j, Quat q_j, double r_j = 0.005, double l_j = 0.01) {
        return reference::sampled_overlap(reference::sampled_cylinder({0, 0, 0}, up, r, l),
                                          reference::sampled_cylinder(x_j, q_j, r_j, l_j),
                                          resolution)
            .verdict;
    };
    for (const double sign : {1.0, -1.0}) {
        const SampledVerdict expected =
            sign > 0 ? SampledVerdict::apart : SampledVerdict::overlapping;
        EXPECT_EQ(verdict({0.001, 0, l + sign * e}, up), expected) << "stacked faces " << sign;
        EXPECT_EQ(verdict({2 * r + sign * e, 0, 0.003}, up), expected) << "bands " << sign;
        EXPECT_EQ(verdict({0, 0, 0.5 * l + r + sign * e}, across), expected) << "band on face";
        // Rims corner to corner, s = e apart along the diagonal.
        const double step = sign * e / std::numbers::sqrt2;
        EXPECT_EQ(verdict({2 * r + step, 0, l + step}, up), expected) << "rims " << sign;
    }
    EXPECT_EQ(verdict({0.001, 0.001, 0.001}, across, 0.001, 0.002), SampledVerdict::overlapping);
}

// Pairs near the gap: each family of tests/support/pair_families.hpp placed tangent, then moved
// apart by 0 to 2.4 gaps along the placement direction, at one of the gaps of the analysis
// (d_p / 400 ... d_p / 50), half of them across the periodic x and y sides of the box.
struct GapPair {
    testing::GeneratedPair generated;
    double gap = 0.0;
    std::vector<Cylinder> shapes;  // as given to mean_coordination_within_gaps
    std::vector<Pose> poses;       // i in the box, j wrapped into it
    Vec3 offset;                   // x_j - x_i at the minimum image
};

constexpr double gap_box_width = 0.1;  // holds 4 grown bounding radii of a 6:1 rod (68 mm)

std::vector<GapPair> gap_pairs(std::size_t per_family) {
    constexpr double d_p = 0.01;
    constexpr double divisors[] = {400.0, 200.0, 100.0, 50.0};
    std::vector<GapPair> pairs;
    std::mt19937_64 rng(0x9a9'c0c0ULL);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (testing::PairFamily family : testing::all_pair_families) {
        for (std::size_t k = 0; k < per_family; ++k) {
            GapPair p;
            p.generated = testing::generate_pair(family, k, 0x5eed'9a95ULL, d_p);
            p.gap = d_p / divisors[k % 4];
            const testing::GeneratedPair& g = p.generated;
            const Vec3 x_j = g.tangent_position_j + (2.4 * unit(rng) * p.gap) * g.shift_direction;
            p.offset = x_j - g.pair.pose_i.position;
            // i near the low x and y sides every other pair, so that j lies across them.
            const double margin = k % 2 ? 0.002 : 0.05;
            const Vec3 x_i{margin, margin, 0.05};
            Vec3 wrapped = x_i + p.offset;
            wrapped.x -= gap_box_width * std::floor(wrapped.x / gap_box_width);
            wrapped.y -= gap_box_width * std::floor(wrapped.y / gap_box_width);
            p.shapes = {g.pair.cylinder_i, g.pair.cylinder_j};
            p.poses = {{x_i, g.pair.pose_i.orientation}, {wrapped, g.pair.pose_j.orientation}};
            pairs.push_back(p);
        }
    }
    return pairs;
}

// Whether mean_coordination_within_gaps counts the pair as neighbours (each then has one).
bool counted(const GapPair& p) {
    const auto mean = mean_coordination_within_gaps(p.shapes, p.poses, gap_box_width, gap_box_width,
                                                    {-1.0, 1.0}, std::vector<double>{p.gap});
    EXPECT_TRUE(mean[0].has_value());
    EXPECT_TRUE(*mean[0] == 0.0 || *mean[0] == 1.0) << *mean[0];
    return *mean[0] == 1.0;
}

// The rule against an evaluation of the same rule that shares no code with it: the two grown
// cylinders (R + g/2, L + g) are searched for a point of one surface inside the other, or proven
// apart, by subdividing their surfaces (tests/support/surface_sampling.hpp). A pair the sampling
// leaves undecided (within 1e-4 gaps of touching, or past its patch budget, as a line or face
// contact just apart may be) is left out: at most 2 % of them.
TEST(CoordinationWithinGap, MatchesSurfaceSamplingOfTheGrownCylinders) {
    using reference::SampledVerdict;
    const std::vector<GapPair> pairs = gap_pairs(40);
    std::size_t decided = 0, overlapping = 0, undecided = 0, patches = 0;
    for (const GapPair& p : pairs) {
        const auto grown = [&](std::size_t k) {
            return reference::sampled_cylinder(
                k == 0 ? p.poses[0].position : p.poses[0].position + p.offset,
                p.poses[k].orientation, p.shapes[k].radius + 0.5 * p.gap,
                p.shapes[k].length + p.gap);
        };
        const reference::SampledOverlap sampled =
            reference::sampled_overlap(grown(0), grown(1), 1e-4 * p.gap);
        patches += sampled.patches;
        if (sampled.verdict == SampledVerdict::undecided) {
            ++undecided;
            continue;
        }
        ++decided;
        const bool sampled_overlapping = sampled.verdict == SampledVerdict::overlapping;
        overlapping += sampled_overlapping;
        // The support-function reference on the grown pair agrees with the sampling first, so
        // that a disagreement below points at the rule, not at the references.
        const double grown_depth =
            reference::reference_contact(
                reference::make_ref_cylinder(p.poses[0].position, p.poses[0].orientation,
                                             p.shapes[0].radius + 0.5 * p.gap,
                                             p.shapes[0].length + p.gap),
                reference::make_ref_cylinder(p.poses[0].position + p.offset, p.poses[1].orientation,
                                             p.shapes[1].radius + 0.5 * p.gap,
                                             p.shapes[1].length + p.gap))
                .signed_depth;
        EXPECT_EQ(grown_depth > 0.0, sampled_overlapping)
            << "the references disagree: " << testing::family_name(p.generated.family) << " pair "
            << p.generated.index << ", grown depth " << grown_depth;
        EXPECT_EQ(counted(p), sampled_overlapping)
            << testing::family_name(p.generated.family) << " pair " << p.generated.index << ", gap "
            << p.gap;
    }
    std::printf(
        "%zu pairs: %zu decided by sampling (%zu overlapping), %zu undecided; %zu patches\n",
        pairs.size(), decided, overlapping, undecided, patches);
    EXPECT_LE(undecided, pairs.size() / 50);
    // Both answers are well represented, so that neither a rule that counts all nor one that
    // counts none would pass.
    EXPECT_GE(overlapping, decided / 4);
    EXPECT_GE(decided - overlapping, decided / 4);
}

// What the rule counts, in surface distances (the support-function reference of
// tests/support/support_reference.hpp, which shares no code with src/contact): every pair whose
// surfaces come within g, none more than sqrt 2 g apart, and some between the two (across rims).
TEST(CoordinationWithinGap, CountsEverySurfaceGapUpToGAndNoneBeyondSqrtTwoG) {
    const std::vector<GapPair> pairs = gap_pairs(40);
    const double tolerance = 1e-9;  // of the gap: the reference's precision is ~1e-14 m
    std::size_t within_gap = 0, beyond_gap = 0, counted_beyond_gap = 0;
    double largest_counted = 0.0;
    for (const GapPair& p : pairs) {
        const auto& pair = p.generated.pair;
        const double distance =
            -reference::reference_contact(
                 reference::make_ref_cylinder(pair.pose_i.position, pair.pose_i.orientation,
                                              pair.cylinder_i.radius, pair.cylinder_i.length),
                 reference::make_ref_cylinder(pair.pose_i.position + p.offset,
                                              pair.pose_j.orientation, pair.cylinder_j.radius,
                                              pair.cylinder_j.length))
                 .signed_depth;
        const bool is_counted = counted(p);
        const std::string where = std::string(testing::family_name(p.generated.family)) + " pair " +
                                  std::to_string(p.generated.index);
        if (distance <= p.gap * (1.0 - tolerance)) {
            ++within_gap;
            EXPECT_TRUE(is_counted) << where << ": " << distance / p.gap << " gaps apart";
        } else {
            ++beyond_gap;
            counted_beyond_gap += is_counted;
        }
        if (is_counted) {
            largest_counted = std::max(largest_counted, distance / p.gap);
            EXPECT_LE(distance, std::numbers::sqrt2 * p.gap * (1.0 + tolerance))
                << where << ": counted " << distance / p.gap << " gaps apart";
        }
    }
    std::printf(
        "%zu pairs within the gap, %zu beyond it, %zu of those counted; the furthest counted "
        "%.3f gaps apart\n",
        within_gap, beyond_gap, counted_beyond_gap, largest_counted);
    EXPECT_GE(within_gap, pairs.size() / 4);
    EXPECT_GE(beyond_gap, pairs.size() / 4);
    EXPECT_GT(counted_beyond_gap, 0u);
    EXPECT_GT(largest_counted, 1.1);
}

TEST(CoordinationWithinGap, RefusesANegativeGap) {
    const std::vector<Cylinder> shapes(1, Cylinder{0.005, 0.01});
    const std::vector<Pose> poses(1, Pose{{0.01, 0.01, 0.01}, Quat{}});
    EXPECT_THROW(mean_coordination_within_gaps(shapes, poses, 0.1, 0.1, {0.0, 1.0},
                                               std::vector<double>{-1e-4}),
                 std::invalid_argument);
}

}  // namespace
}  // namespace cylpack::analysis
