// The contact point (contact/cylinder_cylinder/contact_point.hpp and contact_section.hpp): the
// centroid of the contact section against a brute-force centroid, its continuity where the support
// point jumps, and the section's extent against a grid of the plane.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder.hpp"
#include "contact/cylinder_cylinder/contact_section.hpp"
#include "support/cylinder_pair_checks.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

using testing::brute_force_section_centroid;
using testing::expect_section_centroid;
using testing::extent;
using testing::in_cylinder;
using testing::make_pose;
using testing::place_at_depth;
using testing::random_pair;
using testing::RandomPair;

// A disk j resting on the face of a wider i, its axis tilted by theta: as theta -> 0 the point
// tends to the lens centroid of the face-face label (here j's face centre over i's face, j well
// inside it), continuously through the 1e-9 rad label tolerance; for theta >> depth / R it tends
// to the lowest rim point (the support point) at mid-depth. In between it moves monotonically
// towards the rim, through the centroid of the face's part beyond the mid-depth plane.
TEST(CylinderCylinderContactPoint, TiltedDiskOnAFaceMovesFromTheLensCentreToTheRim) {
    const Cylinder ci{1.0, 1.0}, cj{0.5, 0.25};
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1});
    const Vec3 centre_j{0.1, 0.05, 0.0};
    const double depth = 0.004;
    double last = -1.0;
    for (const double theta : {0.0, 1e-12, 1e-9, 2e-9, 1e-7, 1e-5, 1e-4, 1e-3, 2e-3, 4e-3, 8e-3,
                               1.6e-2, 3.2e-2, 0.1, 0.3}) {
        const Vec3 a_j{std::sin(theta), 0.0, std::cos(theta)};
        const double lift = extent(cj, a_j, {0, 0, 1}) + 0.5 - depth;
        const Pose pose_j = make_pose(centre_j + Vec3{0, 0, lift}, a_j);
        const auto g = collide(ci, pose_i, cj, pose_j);
        ASSERT_TRUE(g.touching) << theta;
        EXPECT_NEAR(g.overlap, depth, 1e-12) << theta;
        const Vec3 face_centre = centre_j + Vec3{0, 0, lift} - 0.5 * cj.length * a_j;
        const Vec3 rim = face_centre + cj.radius * normalized(reject({1, 0, 0}, a_j));
        // Position along the tilt, from j's face centre (0) to its low rim (R_j).
        const double along = dot(g.point - face_centre, normalized(reject({1, 0, 0}, a_j)));
        EXPECT_NEAR(dot(g.point, {0, 0, 1}), 0.5 - 0.5 * depth, 1e-9) << theta;
        EXPECT_GE(along, last - 1e-9) << theta;
        last = along;
        if (theta * cj.radius < 0.25 * depth) {
            // The whole face lies beyond the mid-depth plane: the section is j's face disk (an
            // ellipse of axes R_j, R_j / cos theta) and the point its centre, the lens centroid.
            EXPECT_NEAR(along, 0.0, 1e-9 + 1e-3 * theta) << theta;
            EXPECT_NEAR(g.point.y, centre_j.y, 1e-9 + 1e-3 * theta) << theta;
        }
        if (theta >= 0.1) {
            // Section: the corner of the rim beyond the plane, within ~ sqrt(2 R (depth/2) / theta)
            // of the rim point along the rim and depth / (2 theta) inwards.
            EXPECT_LE(norm(reject(g.point - rim, {0, 0, 1})), 0.5 * depth / theta + 1e-9) << theta;
        }
        if (theta > 2e-9) expect_section_centroid(g, ci, pose_i, cj, pose_j, 0.01);
    }
    EXPECT_GT(last, 0.95 * cj.radius);
}

// The cases where the support point jumps while overlap and normal barely move: the tilt of j
// changes sign or turns round. The point must move by no more than a small multiple of the tilt
// change times the body size, not by a rim-to-rim distance.
TEST(CylinderCylinderContactPoint, IsContinuousWhereTheSupportPointJumps) {
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1});
    // (1) A disk on a face, tilt 1e-6 rad turning round the vertical (face-edge near face-face).
    {
        const Cylinder ci{1.0, 1.0}, cj{0.5, 0.25};
        Vec3 previous{};
        for (int k = 0; k <= 16; ++k) {
            const double phi = 2.0 * pi * k / 16, theta = 1e-6;
            const Vec3 a_j{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                           std::cos(theta)};
            const auto g = collide(
                ci, pose_i, cj, make_pose({0.2, 0, extent(cj, a_j, {0, 0, 1}) + 0.5 - 0.004}, a_j));
            ASSERT_TRUE(g.touching);
            // Exactly a face-edge normal, reported as face-face: the tilt moves the face's far
            // rim by 1e-6 of its diameter, far inside the 0.004 overlap (reported_scenario).
            EXPECT_EQ(g.scenario, Scenario::face_face);
            if (k > 0) {
                EXPECT_LE(norm(g.point - previous), 1e-5) << k;
            }
            previous = g.point;
        }
    }
    // (2) A rod lying on a face, tilted by +-eps about y (face-edge near face-band): the support
    // point flips between the rod's ends, L apart.
    // (3) A rod beside a rod, tilted by +-eps (band-edge near band-band parallel).
    // The section point does not stay put: it follows the tilt, as a patch centroid must. The
    // section is the rod's strip beyond the mid-depth plane, of half-width sqrt(2 R h(s)) along the
    // rod (h << R), where h falls linearly by eps per unit length from delta/2 at the deep end, so
    // h = h_c - eps s about the middle (h_c = (delta - eps L)/2 for the on-face rod, delta_c / 2
    // with delta_c the depth at the rod's middle beside the column). To first order in eps s / h_c
    // the centroid lies eps L^2 / (24 h_c) from the middle towards the deep end, so +-eps differ
    // by eps L^2 / (12 h_c): 8.8e-3 at eps = 1e-4 (9.3e-3 measured; the 25 % margin covers the
    // curvature of sqrt and the -h^2 term of the half-width). Linear in eps, 1e-6 at eps = 1e-8:
    // continuous, against the support point's jump of L = 1.
    const Cylinder plate{2.0, 1.0}, rod{0.1, 1.0}, column{0.5, 2.0};
    const double depth = 0.002;
    const auto tilt_shift = [](double eps, double length, double half_depth) {
        return 1.25 * eps * length * length / (24.0 * half_depth);
    };
    for (const double eps : {1e-8, 1e-6, 1e-4}) {
        const Vec3 plus{std::cos(eps), 0, std::sin(eps)}, minus{std::cos(eps), 0, -std::sin(eps)};
        const auto on_face = [&](Vec3 a) {
            return collide(plate, pose_i, rod,
                           place_at_depth(plate, pose_i, rod, a, {0, 0, 1}, depth));
        };
        const auto a = on_face(plus), b = on_face(minus);
        ASSERT_TRUE(a.touching && b.touching);
        EXPECT_LE(norm(a.point - b.point),
                  2.0 * tilt_shift(eps, rod.length, 0.5 * (depth - eps * rod.length)) + 1e-9)
            << eps;
        const Vec3 up_plus{std::sin(eps), 0, std::cos(eps)},
            up_minus{-std::sin(eps), 0, std::cos(eps)};
        const auto beside = [&](Vec3 a_j) {
            return collide(column, pose_i, rod, make_pose({0.598, 0, 0.1}, a_j));
        };
        const auto c = beside(up_plus), d = beside(up_minus);
        ASSERT_TRUE(c.touching && d.touching);
        // A band-edge normal, reported as parallel bands: the rod's generator tilts by at most
        // 1e-4 over its length, within the 0.002 overlap and the contact strip.
        EXPECT_EQ(c.scenario, Scenario::band_band_parallel);
        // Depth at the rod's middle: R_column + R_rod - 0.598.
        const double shift = tilt_shift(eps, rod.length, 0.5 * depth);
        EXPECT_LE(norm(c.point - d.point), 2.0 * shift + 1e-9) << eps;
        EXPECT_NEAR(c.point.z, 0.1, 1e-3 + shift) << eps;  // the middle of the rod's contact line
    }
    // (4) Rods crossing at a small angle (band-band skewed near parallel): the clamped closest
    // points of the axes jumped between the ends as the angle changed sign. The labels are
    // band-edge (n across one axis, 1e-4 off the other); the local depth falls by eps per unit
    // length over the common stretch (0.7), so the point follows the tilt as in (3).
    for (const double eps : {1e-6, 1e-4}) {
        const Vec3 plus{std::sin(eps), std::cos(eps), 0}, minus{-std::sin(eps), std::cos(eps), 0};
        const Pose pose_y = make_pose({0, 0, 0}, {0, 1, 0});
        const auto c = collide(rod, pose_y, rod, make_pose({0.198, 0.3, 0}, plus));
        const auto d = collide(rod, pose_y, rod, make_pose({0.198, 0.3, 0}, minus));
        ASSERT_TRUE(c.touching && d.touching);
        EXPECT_LE(norm(c.point - d.point), 2.0 * tilt_shift(eps, 0.7, 0.5 * depth) + 1e-9) << eps;
        EXPECT_NEAR(c.point.y, 0.15, 1e-3) << eps;  // middle of the common stretch [-0.2, 0.5]
    }
}

// Random touching pairs of every aspect ratio: for the labels whose point is the section
// centroid (face-edge, band-edge, edge-edge, band-band skewed), the point is on the mid-depth
// plane, inside both bodies, and within 3 % of the section's size of the brute-force centroid.
// Budget: the 8-chord Gauss-Legendre rule over the section's own extent converges fast where
// the chord length is smooth (disk, ellipse) and band-band skewed is an exact polygon; a kink
// inside the range (a corner of the section) costs up to ~1 % (0.2 % the worst seen); the
// reference is good to about a cell, 0.2-0.5 %.
TEST(CylinderCylinderContactPoint, MatchesBruteForceSectionCentroidOnRandomPairs) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int checked = 0;
    for (int k = 0; k < 400 && checked < 40; ++k) {
        RandomPair p = random_pair(rng);
        const Vec3 towards = normalized(p.pj.position - p.pi_.position);
        if (!(norm(p.pj.position - p.pi_.position) > 0.0)) continue;
        const double smallest =
            std::fmin(std::fmin(p.ci.radius, p.ci.length), std::fmin(p.cj.radius, p.cj.length));
        const Pose pose_j = place_at_depth(p.ci, p.pi_, p.cj, axis(p.pj), towards,
                                           (0.002 + 0.02 * unit(rng)) * smallest);
        const auto g = collide(p.ci, p.pi_, p.cj, pose_j);
        if (!g.touching || g.scenario == Scenario::face_face || g.scenario == Scenario::face_band ||
            g.scenario == Scenario::band_band_parallel)
            continue;
        Vec3 reference;
        double size = 0.0;
        if (!brute_force_section_centroid(p.ci, p.pi_, p.cj, pose_j, g.normal, g.point, reference,
                                          size))
            continue;  // a sliver too thin for the reference grid
        ++checked;
        expect_section_centroid(g, p.ci, p.pi_, p.cj, pose_j, 0.03);
    }
    EXPECT_GE(checked, 20);
}

// The extent of a body's section by a plane (detail::section_extent_from, the range of the
// contact-section integral) against membership tests with in_cylinder: every point of a grid over
// the plane that lies in the body has lo <= xi <= hi, and on the lines xi = lo +- d and
// hi -+ d (d = 1e-3 of the body's size) a fine sampling along e2 finds points of the body just
// inside the extent and none just outside. (The grid's own extremes can stay more than a cell
// inside where the section ends in a sharp corner.) Planes at random, through the axis (n
// perpendicular to it) and across it (n along it).
TEST(CylinderCylinderDetail, SectionExtentMatchesAGridOfThePlane) {
    std::mt19937_64 rng(99);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const auto random_unit = [&] { return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)}); };
    int checked = 0;
    for (int trial = 0; trial < 240; ++trial) {
        const Cylinder c{0.5 + 0.5 * uniform(rng) + 0.6, 0.3 + 1.5 * (1.0 + uniform(rng))};
        const Vec3 a = random_unit();
        Vec3 n = random_unit();
        if (trial % 3 == 1) n = normalized(cross(a, random_unit()));  // plane through the axis
        if (trial % 3 == 2) n = a;                                    // plane across the axis
        Vec3 e1, e2;
        orthonormal_basis(n, e1, e2);
        const Vec3 centre{uniform(rng), uniform(rng), uniform(rng)};
        const Vec3 origin =
            centre + (0.4 * c.radius * uniform(rng)) * n + (0.3 * c.radius * uniform(rng)) * e1;
        const detail::SectionBody body{centre, a, c.radius, 0.5 * c.length};
        const detail::SectionChords chords = detail::section_chords(body, origin, e1, e2);
        double lo = 0.0, hi = 0.0;
        const bool found = detail::section_extent_from(chords, dot(a, n), lo, hi);
        const Pose pose = make_pose(centre, a);
        const double reach = c.radius + c.length;
        constexpr int cells = 400;
        const double cell = 2.0 * reach / cells;
        double grid_lo = HUGE_VAL, grid_hi = -HUGE_VAL;
        int inside = 0;
        for (int p = 0; p < cells; ++p) {
            for (int q = 0; q < cells; ++q) {
                const double xi = -reach + (p + 0.5) * cell, t = -reach + (q + 0.5) * cell;
                if (!in_cylinder(c, pose, origin + xi * e1 + t * e2)) continue;
                ++inside;
                grid_lo = std::fmin(grid_lo, xi);
                grid_hi = std::fmax(grid_hi, xi);
            }
        }
        if (inside < 400) continue;  // a sliver thinner than the grid resolves
        ++checked;
        ASSERT_TRUE(found) << trial;
        EXPECT_LE(lo, grid_lo + 1e-12) << trial;
        EXPECT_GE(hi, grid_hi - 1e-12) << trial;
        const auto line_meets_body = [&](double xi) {
            constexpr int samples = 200000;
            for (int k = 0; k < samples; ++k) {
                const double t = -reach + (k + 0.5) * (2.0 * reach / samples);
                if (in_cylinder(c, pose, origin + xi * e1 + t * e2)) return true;
            }
            return false;
        };
        const double d = 1e-3 * reach;
        EXPECT_TRUE(line_meets_body(lo + d)) << trial;
        EXPECT_TRUE(line_meets_body(hi - d)) << trial;
        EXPECT_FALSE(line_meets_body(lo - d)) << trial;
        EXPECT_FALSE(line_meets_body(hi + d)) << trial;
    }
    EXPECT_GT(checked, 150);
}

}  // namespace
}  // namespace cylpack
