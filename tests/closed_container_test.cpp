// The analysis in a closed box or tube: no periodic images in the pair search, the stacks, the
// gap coordination, the RDF and analyze_run, against brute-force counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "analysis/analyze_run.hpp"
#include "analysis/coordination.hpp"
#include "analysis/rdf.hpp"
#include "analysis/stacks.hpp"
#include "analysis/structure.hpp"

namespace cylpack::analysis {
namespace {

std::vector<Vec3> uniform_points(int count, double wx, double wy, double height, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Vec3> points;
    for (int k = 0; k < count; ++k)
        points.push_back({wx * unit(rng), wy * unit(rng), height * unit(rng)});
    return points;
}

// Every pair of the closed-box search is a plain-distance pair and every plain-distance pair is
// found, cutoffs above half the box width included (no image can be missed where there is none).
TEST(ClosedBoxPairSearch, MatchesBruteForceWithoutImages) {
    for (const bool closed_x : {true, false}) {
        PeriodicWidths widths{1.0, 0.9, !closed_x, false};
        const std::vector<Vec3> points = uniform_points(500, widths.x, widths.y, 2.0, 5);
        for (const double cutoff : {0.7, 0.3, 0.1}) {
            if (!closed_x && cutoff > 0.5) continue;  // x periodic: the limit holds there
            std::vector<std::pair<int, int>> found, truth;
            for_each_pair_within(points, {}, widths, cutoff, [&](int i, int j, Vec3 d) {
                const Vec3 e = minimum_image_displacement(points[i], points[j], widths);
                EXPECT_NEAR(norm(d - e), 0.0, 1e-12);
                found.emplace_back(i, j);
            });
            for (int i = 0; i < static_cast<int>(points.size()); ++i)
                for (int j = i + 1; j < static_cast<int>(points.size()); ++j)
                    if (norm(minimum_image_displacement(points[i], points[j], widths)) < cutoff)
                        truth.emplace_back(i, j);
            std::sort(found.begin(), found.end());
            EXPECT_EQ(found, truth) << "cutoff " << cutoff << " closed x " << closed_x;
            EXPECT_GT(truth.size(), 50u);
        }
    }
}

// Two particles 1 mm from opposite walls of a 0.1 m box: neighbours across the periodic boundary
// (2 mm apart), not in the closed box, where the brute-force count of plain distances is 0.
TEST(ClosedBoxPairSearch, ParticlesAtOppositeWallsAreNotNeighbours) {
    const std::vector<Vec3> points{{0.001, 0.05, 0.02}, {0.099, 0.05, 0.02}};
    int periodic = 0, closed = 0;
    for_each_pair_within(points, {}, PeriodicWidths{0.1, 0.1}, 0.01,
                         [&](int, int, Vec3 d) { periodic += norm(d) < 0.01; });
    for_each_pair_within(points, {}, PeriodicWidths{0.1, 0.1, false, false}, 0.01,
                         [&](int, int, Vec3) { ++closed; });
    EXPECT_EQ(periodic, 1);
    EXPECT_EQ(closed, 0);
    EXPECT_NEAR(norm(minimum_image_displacement(points[0], points[1], {0.1, 0.1, false, false})),
                0.098, 1e-12);
}

// A coaxial pair of disks split by the box face: a stack when periodic, none when closed.
TEST(ClosedBoxStacks, NoStackAcrossTheWalls) {
    const double radius = 0.01, length = 0.003;
    const std::vector<Vec3> positions{{0.0002, 0.1, 0.5 * length},
                                      {0.1996, 0.1, 1.5 * length - 1e-6}};
    const std::vector<Vec3> axes(2, Vec3{0.0, 0.0, 1.0});
    const std::vector<double> radii(2, radius), lengths(2, length);
    EXPECT_EQ(find_stacks(positions, axes, radii, lengths, {0.2, 0.2}).stack_count, 1);
    EXPECT_EQ(find_stacks(positions, axes, radii, lengths, {0.2, 0.2, false, false}).stack_count,
              0);
}

// Two cylinders touching across the periodic face (their bands 0.2 mm apart through it): within
// the gap when periodic, far apart in the closed box.
TEST(ClosedBoxCoordination, GapCountAcrossTheWallsOnlyWhenPeriodic) {
    const Cylinder shape{0.005, 0.01};
    const std::vector<Cylinder> shapes(2, shape);
    const std::vector<Pose> poses{Pose{{0.0051, 0.03, 0.005}, Quat{}},
                                  Pose{{0.0549, 0.03, 0.005}, Quat{}}};
    const std::vector<double> gaps{0.0005};
    const auto periodic =
        mean_coordination_within_gaps(shapes, poses, 0.06, 0.06, {0.0, 1.0}, gaps, true);
    const auto closed =
        mean_coordination_within_gaps(shapes, poses, 0.06, 0.06, {0.0, 1.0}, gaps, false);
    ASSERT_TRUE(periodic[0] && closed[0]);
    EXPECT_DOUBLE_EQ(*periodic[0], 1.0);
    EXPECT_DOUBLE_EQ(*closed[0], 0.0);
}

// The RDF's pair counts in a closed box are the brute-force counts of plain distances.
TEST(ClosedBoxRdf, PairCountsAreThePlainDistanceCounts) {
    const PeriodicWidths widths{0.3, 0.3, false, false};
    const std::vector<Vec3> points = uniform_points(400, widths.x, widths.y, 0.3, 9);
    RdfOptions options;
    options.bin_width = 0.01;
    options.r_max = 0.2;  // beyond half the width: allowed without images
    const Slab slab{0.0, 0.3};
    const RadialDistribution rdf = radial_distribution(points, widths, slab, options);
    ASSERT_EQ(rdf.pair_count.size(), 20u);
    std::array<double, 20> truth{};
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = 0; j < points.size(); ++j) {
            if (i == j) continue;
            const auto bin =
                static_cast<std::size_t>(std::floor(norm(points[j] - points[i]) / 0.01));
            if (bin < truth.size()) truth[bin] += 1.0;
        }
    for (std::size_t b = 0; b < truth.size(); ++b)
        EXPECT_DOUBLE_EQ(rdf.pair_count[b], truth[b]) << "bin " << b;
}

// The sphere's fraction inside the side walls against a dense sampling of the sphere (uniform in
// z and the angle, Archimedes), for spheres across a box's corner and a tube's wall, clipped by
// a slab.
TEST(ClosedBoxRdf, SphereFractionInsideTheWallsMatchesSampling) {
    using Footprint = RdfOptions::ContainerFootprint;
    const Footprint box{Footprint::Kind::box, 0.1, 0.08, 0.0, 0.0, 0.0};
    const Footprint tube{Footprint::Kind::tube, 0.0, 0.0, 0.05, 0.05, 0.04};
    const auto inside = [](const Footprint& f, double x, double y) {
        return f.kind == Footprint::Kind::box
                   ? x >= 0.0 && x <= f.width_x && y >= 0.0 && y <= f.width_y
                   : std::hypot(x - f.axis_x, y - f.axis_y) <= f.radius;
    };
    struct Case {
        const Footprint* footprint;
        Vec3 centre;
        double r;
    };
    const Case cases[] = {{&box, {0.01, 0.015, 0.05}, 0.03},  {&box, {0.05, 0.004, 0.05}, 0.02},
                          {&box, {0.002, 0.078, 0.01}, 0.05}, {&tube, {0.08, 0.05, 0.05}, 0.02},
                          {&tube, {0.05, 0.05, 0.02}, 0.06},  {&tube, {0.06, 0.07, 0.09}, 0.03}};
    const double z_low = 0.0, z_high = 0.1;
    for (const Case& c : cases) {
        const int nz = 2000, nphi = 2000;
        double in = 0.0, all = 0.0;
        for (int a = 0; a < nz; ++a) {
            const double u = -c.r + (a + 0.5) * 2.0 * c.r / nz;
            const double z = c.centre.z + u;
            if (z < z_low || z > z_high) continue;
            const double rho = std::sqrt(c.r * c.r - u * u);
            for (int b = 0; b < nphi; ++b) {
                const double phi = (b + 0.5) * 2.0 * std::numbers::pi / nphi;
                in += inside(*c.footprint, c.centre.x + rho * std::cos(phi),
                             c.centre.y + rho * std::sin(phi));
                all += 1.0;
            }
        }
        EXPECT_NEAR(footprint_sphere_fraction(*c.footprint, c.centre, c.r, z_low, z_high), in / all,
                    2e-3)
            << "centre " << c.centre.x << " " << c.centre.y << " " << c.centre.z << " r " << c.r;
    }
    EXPECT_DOUBLE_EQ(footprint_sphere_fraction(Footprint{}, {0.0, 0.0, 0.0}, 1.0, 0.0, 1.0), 1.0);
    EXPECT_DOUBLE_EQ(footprint_sphere_fraction(box, {0.05, 0.04, 0.05}, 0.03, 0.0, 0.1), 1.0);
}

// Uniform random points filling a closed box and a tube: g = 1 at every r with the shells
// clipped at the walls (the ideal-gas truth), where shells left whole fall well below 1.
TEST(ClosedBoxRdf, IdealGasGivesOneWithTheWallCorrection) {
    using Footprint = RdfOptions::ContainerFootprint;
    for (const bool tube : {false, true}) {
        const double width = 0.3, height = 0.3;
        std::vector<Vec3> points = uniform_points(tube ? 3000 : 2400, width, width, height, 21);
        if (tube)  // keep the points inside the tube of radius 0.15 about the box's centre line
            std::erase_if(points,
                          [&](Vec3 p) { return std::hypot(p.x - 0.15, p.y - 0.15) > 0.15; });
        RdfOptions options;
        options.bin_width = 0.005;
        options.r_max = 0.12;
        options.cross_section_area = tube ? std::numbers::pi * 0.15 * 0.15 : width * width;
        options.footprint = tube ? Footprint{Footprint::Kind::tube, 0.0, 0.0, 0.15, 0.15, 0.15}
                                 : Footprint{Footprint::Kind::box, width, width, 0.0, 0.0, 0.0};
        const PeriodicWidths closed{width, width, false, false};
        const Slab slab{0.0, height};
        const RadialDistribution rdf = radial_distribution(points, closed, slab, options);
        int checked = 0;
        for (std::size_t b = 0; b < rdf.g.size(); ++b) {
            if (rdf.r_low[b] < 0.02) continue;
            const double expected = rdf.pair_count[b] / rdf.g[b];
            EXPECT_NEAR(rdf.g[b], 1.0, 5.0 * std::sqrt(2.0 / expected))
                << (tube ? "tube" : "box") << " r " << rdf.r_centre[b];
            ++checked;
        }
        EXPECT_GT(checked, 15);
        options.footprint = {};
        const RadialDistribution whole = radial_distribution(points, closed, slab, options);
        EXPECT_LT(whole.g.back(), 0.85) << (tube ? "tube" : "box");
    }
}

// analyze_run on a closed box with the two opposite-wall particles of the test above, one column
// each: no stack, no gap neighbour, no RDF pair between the columns, and analysis.json says so.
TEST(ClosedBoxAnalysis, AnalyzeRunCountsNoPairAcrossTheWalls) {
    io::RunData run;
    run.config.particles.aspect_ratio = 1.0;
    run.config.particles.equivalent_diameter = 0.01;
    run.config.box.width_x = run.config.box.width_y = 0.06;
    run.config.container.shape = "box";
    const Cylinder shape = particle_shape(run.config.particles);
    // Columns of 8 touching cylinders (faces 1 um deep) at x = R + 0.1 mm and W - R - 0.1 mm.
    for (int k = 0; k < 8; ++k)
        for (double x : {shape.radius + 1e-4, 0.06 - shape.radius - 1e-4}) {
            run.packing.poses.push_back(
                Pose{{x, 0.03, (0.5 + k) * shape.length - k * 1e-6}, Quat{}});
            run.packing.shapes.push_back(shape);
            run.packing.velocities.push_back({});
            run.packing.angular_velocities.push_back({});
        }
    AnalysisOptions options;
    options.slab_bottom = 0.0;
    options.slab_top = 0.08;
    const RunAnalysis closed = analyze_run(run, options);
    // The columns are 0.0498 m apart in x, beyond the RDF's reach (capped at half the width);
    // through the periodic face they would be 0.0102 m apart.
    double rdf_pairs = 0.0;
    for (double c : closed.rdf.pair_count) rdf_pairs += c;
    // The brute-force count of plain distances in the RDF's range: the pairs within a column.
    double column_pairs = 0.0;
    const double reach = closed.rdf.r_high.back() * closed.rdf.length_unit;
    const double low = closed.rdf.r_low.front() * closed.rdf.length_unit;
    for (std::size_t i = 0; i < run.packing.poses.size(); ++i)
        for (std::size_t j = 0; j < run.packing.poses.size(); ++j) {
            if (i == j) continue;
            const double r = norm(run.packing.poses[j].position - run.packing.poses[i].position);
            if (r >= low && r < reach) column_pairs += 1.0;
        }
    EXPECT_DOUBLE_EQ(rdf_pairs, column_pairs);
    for (const StackStatistics& s : closed.stacks) EXPECT_EQ(s.particles_in_stacks, 16);
    for (const StackStatistics& s : closed.stacks) EXPECT_EQ(s.stack_count, 2);
    const nlohmann::ordered_json json = analysis_json(closed);
    EXPECT_EQ(json["container"]["shape"], "box");
    EXPECT_EQ(json["container"]["periodic_images"], false);
    EXPECT_TRUE(json["container"].contains("closed_container_notes"));
    EXPECT_NEAR(json["container"]["bulk_porosity"].get<double>(), closed.packing.porosity, 0.0);

    // The same bed as a periodic box: the RDF counts pairs between the columns through the face.
    run.config.container.shape = "periodic_box";
    const RunAnalysis periodic = analyze_run(run, options);
    for (const StackStatistics& s : periodic.stacks) EXPECT_EQ(s.stack_count, 2);
    double periodic_pairs = 0.0;
    for (double c : periodic.rdf.pair_count) periodic_pairs += c;
    EXPECT_GT(periodic_pairs, rdf_pairs);
}

}  // namespace
}  // namespace cylpack::analysis
