// Porosity against the distance to the wall (tube radial profile, closed-box wall profile) against
// analytic truth and brute-force volumes; the tube's analysis.json keys and radial_porosity.csv.
#include "analysis/wall_porosity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analysis/analyze_run.hpp"
#include "analysis/packing_density.hpp"

namespace cylpack::analysis {
namespace {

constexpr double pi = std::numbers::pi;

bool inside(const Cylinder& shape, const Pose& pose, Vec3 point) {
    const Vec3 a = normalized(axis(pose));
    const Vec3 d = point - pose.position;
    const double t = dot(d, a);
    return std::abs(t) <= 0.5 * shape.length &&
           norm_squared(d - t * a) <= shape.radius * shape.radius;
}

Quat random_orientation(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    Quat q{normal(rng), normal(rng), normal(rng), normal(rng)};
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    return Quat{q.w / n, q.x / n, q.y / n, q.z / n};
}

// The unit quaternion turning body z onto the x axis (a horizontal cylinder along x).
Quat along_x() {
    return Quat{std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0};
}

// The chord of a vertical line against a fine sampling of the line: random cylinders and lines.
TEST(VerticalChord, MatchesSampledLine) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const HeightBand band{-0.01, 0.012};
    int hits = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Cylinder shape{0.002 + 0.003 * std::abs(unit(rng)),
                             0.001 + 0.01 * std::abs(unit(rng))};
        const Pose pose{{0.0, 0.0, 0.004 * unit(rng)}, random_orientation(rng)};
        const double x = 0.006 * unit(rng), y = 0.006 * unit(rng);
        const int samples = 20000;
        double sampled = 0.0;
        const double dz = (band.z_high - band.z_low) / samples;
        for (int k = 0; k < samples; ++k)
            sampled += inside(shape, pose, {x, y, band.z_low + (k + 0.5) * dz}) ? dz : 0.0;
        const double chord = vertical_chord_in_band(shape, pose, x, y, band);
        EXPECT_NEAR(chord, sampled, 2.0 * dz) << "trial " << trial;
        hits += chord > 0.0;
    }
    EXPECT_GT(hits, 50);
}

// One vertical cylinder on the axis, the band inside its height: solid inside its radius, void
// outside, in every bin that the radius does not cut.
TEST(RadialPorosity, VerticalCylinderOnTheAxis) {
    const Cylinder shape{0.005, 0.02};
    const std::vector<Cylinder> shapes{shape};
    const std::vector<Pose> poses{Pose{{0.03, 0.03, 0.01}, Quat{}}};
    const HeightBand band{0.002, 0.018};
    ProfileOptions options;
    options.bin_width = 0.0005;
    const auto bins = radial_porosity_profile(shapes, poses, 0.03, 0.03, 0.025, band, options);
    ASSERT_EQ(bins.size(), 50u);
    for (const PorosityBin& b : bins) {
        if (b.high <= shape.radius) {
            EXPECT_NEAR(b.porosity, 0.0, 1e-12) << "r " << b.centre;
        } else if (b.low >= shape.radius) {
            EXPECT_NEAR(b.porosity, 1.0, 1e-12) << "r " << b.centre;
        }
    }
    EXPECT_NEAR(tube_shell_solid_fraction(shapes, poses, 0.03, 0.03, 0.0, band), 1.0, 1e-12);
    // A band twice the particle's height: half solid inside the radius.
    EXPECT_NEAR(tube_shell_solid_fraction(shapes, poses, 0.03, 0.03, 0.003, {0.0, 0.04}), 0.5,
                1e-12);
}

// An off-axis vertical cylinder (centre s from the axis): the shell r is solid over the arc inside
// the particle's disk, 2 acos((r^2 + s^2 - R^2) / (2 r s)) of 2 pi.
TEST(RadialPorosity, OffAxisCylinderGivesTheArcFraction) {
    const double radius = 0.004, s = 0.009;
    const std::vector<Cylinder> shapes{Cylinder{radius, 0.01}};
    const std::vector<Pose> poses{
        Pose{{0.03 + s * std::cos(0.7), 0.03 + s * std::sin(0.7), 0.0}, Quat{}}};
    const HeightBand band{-0.004, 0.004};
    for (double r = s - radius + 1e-5; r < s + radius; r += 0.0003) {
        const double arc = std::acos((r * r + s * s - radius * radius) / (2.0 * r * s)) / pi;
        EXPECT_NEAR(tube_shell_solid_fraction(shapes, poses, 0.03, 0.03, r, band), arc, 2e-5)
            << "r " << r;
    }
    // The bins: the volume mean of the arc fraction over each bin (fine midpoint rule in r).
    ProfileOptions options;
    options.bin_width = 0.0005;
    const auto bins = radial_porosity_profile(shapes, poses, 0.03, 0.03, 0.02, band, options);
    for (const PorosityBin& b : bins) {
        double solid = 0.0, weight = 0.0;
        for (int k = 0; k < 4000; ++k) {
            const double r = b.low + (k + 0.5) * (b.high - b.low) / 4000;
            const double c = (r * r + s * s - radius * radius) / (2.0 * r * s);
            solid += r * (c >= 1.0 ? 0.0 : (c <= -1.0 ? 1.0 : std::acos(c) / pi));
            weight += r;
        }
        EXPECT_NEAR(b.porosity, 1.0 - solid / weight, 2e-4) << "bin at " << b.centre;
    }
}

// A horizontal cylinder along x through the axis, the band holding it whole: for r below R and
// L/2, the shell's solid fraction is (1 / (2 pi H)) integral of 2 sqrt(R^2 - r^2 sin^2 phi) dphi
// = 4 R E(r / R) / (pi H), E the complete elliptic integral of the second kind.
TEST(RadialPorosity, HorizontalCylinderGivesTheEllipticIntegral) {
    const double radius = 0.005, length = 0.03;
    const std::vector<Cylinder> shapes{Cylinder{radius, length}};
    const std::vector<Pose> poses{Pose{{0.02, 0.02, 0.01}, along_x()}};
    const HeightBand band{0.0, 0.025};
    const double height = band.z_high - band.z_low;
    for (double r = 0.0; r < radius; r += 0.0004) {
        const double truth = 4.0 * radius * std::comp_ellint_2(r / radius) / (pi * height);
        EXPECT_NEAR(tube_shell_solid_fraction(shapes, poses, 0.02, 0.02, r, band), truth,
                    2e-4 * truth)
            << "r " << r;
    }
}

// A hand-made bed in a tube: 30 random cylinders inside it. The bulk porosity (the packing
// density's slab volumes over the tube's cross-section) against a Monte Carlo volume of the
// union, and the profile's volume mean against the bulk value. Doubling the quadrature moves no
// bin by 1e-4.
struct TubeBed {
    std::vector<Cylinder> shapes;
    std::vector<Pose> poses;
    double tube_radius = 0.025, axis_x = 0.03, axis_y = 0.03;
};

TubeBed tube_bed() {
    TubeBed bed;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const Cylinder shape{0.004, 0.008};
    const double reach = bounding_radius(shape);
    while (bed.shapes.size() < 30) {
        const double r = (bed.tube_radius - reach) * std::sqrt(unit(rng));
        const double phi = 2.0 * pi * unit(rng);
        const Vec3 c{bed.axis_x + r * std::cos(phi), bed.axis_y + r * std::sin(phi),
                     reach + 0.08 * unit(rng)};
        bool clear = true;
        for (const Pose& p : bed.poses) clear = clear && norm(p.position - c) > 2.0 * reach;
        if (!clear) continue;
        bed.shapes.push_back(shape);
        bed.poses.push_back(Pose{c, random_orientation(rng)});
    }
    return bed;
}

TEST(RadialPorosity, BulkPorosityAgainstBruteForceVolume) {
    const TubeBed bed = tube_bed();
    const HeightBand band{0.01, 0.05};
    PackingDensityOptions options;
    options.equivalent_diameter = 0.01;
    options.slab_bottom = band.z_low;
    options.slab_top = band.z_high;
    options.cross_section_area = pi * bed.tube_radius * bed.tube_radius;
    const PackingDensity density = packing_density(bed.shapes, bed.poses, 1.0, 1.0, options);

    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int samples = 400000;
    int solid = 0;
    for (int k = 0; k < samples; ++k) {
        const double r = bed.tube_radius * std::sqrt(unit(rng)), phi = 2.0 * pi * unit(rng);
        const Vec3 point{bed.axis_x + r * std::cos(phi), bed.axis_y + r * std::sin(phi),
                         band.z_low + (band.z_high - band.z_low) * unit(rng)};
        for (std::size_t p = 0; p < bed.shapes.size(); ++p)
            if (inside(bed.shapes[p], bed.poses[p], point)) {
                ++solid;
                break;
            }
    }
    const double fraction = solid / static_cast<double>(samples);
    const double sigma = std::sqrt(fraction * (1.0 - fraction) / samples);
    EXPECT_NEAR(density.porosity, 1.0 - fraction, 4.0 * sigma);
    EXPECT_GT(fraction, 0.03);

    ProfileOptions profile_options;
    profile_options.bin_width = 0.0005;
    const auto bins = radial_porosity_profile(bed.shapes, bed.poses, bed.axis_x, bed.axis_y,
                                              bed.tube_radius, band, profile_options);
    double mean = 0.0;
    for (const PorosityBin& b : bins) mean += b.porosity * (b.high * b.high - b.low * b.low);
    mean /= bed.tube_radius * bed.tube_radius;
    EXPECT_NEAR(mean, density.porosity, 2e-4);

    profile_options.contour_panels *= 2;
    const auto finer = radial_porosity_profile(bed.shapes, bed.poses, bed.axis_x, bed.axis_y,
                                               bed.tube_radius, band, profile_options);
    ASSERT_EQ(finer.size(), bins.size());
    for (std::size_t k = 0; k < bins.size(); ++k)
        EXPECT_NEAR(finer[k].porosity, bins[k].porosity, 1e-4) << "bin " << k;
}

// A vertical cylinder near the wall x = 0 of a closed box, away from the corners: the inset
// rectangle at distance delta crosses its disk along the line x = delta, a chord
// 2 sqrt(R^2 - (delta - x_c)^2) of the perimeter 2 (W_x - 2 delta) + 2 (W_y - 2 delta).
TEST(WallPorosity, VerticalCylinderNearASideWall) {
    const double radius = 0.004, x_c = 0.0045, width = 0.06;
    const std::vector<Cylinder> shapes{Cylinder{radius, 0.01}};
    const std::vector<Pose> poses{Pose{{x_c, 0.03, 0.005}, Quat{}}};
    const HeightBand band{0.001, 0.009};
    for (double delta = 0.0002; delta < 0.009; delta += 0.0003) {
        const double half = radius * radius - (delta - x_c) * (delta - x_c);
        const double chord = half > 0.0 ? 2.0 * std::sqrt(half) : 0.0;
        const double perimeter = 4.0 * (width - 2.0 * delta);
        EXPECT_NEAR(box_contour_solid_fraction(shapes, poses, width, width, delta, band),
                    chord / perimeter, 1e-6)
            << "delta " << delta;
    }
    ProfileOptions options;
    options.bin_width = 0.0005;
    const auto bins = wall_distance_porosity_profile(shapes, poses, width, width, band, options);
    ASSERT_EQ(bins.size(), 60u);
    for (const PorosityBin& b : bins) {
        double solid = 0.0, weight = 0.0;
        for (int k = 0; k < 4000; ++k) {
            const double d = b.low + (k + 0.5) * (b.high - b.low) / 4000;
            const double half = radius * radius - (d - x_c) * (d - x_c);
            solid += half > 0.0 ? 2.0 * std::sqrt(half) : 0.0;
            weight += 4.0 * (width - 2.0 * d);
        }
        EXPECT_NEAR(b.porosity, 1.0 - solid / weight, 1e-4) << "bin at " << b.centre;
    }
}

// The tube run through analyze_run: the container keys of analysis.json, radial_porosity.csv,
// and the fraction of particles on the tube wall from contacts.csv's wall rows.
TEST(TubeAnalysis, ContainerKeysAndRadialProfileFile) {
    const TubeBed bed = tube_bed();
    io::RunData run;
    run.config.particles.aspect_ratio = 1.0;
    run.config.particles.equivalent_diameter = std::cbrt(4.0 * volume(bed.shapes[0]) / pi);
    run.config.box.width_x = run.config.box.width_y = 0.06;
    run.config.container.shape = "tube";
    run.config.container.diameter = 2.0 * bed.tube_radius;
    run.packing.poses = bed.poses;
    run.packing.shapes = bed.shapes;
    run.packing.velocities.assign(bed.poses.size(), {});
    run.packing.angular_velocities.assign(bed.poses.size(), {});
    for (int i : {3, 5}) {
        io::ContactRecord wall;
        wall.i = i;
        wall.j = static_cast<int>(io::wall_id);
        wall.wall = "tube";
        run.contacts.push_back(wall);
    }
    io::ContactRecord floor;
    floor.i = 7;
    floor.j = static_cast<int>(io::wall_id);
    floor.wall = "floor";
    run.contacts.push_back(floor);
    AnalysisOptions options;
    options.slab_bottom = 0.01;
    options.slab_top = 0.05;
    const RunAnalysis a = analyze_run(run, options);
    const nlohmann::ordered_json json = analysis_json(a);
    const auto& c = json["container"];
    const double d_pe = equivalent_sphere_diameter(bed.shapes[0]);
    EXPECT_EQ(c["shape"], "tube");
    EXPECT_DOUBLE_EQ(c["diameter_m"].get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(c["axis_x_m"].get<double>(), 0.03);
    EXPECT_DOUBLE_EQ(c["axis_y_m"].get<double>(), 0.03);
    EXPECT_NEAR(c["tube_to_particle_ratio"].get<double>(), 0.05 / d_pe, 1e-12);
    EXPECT_DOUBLE_EQ(c["bulk_z_range_m"][0].get<double>(), 0.01);
    EXPECT_DOUBLE_EQ(c["bulk_z_range_m"][1].get<double>(), 0.05);
    PackingDensityOptions density_options;
    density_options.equivalent_diameter = run.config.particles.equivalent_diameter;
    density_options.slab_bottom = 0.01;
    density_options.slab_top = 0.05;
    density_options.cross_section_area = pi * 0.025 * 0.025;
    EXPECT_NEAR(c["bulk_porosity"].get<double>(),
                packing_density(bed.shapes, bed.poses, 1.0, 1.0, density_options).porosity, 1e-12);
    EXPECT_EQ(c["particles_touching_wall"], 2);
    EXPECT_NEAR(c["fraction_touching_wall"].get<double>(), 2.0 / 30.0, 1e-12);
    EXPECT_EQ(c["wall_profile_file"], "radial_porosity.csv");
    EXPECT_LE(c["wall_profile_bin_m"].get<double>(), d_pe / 20.0 + 1e-15);

    bool found = false;
    for (const CurveFile& f : analysis_csv_files(a)) {
        EXPECT_NE(f.name, "wall_porosity.csv");
        if (f.name != "radial_porosity.csv") continue;
        found = true;
        EXPECT_EQ(f.text.substr(0, f.text.find('\n')), "r_m,r_over_dpe,porosity");
    }
    EXPECT_TRUE(found);
    EXPECT_EQ(c["wall_orientation_file"], "wall_orientation.csv");
    int oriented = 0;
    for (const WallOrientationBin& b : a.container.wall_orientation) oriented += b.count;
    EXPECT_EQ(oriented, static_cast<int>(particles_in_slab(a.positions, a.slab).size()));
    ASSERT_FALSE(a.container.wall_profile.empty());
    EXPECT_NEAR(a.container.wall_profile.back().high, 0.025, 1e-15);
}

TEST(RadialPorosity, BadInputIsRefused) {
    const std::vector<Cylinder> shapes{Cylinder{0.005, 0.01}};
    const std::vector<Pose> poses{Pose{{0.0, 0.0, 0.0}, Quat{}}};
    ProfileOptions options;
    EXPECT_THROW(radial_porosity_profile(shapes, poses, 0.0, 0.0, 0.02, {0.0, 0.01}, options),
                 std::invalid_argument);
    options.bin_width = 0.001;
    EXPECT_THROW(radial_porosity_profile(shapes, poses, 0.0, 0.0, 0.02, {0.01, 0.01}, options),
                 std::invalid_argument);
    EXPECT_THROW(radial_porosity_profile(shapes, poses, 0.0, 0.0, 0.0, {0.0, 0.01}, options),
                 std::invalid_argument);
}

}  // namespace
}  // namespace cylpack::analysis
