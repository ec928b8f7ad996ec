// Tests of packing density, porosity, density profile and sphericity on constructed beds whose
// solid fraction is known by hand.
#include "analysis/packing_density.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

struct Bed {
    std::vector<Cylinder> shapes;
    std::vector<Pose> poses;
    double width_x = 0.0, width_y = 0.0;
};

// n x n vertical cylinders per layer on a square lattice of spacing a, layers of period c
// (c > L), the lowest face at z = floor_gap. Centres sit on the box edges (x = 0, y = 0 lines),
// so that most particles stick out of the periodic cell.
Bed vertical_lattice(const Cylinder& c, double a, double period, int n, int layers,
                     double floor_gap) {
    Bed bed;
    bed.width_x = bed.width_y = n * a;
    for (int layer = 0; layer < layers; ++layer)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                bed.shapes.push_back(c);
                bed.poses.push_back(
                    {{i * a, j * a, floor_gap + 0.5 * c.length + layer * period}, Quat{}});
            }
    return bed;
}

// Horizontal cylinders along x: period p (> L) along x, a (> 2R) along y, c (> 2R) in z.
Bed horizontal_lattice(const Cylinder& c, double p, double a, double period, int nx, int ny,
                       int layers) {
    Bed bed;
    bed.width_x = nx * p;
    bed.width_y = ny * a;
    const Quat along_x = quat_from_z_to({1.0, 0.0, 0.0});
    for (int layer = 0; layer < layers; ++layer)
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) {
                bed.shapes.push_back(c);
                bed.poses.push_back(
                    {{i * p - 0.1 * p, j * a + 0.5 * a, c.radius + layer * period}, along_x});
            }
    return bed;
}

// Length of [lo, hi] covered by the solid layers [gap + k c, gap + k c + L], k < layers.
double covered_length(double lo, double hi, double gap, double length, double period, int layers) {
    double total = 0.0;
    for (int k = 0; k < layers; ++k) {
        const double bottom = gap + k * period, top = bottom + length;
        total += std::fmax(0.0, std::fmin(hi, top) - std::fmax(lo, bottom));
    }
    return total;
}

TEST(PackingDensity, VerticalSquareLatticeHasTheKnownSolidFraction) {
    const Cylinder c{0.004, 0.01};
    const double a = 0.0085, period = 0.0113, gap = 0.0007;
    const Bed bed = vertical_lattice(c, a, period, 4, 20, gap);
    const double known = pi * c.radius * c.radius * c.length / (a * a * period);
    // Any slab spanning a whole number of periods sees the mean fraction, whatever its phase.
    for (const double start : {0.02, 0.02345, 0.031}) {
        PackingDensityOptions options;
        options.slab_bottom = start;
        options.slab_top = start + 12 * period;
        const PackingDensity result =
            packing_density(bed.shapes, bed.poses, bed.width_x, bed.width_y, options);
        EXPECT_NEAR(result.packing_density, known, 1e-12);
        EXPECT_NEAR(result.porosity, 1.0 - known, 1e-12);
    }
}

TEST(PackingDensity, DefaultSlabRunsFromTwoToHmaxMinusTwoDiameters) {
    const Cylinder c{0.004, 0.01};
    const double a = 0.0085, period = 0.0113, gap = 0.0007;
    const Bed bed = vertical_lattice(c, a, period, 3, 20, gap);
    const PackingDensity result = packing_density(bed.shapes, bed.poses, bed.width_x, bed.width_y);
    const double d_p =
        std::cbrt(4.0 * c.radius * c.radius * c.length);  // the paper's d_p: D^2 L = d_p^3
    const double top = gap + 19 * period + c.length;
    EXPECT_NEAR(result.equivalent_diameter, d_p, 1e-15);
    EXPECT_NEAR(result.bed_top, top, 1e-15);
    EXPECT_NEAR(result.max_height, top - d_p, 1e-15);
    EXPECT_NEAR(result.slab_bottom, 2.0 * d_p, 1e-15);
    EXPECT_NEAR(result.slab_top, top - 3.0 * d_p, 1e-15);
    const double height = result.slab_top - result.slab_bottom;
    const double known =
        pi * c.radius * c.radius / (a * a) *
        covered_length(result.slab_bottom, result.slab_top, gap, c.length, period, 20) / height;
    EXPECT_NEAR(result.packing_density, known, 1e-12);
    // Count by hand: layers whose [bottom, top] meets the open slab.
    std::size_t layers_in = 0;
    for (int k = 0; k < 20; ++k) {
        const double bottom = gap + k * period;
        if (bottom + c.length > result.slab_bottom && bottom < result.slab_top) ++layers_in;
    }
    EXPECT_EQ(result.particles_in_slab, 9 * layers_in);
}

TEST(PackingDensity, HorizontalLatticeCountsWholeParticlesAcrossThePeriodicSides) {
    const Cylinder c{0.003, 0.02};
    const double p = 0.021, a = 0.0065, period = 0.0062;
    const Bed bed = horizontal_lattice(c, p, a, period, 3, 4, 25);
    const double known = pi * c.radius * c.radius * c.length / (p * a * period);
    PackingDensityOptions options;
    options.slab_bottom = 0.013;
    options.slab_top = 0.013 + 15 * period;
    const PackingDensity result =
        packing_density(bed.shapes, bed.poses, bed.width_x, bed.width_y, options);
    EXPECT_NEAR(result.packing_density, known, 1e-12);
}

TEST(PackingDensity, RandomParticleCutThroughItsCentreCountsHalf) {
    std::mt19937_64 rng(21);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 50; ++trial) {
        const Vec3 direction = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        const std::vector<Cylinder> shapes{{0.002, 0.007}};
        const std::vector<Pose> poses{{{0.001, 0.003, 0.05}, quat_from_z_to(direction)}};
        PackingDensityOptions options;
        options.slab_bottom = 0.05;
        options.slab_top = 0.09;
        const PackingDensity result = packing_density(shapes, poses, 0.02, 0.03, options);
        EXPECT_NEAR(result.solid_volume, 0.5 * volume(shapes[0]), 1e-13 * volume(shapes[0]));
        EXPECT_NEAR(result.packing_density, 0.5 * volume(shapes[0]) / (0.02 * 0.03 * 0.04), 1e-12);
        EXPECT_EQ(result.particles_in_slab, 1u);
    }
}

TEST(PackingDensity, ProfileOfAVerticalLatticeMatchesTheLayers) {
    const Cylinder c{0.004, 0.01};
    const double a = 0.0085, period = 0.0113, gap = 0.0007;
    const Bed bed = vertical_lattice(c, a, period, 2, 6, gap);
    const std::vector<DensityBin> profile =
        density_profile(bed.shapes, bed.poses, bed.width_x, bed.width_y);
    const double d_p =
        std::cbrt(4.0 * c.radius * c.radius * c.length);  // the paper's d_p: D^2 L = d_p^3
    const double width = 0.25 * d_p;
    const double top = gap + 5 * period + c.length;
    ASSERT_EQ(profile.size(), static_cast<std::size_t>(std::ceil(top / width)));
    double solid = 0.0;
    for (std::size_t k = 0; k < profile.size(); ++k) {
        const double lo = static_cast<double>(k) * width, hi = lo + width;
        EXPECT_NEAR(profile[k].z_centre, lo + 0.5 * width, 1e-15);
        const double known = pi * c.radius * c.radius / (a * a) *
                             covered_length(lo, hi, gap, c.length, period, 6) / width;
        EXPECT_NEAR(profile[k].density, known, 1e-12) << "bin " << k;
        solid += profile[k].density * bed.width_x * bed.width_y * width;
    }
    EXPECT_NEAR(solid, 24 * volume(c), 1e-12 * 24 * volume(c));
}

TEST(PackingDensity, ProfileOfTiltedParticlesAddsUpToTheirVolume) {
    std::mt19937_64 rng(22);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Bed bed;
    bed.width_x = bed.width_y = 0.05;
    for (int k = 0; k < 40; ++k) {
        bed.shapes.push_back({0.002 + 0.002 * unit(rng), 0.002 + 0.01 * unit(rng)});
        bed.poses.push_back(
            {{0.05 * unit(rng), 0.05 * unit(rng), 0.01 + 0.05 * unit(rng)},
             quat_from_z_to(normalized(Vec3{normal(rng), normal(rng), normal(rng)}))});
    }
    DensityProfileOptions options;
    options.bin_width = 0.0013;
    const std::vector<DensityBin> profile =
        density_profile(bed.shapes, bed.poses, bed.width_x, bed.width_y, options);
    double solid = 0.0, total = 0.0;
    for (const DensityBin& bin : profile) solid += bin.density * 0.05 * 0.05 * 0.0013;
    for (const Cylinder& shape : bed.shapes) total += volume(shape);
    EXPECT_NEAR(solid, total, 1e-12 * total);
}

TEST(PackingDensity, SphericityAndPorositySphericityPoint) {
    // Wadell sphericity (36 pi V^2)^(1/3) / A, written out here: 0.8736 for L = D.
    const Cylinder c{0.005, 0.01};
    const double by_hand =
        std::cbrt(36.0 * pi * volume(c) * volume(c)) / (2.0 * pi * 0.005 * (0.005 + 0.01));
    PackingDensity packing;
    packing.porosity = 0.41;
    const PorositySphericityPoint point = porosity_sphericity_point(c, packing);
    EXPECT_NEAR(point.sphericity, by_hand, 1e-14);
    EXPECT_NEAR(point.sphericity, 0.873580, 1e-6);
    EXPECT_EQ(point.porosity, 0.41);
}

TEST(PackingDensity, RefusesBadInput) {
    const std::vector<Cylinder> shapes{{0.005, 0.01}};
    const std::vector<Pose> poses{{{0.0, 0.0, 0.005}, Quat{}}, {{0.0, 0.0, 0.015}, Quat{}}};
    EXPECT_THROW(packing_density(shapes, poses, 0.1, 0.1), std::invalid_argument);
    const std::vector<Pose> one{{{0.0, 0.0, 0.005}, Quat{}}};
    EXPECT_THROW(packing_density(shapes, one, 0.1, 0.1), std::invalid_argument);  // too shallow
    EXPECT_THROW(packing_density(shapes, one, 0.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace cylpack
