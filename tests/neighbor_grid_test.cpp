// Tests of the broad phase: the cell grid against a brute-force N^2 search over periodic images.
#include "engine/neighbor_grid.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "geometry/cylinder.hpp"

namespace cylpack {
namespace {

struct Configuration {
    PeriodicBox box;
    std::vector<Vec3> positions;
    std::vector<double> radii;
    double skin = 0.0;
};

// Every pair i < j and every image s in [-reach, reach]^2 (only 0 in a non-periodic direction)
// with |x_j + s - x_i| < r_i + r_j + skin. The separation is written (x_j - x_i) + s width, the
// same rounding as the grid's, so that a pair exactly at the cut-off is decided alike and the
// two sets can be compared for equality rather than up to boundary cases.
std::vector<CandidatePair> brute_force_pairs(const Configuration& config, int reach = 1) {
    const PeriodicBox& box = config.box;
    const Vec3 width = box.size();
    const int reach_x = box.periodic_x ? reach : 0;
    const int reach_y = box.periodic_y ? reach : 0;
    std::vector<CandidatePair> pairs;
    const auto count = static_cast<std::int32_t>(config.positions.size());
    for (std::int32_t i = 0; i < count; ++i) {
        for (std::int32_t j = i + 1; j < count; ++j) {
            const Vec3 d = config.positions[j] - config.positions[i];
            const double cutoff = config.radii[i] + config.skin + config.radii[j];
            for (int sx = -reach_x; sx <= reach_x; ++sx) {
                for (int sy = -reach_y; sy <= reach_y; ++sy) {
                    const double dx = d.x + sx * width.x;
                    const double dy = d.y + sy * width.y;
                    if (dx * dx + dy * dy + d.z * d.z < cutoff * cutoff) {
                        pairs.push_back({i, j, sx, sy});
                    }
                }
            }
        }
    }
    return pairs;  // already in (i, j) order, and at most one image per pair in a valid box
}

std::vector<CandidatePair> grid_pairs(const Configuration& config) {
    NeighborGrid grid;
    grid.build(config.box, config.positions, config.radii, config.skin);
    return grid.pairs();
}

// The grid's list is the brute-force set: same pairs, same images, sorted, no duplicates.
void expect_matches_brute_force(const Configuration& config, int reach = 1) {
    const std::vector<CandidatePair> expected = brute_force_pairs(config, reach);
    const std::vector<CandidatePair> actual = grid_pairs(config);
    for (std::size_t k = 1; k < actual.size(); ++k) {
        ASSERT_TRUE(pair_less(actual[k - 1], actual[k])) << "not strictly sorted at " << k;
    }
    for (std::size_t k = 1; k < expected.size(); ++k) {
        ASSERT_TRUE(pair_less(expected[k - 1], expected[k])) << "two images of one pair";
    }
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t k = 0; k < actual.size(); ++k) {
        ASSERT_EQ(actual[k], expected[k])
            << "pair " << k << ": grid (" << actual[k].i << ", " << actual[k].j << ", "
            << actual[k].image_x << ", " << actual[k].image_y << ") brute force (" << expected[k].i
            << ", " << expected[k].j << ", " << expected[k].image_x << ", " << expected[k].image_y
            << ")";
    }
    // The shift puts the image of j within the cut-off of i.
    for (const CandidatePair& p : actual) {
        const Vec3 d = config.positions[p.j] + image_shift(config.box, p) - config.positions[p.i];
        EXPECT_LT(norm(d), config.radii[p.i] + config.radii[p.j] + config.skin + 1e-12);
    }
}

PeriodicBox box_of(double width_x, double width_y, double height) {
    return {
        {-0.5 * width_x, -0.5 * width_y, 0.0}, {0.5 * width_x, 0.5 * width_y, height}, true, true};
}

// The first use: cylinders of L/D = 1 and d_p = 10 mm have a bounding radius of 7.07 mm.
const double bed_radius = bounding_radius(equal_volume_cylinder(0.01, 1.0));

Configuration uniform_random(std::uint64_t seed, int count, PeriodicBox box, double radius_min,
                             double radius_max, double skin, double z_low, double z_high) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(box.low.x, box.high.x), uy(box.low.y, box.high.y),
        uz(z_low, z_high), ur(radius_min, radius_max);
    Configuration config{box, {}, {}, skin};
    for (int p = 0; p < count; ++p) {
        // x and y drawn first so that they stay inside [low, high)
        const double x = ux(rng), y = uy(rng), z = uz(rng);
        config.positions.push_back({x, y, z});
        config.radii.push_back(radius_min == radius_max ? radius_min : ur(rng));
    }
    return config;
}

TEST(PeriodicBox, MinimumImageHandCases) {
    // Dyadic widths so that every expected value is exact.
    const PeriodicBox box{{-0.125, -0.25, 0.0}, {0.125, 0.25, 1.0}, true, true};
    EXPECT_EQ(box.minimum_image({0.0625, -0.125, 0.75}).x, 0.0625);  // inside: unchanged
    EXPECT_EQ(box.minimum_image({0.0625, -0.125, 0.75}).z, 0.75);    // z is never periodic
    // Exactly half a box: both signs go to -width/2, so i->j and j->i agree on one image.
    EXPECT_EQ(box.minimum_image({0.125, 0.25, 0.0}).x, -0.125);
    EXPECT_EQ(box.minimum_image({0.125, 0.25, 0.0}).y, -0.25);
    EXPECT_EQ(box.minimum_image({-0.125, -0.25, 0.0}).x, -0.125);
    EXPECT_EQ(box.minimum_image({-0.125, -0.25, 0.0}).y, -0.25);
    // Just inside half a box stays, even where d / width + 1/2 rounds up to 1.
    const double below_half = std::nextafter(0.125, 0.0);
    EXPECT_EQ(box.minimum_image({below_half, 0.0, 0.0}).x, below_half);
    EXPECT_EQ(box.minimum_image({std::nextafter(-0.125, -1.0), 0.0, 0.0}).x,
              std::nextafter(-0.125, -1.0) + 0.25);
    // Beyond half a box, and far outside.
    EXPECT_EQ(box.minimum_image({0.1875, 0.0, 0.0}).x, -0.0625);
    EXPECT_EQ(box.minimum_image({-0.1875, 0.0, 0.0}).x, 0.0625);
    EXPECT_EQ(box.minimum_image({1000.0625, -1000.0625, 0.0}).x, 0.0625);
    EXPECT_EQ(box.minimum_image({1000.0625, -1000.0625, 0.0}).y, -0.0625);
    EXPECT_EQ(box.minimum_image({0.25, 0.5, 0.0}).x, 0.0);  // a whole period is no separation
    // A non-periodic direction is left alone.
    PeriodicBox walls = box;
    walls.periodic_x = false;
    EXPECT_EQ(walls.minimum_image({0.1875, 0.3125, 0.0}).x, 0.1875);
    EXPECT_EQ(walls.minimum_image({0.1875, 0.3125, 0.0}).y, -0.1875);
}

TEST(PeriodicBox, WrapHandCases) {
    const PeriodicBox box{{-0.125, 0.0, 0.0}, {0.125, 0.5, 1.0}, true, true};
    EXPECT_EQ(box.wrap({0.0625, 0.25, 7.0}).x, 0.0625);
    EXPECT_EQ(box.wrap({0.0625, 0.25, 7.0}).z, 7.0);    // z is never wrapped
    EXPECT_EQ(box.wrap({-0.125, 0.0, 0.0}).x, -0.125);  // on low: stays
    EXPECT_EQ(box.wrap({-0.125, 0.0, 0.0}).y, 0.0);
    EXPECT_EQ(box.wrap({0.125, 0.5, 0.0}).x, -0.125);  // on high: to low, half-open box
    EXPECT_EQ(box.wrap({0.125, 0.5, 0.0}).y, 0.0);
    const double below_high = std::nextafter(0.125, 0.0);
    EXPECT_EQ(box.wrap({below_high, 0.0, 0.0}).x, below_high);
    EXPECT_EQ(box.wrap({0.1875, 0.625, 0.0}).x, -0.0625);
    EXPECT_EQ(box.wrap({0.1875, 0.625, 0.0}).y, 0.125);
    EXPECT_EQ(box.wrap({-0.1875, -0.125, 0.0}).x, 0.0625);
    EXPECT_EQ(box.wrap({-0.1875, -0.125, 0.0}).y, 0.375);
    EXPECT_EQ(box.wrap({1000.0625, -1000.125, 0.0}).x, 0.0625);
    EXPECT_EQ(box.wrap({1000.0625, -1000.125, 0.0}).y, 0.375);
    // One ulp below low: x + width rounds to high, which must not be returned.
    const Vec3 just_below =
        box.wrap({std::nextafter(-0.125, -1.0), std::nextafter(0.0, -1.0), 0.0});
    EXPECT_GE(just_below.x, -0.125);
    EXPECT_LT(just_below.x, 0.125);
    EXPECT_GE(just_below.y, 0.0);
    EXPECT_LT(just_below.y, 0.5);
    PeriodicBox walls = box;
    walls.periodic_y = false;
    EXPECT_EQ(walls.wrap({0.1875, 0.625, 0.0}).y, 0.625);
    // Random positions anywhere land in [low, high) and differ from the input by whole periods.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> far(-3.0, 3.0);
    for (int k = 0; k < 10000; ++k) {
        const Vec3 x{far(rng), far(rng), far(rng)};
        const Vec3 w = box.wrap(x);
        ASSERT_GE(w.x, box.low.x);
        ASSERT_LT(w.x, box.high.x);
        ASSERT_GE(w.y, box.low.y);
        ASSERT_LT(w.y, box.high.y);
        ASSERT_EQ(w.z, x.z);
        const double periods_x = (x.x - w.x) / 0.25;
        ASSERT_NEAR(periods_x, std::round(periods_x), 1e-9);
    }
}

TEST(PeriodicBox, ImageShiftIsWholePeriods) {
    const PeriodicBox box = box_of(0.2, 0.3, 1.0);
    const Vec3 shift = image_shift(box, {0, 1, -1, 2});
    EXPECT_DOUBLE_EQ(shift.x, -0.2);
    EXPECT_DOUBLE_EQ(shift.y, 0.6);
    EXPECT_EQ(shift.z, 0.0);
}

TEST(NeighborGrid, SparseTallEqualRadiiMatchesBruteForce) {
    // The pour: particles spread over 2 m of height, most cells empty.
    const Configuration config =
        uniform_random(1, 2000, box_of(0.2, 0.2, 2.0), bed_radius, bed_radius, 0.001, 0.0, 2.0);
    expect_matches_brute_force(config);
    EXPECT_FALSE(brute_force_pairs(config).empty());
}

TEST(NeighborGrid, DenseEqualRadiiMatchesBruteForce) {
    // About 3 centres per (10 mm)^3: denser than a settled bed, thousands of pairs.
    const Configuration config =
        uniform_random(2, 3000, box_of(0.1, 0.1, 1.0), bed_radius, bed_radius, 0.001, 0.0, 0.1);
    expect_matches_brute_force(config);
    EXPECT_GT(brute_force_pairs(config).size(), 10000u);
}

TEST(NeighborGrid, UnequalRadiiMatchesBruteForce) {
    for (std::uint64_t seed = 3; seed < 6; ++seed) {
        const Configuration dense =
            uniform_random(seed, 2000, box_of(0.12, 0.09, 1.0), 0.001, 0.012, 0.0005, 0.0, 0.08);
        expect_matches_brute_force(dense);
        const Configuration sparse =
            uniform_random(seed, 1000, box_of(0.2, 0.15, 1.0), 0.0005, 0.02, 0.002, -0.5, 1.5);
        expect_matches_brute_force(sparse);
    }
}

TEST(NeighborGrid, ParticlesNearFacesAndCornersMatchBruteForce) {
    // Every particle within one cut-off of an x face, a y face, or both (the corners), including
    // points exactly on low and one ulp below high.
    const PeriodicBox box = box_of(0.2, 0.2, 1.0);
    const double skin = 0.001;
    const double cutoff = 2.0 * bed_radius + skin;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Configuration config{box, {}, {}, skin};
    auto near_face = [&](double low, double high) {
        const double u = unit(rng) * cutoff;
        return unit(rng) < 0.5 ? low + u : std::nextafter(high - u, low);
    };
    for (int p = 0; p < 1500; ++p) {
        const int kind = p % 3;  // x face, y face, corner
        const double x = kind == 1 ? box.low.x + unit(rng) * 0.2 : near_face(box.low.x, box.high.x);
        const double y = kind == 0 ? box.low.y + unit(rng) * 0.2 : near_face(box.low.y, box.high.y);
        config.positions.push_back({std::min(x, std::nextafter(box.high.x, 0.0)),
                                    std::min(y, std::nextafter(box.high.y, 0.0)),
                                    unit(rng) * 0.05});
        config.radii.push_back(bed_radius);
    }
    config.positions.push_back({box.low.x, box.low.y, 0.01});
    config.positions.push_back(
        {std::nextafter(box.high.x, 0.0), std::nextafter(box.high.y, 0.0), 0.01});
    config.positions.push_back({box.low.x, std::nextafter(box.high.y, 0.0), 0.012});
    config.positions.push_back({std::nextafter(box.high.x, 0.0), box.low.y, 0.012});
    config.radii.insert(config.radii.end(), 4, bed_radius);
    expect_matches_brute_force(config);

    // The four corner particles all see each other through the corner, with the right images.
    const std::vector<CandidatePair> pairs = grid_pairs(config);
    const auto corner = static_cast<std::int32_t>(config.positions.size() - 4);
    auto find = [&](std::int32_t i, std::int32_t j) {
        return std::find_if(pairs.begin(), pairs.end(),
                            [&](const CandidatePair& p) { return p.i == i && p.j == j; });
    };
    const auto diagonal = find(corner, corner + 1);
    ASSERT_NE(diagonal, pairs.end());
    EXPECT_EQ(diagonal->image_x, -1);
    EXPECT_EQ(diagonal->image_y, -1);
    const auto across_y = find(corner, corner + 2);
    ASSERT_NE(across_y, pairs.end());
    EXPECT_EQ(across_y->image_x, 0);
    EXPECT_EQ(across_y->image_y, -1);
}

TEST(NeighborGrid, MixedPeriodicityMatchesBruteForce) {
    PeriodicBox box = box_of(0.1, 0.1, 1.0);
    box.periodic_y = false;  // walls in y: no images there, the grid spans the particles' y
    expect_matches_brute_force(uniform_random(8, 1500, box, 0.003, 0.008, 0.001, 0.0, 0.1));
    box.periodic_x = false;
    box.periodic_y = true;
    expect_matches_brute_force(uniform_random(9, 1500, box, 0.003, 0.008, 0.001, 0.0, 0.1));
    box.periodic_y = false;
    expect_matches_brute_force(uniform_random(10, 1500, box, 0.003, 0.008, 0.001, 0.0, 0.1));
}

TEST(NeighborGrid, UnwrappedPositionsGetShiftsForThemselves) {
    // Positions up to two periods outside the box: the images refer to the positions given.
    const PeriodicBox box = box_of(0.1, 0.1, 1.0);
    Configuration config = uniform_random(12, 1000, box, bed_radius, bed_radius, 0.001, 0.0, 0.1);
    std::mt19937_64 rng(13);
    std::uniform_int_distribution<int> periods(-2, 2);
    for (Vec3& x : config.positions) {
        x.x += periods(rng) * 0.1;
        x.y += periods(rng) * 0.1;
    }
    expect_matches_brute_force(config, 5);
}

TEST(NeighborGrid, ThreeCellsAcross) {
    const double skin = 0.001;
    const double cutoff = 2.0 * bed_radius + skin;
    const PeriodicBox box = box_of(3.2 * cutoff, 3.5 * cutoff, 1.0);
    const Configuration config =
        uniform_random(14, 400, box, bed_radius, bed_radius, skin, 0.0, 0.1);
    NeighborGrid grid;
    grid.build(config.box, config.positions, config.radii, config.skin);
    EXPECT_EQ(grid.cell_counts()[0], 3);
    EXPECT_EQ(grid.cell_counts()[1], 3);
    expect_matches_brute_force(config);
}

TEST(NeighborGrid, TwoAndOneCellsAcrossArePeriodicAndExact) {
    // Two cells: left and right neighbour are one cell, visited once, image by minimum image.
    // One cell: width exactly twice the cut-off, the narrowest periodic box build() accepts.
    const double skin = 0.001;
    const double cutoff = 2.0 * bed_radius + skin;
    const PeriodicBox box = box_of(2.5 * cutoff, 2.0 * cutoff, 1.0);  // 2.0: the smallest allowed
    for (std::uint64_t seed = 15; seed < 20; ++seed) {
        const Configuration config =
            uniform_random(seed, 300, box, bed_radius, bed_radius, skin, 0.0, 0.1);
        NeighborGrid grid;
        grid.build(config.box, config.positions, config.radii, config.skin);
        ASSERT_EQ(grid.cell_counts()[0], 2);
        ASSERT_EQ(grid.cell_counts()[1], 1);
        expect_matches_brute_force(config);
    }
}

TEST(NeighborGrid, OneCellInANonPeriodicDirectionIsExact) {
    // A single layer (z span below one cut-off) and walls in x with a narrow span: one cell.
    PeriodicBox box = box_of(0.1, 0.1, 1.0);
    box.periodic_x = false;
    Configuration config = uniform_random(20, 500, box, bed_radius, bed_radius, 0.001, 0.02, 0.025);
    for (Vec3& x : config.positions) x.x = 0.01 * x.x;  // x span 1 mm
    NeighborGrid grid;
    grid.build(config.box, config.positions, config.radii, config.skin);
    EXPECT_EQ(grid.cell_counts()[0], 1);
    EXPECT_EQ(grid.cell_counts()[2], 1);
    expect_matches_brute_force(config);
    // All centres in one plane: zero extent in z.
    for (Vec3& x : config.positions) x.z = 0.02;
    expect_matches_brute_force(config);
}

TEST(NeighborGrid, RefusesPeriodicBoxNarrowerThanTwoCutoffs) {
    const double skin = 0.001;
    const double cutoff = 2.0 * bed_radius + skin;
    const PeriodicBox box = box_of(1.9 * cutoff, 0.2, 1.0);
    const Configuration config =
        uniform_random(21, 50, box, bed_radius, bed_radius, skin, 0.0, 0.1);
    NeighborGrid grid;
    EXPECT_THROW(grid.build(config.box, config.positions, config.radii, config.skin),
                 std::invalid_argument);
    try {
        grid.build(config.box, config.positions, config.radii, config.skin);
    } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("periodic width in x"), std::string::npos)
            << error.what();
    }
    // The same width without periodicity in x is fine.
    PeriodicBox walls = box;
    walls.periodic_x = false;
    expect_matches_brute_force({walls, config.positions, config.radii, skin});
}

TEST(NeighborGrid, RefusesBadInput) {
    const PeriodicBox box = box_of(0.2, 0.2, 1.0);
    const std::vector<Vec3> positions{{0.0, 0.0, 0.0}, {0.01, 0.0, 0.0}};
    const std::vector<double> radii{0.005, 0.005};
    NeighborGrid grid;
    EXPECT_THROW(grid.build(box, positions, std::vector<double>{0.005}, 0.001),
                 std::invalid_argument);
    EXPECT_THROW(grid.build(box, positions, radii, -0.001), std::invalid_argument);
    EXPECT_THROW(grid.build(box, positions, std::vector<double>{0.005, -1.0}, 0.001),
                 std::invalid_argument);
    const std::vector<Vec3> nan_position{{0.0, 0.0, 0.0},
                                         {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}};
    EXPECT_THROW(grid.build(box, nan_position, radii, 0.001), std::invalid_argument);
    PeriodicBox empty = box;
    empty.high.x = empty.low.x;
    EXPECT_THROW(grid.build(empty, positions, radii, 0.001), std::invalid_argument);
}

TEST(NeighborGrid, EmptyAndSingleParticle) {
    const PeriodicBox box = box_of(0.2, 0.2, 1.0);
    NeighborGrid grid;
    grid.build(box, std::vector<Vec3>{}, std::vector<double>{}, 0.001);
    EXPECT_TRUE(grid.pairs().empty());
    grid.build(box, std::vector<Vec3>{{0.0, 0.0, 0.0}}, std::vector<double>{0.005}, 0.001);
    EXPECT_TRUE(grid.pairs().empty());
    // Zero cut-off: nothing is closer than zero, even coincident centres.
    grid.build(box, std::vector<Vec3>{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
               std::vector<double>{0.0, 0.0}, 0.0);
    EXPECT_TRUE(grid.pairs().empty());
}

TEST(NeighborGrid, TallPourUsesTheParticlesSpanInZ) {
    // The engine's case: 10,000 particles, a bed at the bottom and the rest falling from up to
    // 2 m. z is split over the particles' span only; about 13 x 13 x 130 cells, all allowed.
    const PeriodicBox box = box_of(0.2, 0.2, 2.5);
    Configuration config = uniform_random(29, 6000, box, bed_radius, bed_radius, 0.001, 0.0, 0.1);
    const Configuration falling =
        uniform_random(30, 4000, box, bed_radius, bed_radius, 0.001, 0.1, 2.0);
    config.positions.insert(config.positions.end(), falling.positions.begin(),
                            falling.positions.end());
    config.radii.insert(config.radii.end(), falling.radii.begin(), falling.radii.end());
    NeighborGrid grid;
    grid.build(config.box, config.positions, config.radii, config.skin);
    const std::array<int, 3> cells = grid.cell_counts();
    EXPECT_EQ(cells[0], 13);  // 0.2 m / 15.1 mm
    EXPECT_EQ(cells[1], 13);
    EXPECT_GT(cells[2], 120);  // about 1.99 m / 15.1 mm
    EXPECT_LT(cells[2], 135);
}

TEST(NeighborGrid, CellCountStaysBoundedForAStrayParticle) {
    // Fewer particles over the same 2 m, then one far away in z: the grid coarsens z instead of
    // allocating millions of empty cells, and stays exact.
    const PeriodicBox box = box_of(0.2, 0.2, 2.0);
    Configuration config = uniform_random(22, 1500, box, bed_radius, bed_radius, 0.001, 0.0, 0.05);
    const Configuration falling =
        uniform_random(23, 500, box, bed_radius, bed_radius, 0.001, 0.05, 2.0);
    config.positions.insert(config.positions.end(), falling.positions.begin(),
                            falling.positions.end());
    config.radii.insert(config.radii.end(), falling.radii.begin(), falling.radii.end());
    NeighborGrid grid;
    auto expect_bounded = [&] {
        grid.build(config.box, config.positions, config.radii, config.skin);
        const std::array<int, 3> cells = grid.cell_counts();
        EXPECT_LE(std::int64_t{cells[0]} * cells[1] * cells[2],
                  std::max<std::int64_t>(4096, 4 * std::int64_t(config.positions.size())));
        EXPECT_EQ(cells[0], 13);  // x and y keep their cells; z, the longest, is coarsened
        expect_matches_brute_force(config);
    };
    expect_bounded();
    config.positions.push_back({0.0, 0.0, 1.0e5});
    config.radii.push_back(bed_radius);
    expect_bounded();
}

TEST(NeighborGrid, SamePairsForOneAndTwoThreads) {
    const Configuration config =
        uniform_random(24, 6000, box_of(0.2, 0.2, 1.0), 0.004, 0.009, 0.001, 0.0, 0.1);
    const int threads_before = omp_get_max_threads();
    omp_set_num_threads(1);
    const std::vector<CandidatePair> one = grid_pairs(config);
    omp_set_num_threads(2);
    const std::vector<CandidatePair> two = grid_pairs(config);
    omp_set_num_threads(threads_before);
    EXPECT_GT(one.size(), 1000u);
    EXPECT_EQ(one, two);
    // The team given to build() (the engine passes its own thread count) likewise.
    for (int threads : {1, 2, 3}) {
        NeighborGrid grid;
        grid.build(config.box, config.positions, config.radii, config.skin, threads);
        EXPECT_EQ(grid.pairs(), one) << threads << " threads";
    }
    // A grid reused across builds (buffers kept) gives the same list as a fresh one.
    NeighborGrid reused;
    const Configuration other =
        uniform_random(25, 3000, box_of(0.2, 0.2, 1.0), 0.004, 0.009, 0.001, 0.0, 0.1);
    reused.build(other.box, other.positions, other.radii, other.skin);
    reused.build(config.box, config.positions, config.radii, config.skin);
    EXPECT_EQ(reused.pairs(), one);
}

TEST(NeedsRebuild, AroundHalfTheSkin) {
    const PeriodicBox box = box_of(0.25, 0.25, 1.0);
    const double skin = 0.002;
    const std::vector<Vec3> at_build{{0.0, 0.0, 0.0}, {0.05, 0.05, 0.05}};
    auto moved = [&](Vec3 displacement) {
        std::vector<Vec3> now = at_build;
        now[1] += displacement;
        return needs_rebuild(box, now, at_build, skin);
    };
    EXPECT_FALSE(needs_rebuild(box, at_build, at_build, skin));
    EXPECT_FALSE(moved({0.00099, 0.0, 0.0}));
    EXPECT_TRUE(moved({0.00101, 0.0, 0.0}));
    EXPECT_TRUE(moved({0.0, 0.0, -0.00101}));  // z counts as well
    // The length of the displacement, not one component: 0.8 mm each way is 1.13 mm.
    EXPECT_TRUE(moved({0.0008, 0.0008, 0.0}));
    EXPECT_FALSE(moved({0.0007, 0.0007, 0.0}));
    // Exactly skin / 2 is still safe: two particles each moving skin / 2 close the skin at most.
    std::vector<Vec3> now = at_build;
    now[0].x = 0.001;
    EXPECT_FALSE(needs_rebuild(box, now, at_build, skin));
    // A changed particle count (insertion) always rebuilds.
    now.push_back({0.1, 0.1, 0.1});
    EXPECT_TRUE(needs_rebuild(box, now, at_build, skin));
}

TEST(NeedsRebuild, AcrossAWrap) {
    const PeriodicBox box = box_of(0.25, 0.25, 1.0);
    const double skin = 0.002;
    // At the build the particle sat 0.4 mm inside the +x face; it crosses it and is wrapped.
    const std::vector<Vec3> at_build{{box.high.x - 0.0004, 0.0, 0.0},
                                     {0.0, box.low.y + 0.0004, 0.0}};
    std::vector<Vec3> now{box.wrap({box.high.x + 0.0004, 0.0, 0.0}),
                          box.wrap({0.0, box.low.y - 0.0004, 0.0})};
    ASSERT_LT(now[0].x, 0.0);  // really wrapped to the other side
    ASSERT_GT(now[1].y, 0.0);
    EXPECT_FALSE(needs_rebuild(box, now, at_build, skin));  // moved 0.8 mm
    now[0] = box.wrap({box.high.x + 0.0007, 0.0, 0.0});
    EXPECT_TRUE(needs_rebuild(box, now, at_build, skin));  // moved 1.1 mm
    // Unwrapped positions give the same answers.
    now[0] = {box.high.x + 0.0004, 0.0, 0.0};
    EXPECT_FALSE(needs_rebuild(box, now, at_build, skin));
    // Wrapping in a non-periodic direction would be a real jump.
    PeriodicBox walls = box;
    walls.periodic_x = false;
    now[0] = box.wrap({box.high.x + 0.0004, 0.0, 0.0});
    EXPECT_TRUE(needs_rebuild(walls, now, at_build, skin));
}

TEST(NeedsRebuild, GridRemembersItsBuild) {
    const Configuration config =
        uniform_random(26, 500, box_of(0.2, 0.2, 1.0), bed_radius, bed_radius, 0.001, 0.0, 0.1);
    NeighborGrid grid;
    EXPECT_TRUE(grid.needs_rebuild(config.positions));  // never built
    grid.build(config.box, config.positions, config.radii, config.skin);
    EXPECT_FALSE(grid.needs_rebuild(config.positions));
    std::vector<Vec3> now = config.positions;
    now[42].z += 0.0006;
    EXPECT_TRUE(grid.needs_rebuild(now));
}

TEST(NeedsRebuild, SkinGuaranteeHoldsAgainstBruteForce) {
    // Move every particle by just under skin / 2 in a random direction: no rebuild is asked for,
    // and every pair whose bounding spheres now overlap is still in the old list.
    const double skin = 0.002;
    const Configuration config =
        uniform_random(27, 2000, box_of(0.1, 0.1, 1.0), bed_radius, bed_radius, skin, 0.0, 0.1);
    NeighborGrid grid;
    grid.build(config.box, config.positions, config.radii, config.skin);
    std::mt19937_64 rng(28);
    std::normal_distribution<double> normal(0.0, 1.0);
    Configuration moved = config;
    for (Vec3& x : moved.positions) {
        x = config.box.wrap(x +
                            0.499 * skin * normalized(Vec3{normal(rng), normal(rng), normal(rng)}));
    }
    ASSERT_FALSE(grid.needs_rebuild(moved.positions));
    moved.skin = 0.0;
    const std::vector<CandidatePair>& listed = grid.pairs();
    const std::vector<CandidatePair> touching = brute_force_pairs(moved);
    ASSERT_FALSE(touching.empty());
    for (const CandidatePair& p : touching) {
        // pair_less ignores the image, which may differ after wrapping
        EXPECT_TRUE(std::binary_search(listed.begin(), listed.end(), p, pair_less))
            << p.i << " " << p.j;
    }
}

}  // namespace
}  // namespace cylpack
