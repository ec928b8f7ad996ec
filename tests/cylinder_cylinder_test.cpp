// Cylinder-cylinder narrow phase, collide() as a whole: hand-derived contacts of every scenario,
// separation proofs, and the worst cases of the reference tests.
#include "contact/cylinder_cylinder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/cylinder_pair_checks.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

using testing::directional;
using testing::expect_finite;
using testing::expect_section_centroid;
using testing::expect_vec_near;
using testing::make_pose;
using testing::sampled_minimum;

// ------------------------------------------------------------------------- hand-derived cases

TEST(CylinderCylinder, CoaxialStackedDisksAreFaceFaceWithLensAtCentre) {
    // Two disks R = 1, L = 0.2 on the z axis, centres 0.19 apart: overlap 0.2 - 0.19 = 0.01 along
    // +z (the band would need 2R = 2). The lens is the whole disk: point on the axis at mid-depth,
    // z = L/2 - overlap/2 = 0.095.
    const Cylinder disk{1.0, 0.2};
    const auto g =
        collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk, make_pose({0, 0, 0.19}, {0, 0, 1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    expect_vec_near(g.point, {0, 0, 0.095}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::face_face);
}

TEST(CylinderCylinder, AntiparallelStackedDisksAreFaceFace) {
    // Same as above with j's axis reversed (a cylinder is symmetric): identical answer.
    const Cylinder disk{1.0, 0.2};
    const auto g =
        collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk, make_pose({0, 0, 0.19}, {0, 0, -1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    EXPECT_EQ(g.scenario, Scenario::face_face);
}

TEST(CylinderCylinder, OffsetStackedDisksPutPointAtLensCentroid) {
    // Equal disks R = 1 offset by e = 1 sideways: symmetric lens, centroid at e/2 = 0.5.
    // The band direction gives 2R - e = 1 > 0.01, so the face wins.
    const Cylinder disk{1.0, 0.2};
    const auto g =
        collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk, make_pose({1.0, 0, 0.19}, {0, 0, 1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    expect_vec_near(g.point, {0.5, 0, 0.095}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::face_face);
}

TEST(CylinderCylinder, UnequalOffsetDisksLensCentroidMatchesIntegration) {
    // R_i = 1, R_j = 0.5 at lateral distance 1: the lens centroid is integrated numerically
    // here (midpoint rule over a grid), independent of the closed form in the code.
    const Cylinder disk_i{1.0, 0.2}, disk_j{0.5, 0.1};
    const auto g = collide(disk_i, make_pose({0, 0, 0}, {0, 0, 1}), disk_j,
                           make_pose({0, 1.0, 0.14}, {0, 0, 1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.1 + 0.05 - 0.14, 1e-12);
    EXPECT_EQ(g.scenario, Scenario::face_face);
    double area = 0.0, moment = 0.0;
    const int cells = 2000;
    for (int a = 0; a < cells; ++a) {
        for (int b = 0; b < cells; ++b) {
            const double x = -1.0 + 2.0 * (a + 0.5) / cells, y = -1.0 + 2.0 * (b + 0.5) / cells;
            if (x * x + y * y <= 1.0 && x * x + (y - 1.0) * (y - 1.0) <= 0.25) {
                area += 1.0;
                moment += y;
            }
        }
    }
    EXPECT_NEAR(g.point.y, moment / area, 2e-4);
    EXPECT_NEAR(g.point.x, 0.0, 1e-12);
    EXPECT_NEAR(g.point.z, 0.1 - 0.5 * g.overlap, 1e-12);
}

TEST(CylinderCylinder, RodLyingAcrossAFaceIsFaceBand) {
    // Disk i (R 1, L 0.2, axis z); rod j (R 0.1, L 1.2, axis x) at (0.8, 0, 0.196): overlap
    // L_i/2 + R_j - 0.196 = 0.004 along +z. The rod's contact line x in [0.2, 1.4] meets the face
    // disk over x in [0.2, 1.0]: middle x = 0.6, at mid-depth z = 0.1 - 0.002 = 0.098.
    const auto g = collide(Cylinder{1.0, 0.2}, make_pose({0, 0, 0}, {0, 0, 1}), Cylinder{0.1, 1.2},
                           make_pose({0.8, 0, 0.196}, {1, 0, 0}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.004, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    expect_vec_near(g.point, {0.6, 0, 0.098}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::face_band);
}

TEST(CylinderCylinder, TiltedEdgeInAFaceIsFaceEdge) {
    // i: R 1, L 1, axis z. j: R 0.5, L 1, axis tilted 30 deg about y, a_j = (1/2, 0, sqrt3/2).
    // h_j(z) = (L_j/2) cos30 + R_j sin30 = 0.4330127 + 0.25; with
    // d = (0.2, 0.1, 0.5 + h_j(z) - 0.01) the face of i gives depth
    // L_i/2 + h_j(a_i) - a_i.d = 0.01. The deepest rim point of j is
    // E = d - (L_j/2) a_j + R_j (sqrt3/2, 0, -1/2) = (0.383013, 0.1, 0.49), well inside the face
    // (radius 0.396 < 1), so sideways pushes cost far more. Point: the centroid of the contact
    // section, the corner of j cut by the mid-depth plane z = 0.495; it lies within the corner's
    // reach of E + 0.005 z: 0.005 / sin30 along the face, 0.005 / cos30 along the band.
    const double c30 = std::sqrt(3.0) / 2.0;
    const Vec3 a_j{0.5, 0, c30};
    const double h_j = 0.5 * c30 + 0.25;
    const Vec3 d{0.2, 0.1, 0.5 + h_j - 0.01};
    const auto g = collide(Cylinder{1.0, 1.0}, make_pose({0, 0, 0}, {0, 0, 1}), Cylinder{0.5, 1.0},
                           make_pose(d, a_j));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    const Vec3 e = d - 0.5 * a_j + 0.5 * Vec3{c30, 0, -0.5};
    EXPECT_NEAR(e.z, 0.49, 1e-12);
    EXPECT_LE(norm(g.point - (e + Vec3{0, 0, 0.005})), 0.005 / 0.5 + 0.005 / c30);
    expect_section_centroid(g, Cylinder{1.0, 1.0}, make_pose({0, 0, 0}, {0, 0, 1}),
                            Cylinder{0.5, 1.0}, make_pose(d, a_j), 0.01);
    EXPECT_EQ(g.scenario, Scenario::face_edge);
}

TEST(CylinderCylinder, SideBySideParallelRodsAreBandBandParallel) {
    // Rods R 0.1, L 1 along x, j at (0.3, 0.19, 0): overlap 2R - 0.19 = 0.01 along +y. Common
    // stretch x in [-0.2, 0.5], middle 0.15; point at y = R - overlap/2 = 0.095.
    const Cylinder rod{0.1, 1.0};
    const auto g =
        collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod, make_pose({0.3, 0.19, 0}, {1, 0, 0}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 1, 0}, 1e-12, "normal");
    expect_vec_near(g.point, {0.15, 0.095, 0}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::band_band_parallel);
}

TEST(CylinderCylinder, CrossedPerpendicularRodsAreBandBandSkewed) {
    // Rods R 0.1, L 1: i along x, j along y at (0.1, -0.05, 0.19). Axes 0.19 apart, closest points
    // (0.1, 0, 0) and (0.1, 0, 0.19) inside both segments: depth R_i + R_j - 0.19 = 0.01 along z;
    // point midway between (0.1, 0, 0.1) and (0.1, 0, 0.09).
    const Cylinder rod{0.1, 1.0};
    const auto g = collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod,
                           make_pose({0.1, -0.05, 0.19}, {0, 1, 0}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    expect_vec_near(g.point, {0.1, 0, 0.095}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::band_band_skewed);
}

TEST(CylinderCylinder, TiltedDiskRimAgainstABandIsBandEdge) {
    // i: rod R 0.5, L 2, axis z. j: disk R 0.5, L 0.2, axis a_j = (sin30, 0, cos30), at
    // d = (R_i + h_j(x) - 0.01, 0, 0), h_j(x) = 0.1 sin30 + 0.5 cos30. n = x is critical on the
    // band circle by the y -> -y mirror; tilting n towards +-z costs L_i/2 = 1 per radian against a
    // gain of at most |z . P_j| = 0.163, so it is the minimum: depth 0.01. Deepest point of j:
    // d - 0.1 a_j + 0.5 (-cos30, 0, sin30) = (0.49, 0, 0.25 - 0.0866). Point: on the mid-depth
    // plane x = 0.495, at the centroid of j's rim corner cut by it (brute force).
    const double c30 = std::sqrt(3.0) / 2.0;
    const Vec3 a_j{0.5, 0, c30};
    const double h_j = 0.1 * 0.5 + 0.5 * c30;
    const Vec3 d{0.5 + h_j - 0.01, 0, 0};
    const auto g = collide(Cylinder{0.5, 2.0}, make_pose({0, 0, 0}, {0, 0, 1}), Cylinder{0.5, 0.2},
                           make_pose(d, a_j));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {1, 0, 0}, 1e-9, "normal");
    EXPECT_NEAR(g.point.x, 0.495, 1e-12);
    EXPECT_LE(norm(g.point - Vec3{0.495, 0, 0.25 - 0.1 * c30}), 0.005 / 0.5 + 0.005 / c30);
    expect_section_centroid(g, Cylinder{0.5, 2.0}, make_pose({0, 0, 0}, {0, 0, 1}),
                            Cylinder{0.5, 0.2}, make_pose(d, a_j), 0.01);
    EXPECT_EQ(g.scenario, Scenario::band_edge);
}

// Two equal cylinders where j is i turned half a turn about a line through C perpendicular to n:
// the half turn swaps the bodies and n -> -n, so the top-rim point P_i = (0.5, 0, 0.5) of i (whose
// normal cone holds n = (1, 0, 1)/sqrt2) and its image P_j = P_i - overlap n are a critical pair of
// f in the edge-edge region with f = overlap. The rotation line t mixes the rim tangent y and
// (1, 0, -1)/sqrt2 so that the two rim tangents are not parallel.
struct RimPairConstruction {
    Cylinder shape{0.5, 1.0};
    Vec3 n, point, x_j, a_j;
};
RimPairConstruction rim_pair(double overlap) {
    RimPairConstruction r;
    const double s = 1.0 / std::sqrt(2.0);
    r.n = {s, 0, s};
    const Vec3 t = normalized(s * Vec3{0, 1, 0} + s * s * Vec3{1, 0, -1});
    const Vec3 p_i{0.5, 0, 0.5};
    r.point = p_i - (0.5 * overlap) * r.n;
    const auto half_turn = [&](Vec3 v) { return 2.0 * dot(v, t) * t - v; };
    r.x_j = r.point + half_turn(Vec3{0, 0, 0} - r.point);
    r.a_j = half_turn({0, 0, 1});
    return r;
}

TEST(CylinderCylinder, TwoRimsTouchingAreEdgeEdge) {
    const RimPairConstruction r = rim_pair(0.01);
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1}), pose_j = make_pose(r.x_j, r.a_j);
    // f at the constructed normal is the overlap by construction ...
    EXPECT_NEAR(directional(r.shape, pose_i, r.shape, pose_j, r.n), 0.01, 1e-12);
    // ... and no sampled direction does better, so it is the depth.
    EXPECT_GE(sampled_minimum(r.shape, pose_i, r.shape, pose_j, 40000), 0.01 - 1e-12);
    const auto g = collide(r.shape, pose_i, r.shape, pose_j);
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-10);
    expect_vec_near(g.normal, r.n, 1e-7, "normal");
    // The half turn maps the contact section onto itself, so its centroid lies on the turn's
    // line through r.point (along t, perpendicular to n).
    const double s = 1.0 / std::sqrt(2.0);
    const Vec3 t = normalized(s * Vec3{0, 1, 0} + s * s * Vec3{1, 0, -1});
    Vec3 off_line = reject(g.point - r.point, t);
    EXPECT_LE(norm(off_line), 1e-3 * 0.1);
    expect_section_centroid(g, r.shape, make_pose({0, 0, 0}, {0, 0, 1}), r.shape,
                            make_pose(r.x_j, r.a_j), 0.01);
    EXPECT_EQ(g.scenario, Scenario::edge_edge);
}

TEST(CylinderCylinder, GuoSpecialCaseRadialBeatsAxialPush) {
    // Guo et al. (2012): j's rim point E lies inside i near i's top edge with radial overlap
    // (0.015) greater than its axial overlap (0.01), yet the axial push is not available: E's
    // normal cone does not hold -z, and pushing j up drags lower rim points through i's face.
    // i: R 1, L 1, axis z. j: disk R 0.5, L 0.2, axis a_j = (sin70, 0, cos70). E is j's support
    // point in -x: E = d - (L_j/2) a_j + R_j (-cos70, 0, sin70). In the mirror plane y = 0, f is
    // piecewise concave between the kinks (face of i, band of i, face and band of j), so the
    // minimum is the band of i: depth R_i + h_j(x) - d_x, normal +x, band-edge.
    // Covered by the band circle search (c), not by any special criterion.
    const double s70 = std::sin(70.0 * pi / 180.0), c70 = std::cos(70.0 * pi / 180.0);
    const Vec3 a_j{s70, 0, c70};
    const Vec3 e_offset = -0.1 * a_j + 0.5 * Vec3{-c70, 0, s70};
    const Vec3 d{1.25, 0, 0.5 - 0.01 - e_offset.z};
    const Vec3 e = d + e_offset;
    const double radial = 1.0 - e.x, axial = 0.5 - e.z;
    EXPECT_NEAR(axial, 0.01, 1e-12);
    EXPECT_GT(radial, axial);
    const double h_jx = 0.1 * s70 + 0.5 * c70;
    EXPECT_NEAR(radial, 1.0 + h_jx - d.x, 1e-12);
    const Cylinder ci{1.0, 1.0}, cj{0.5, 0.2};
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1}), pose_j = make_pose(d, a_j);
    EXPECT_GE(sampled_minimum(ci, pose_i, cj, pose_j, 40000), radial - 1e-12);
    const auto g = collide(ci, pose_i, cj, pose_j);
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, radial, 1e-10);
    expect_vec_near(g.normal, {1, 0, 0}, 1e-7, "normal");
    EXPECT_NEAR(g.point.x, e.x + 0.5 * radial, 1e-9);
    expect_section_centroid(g, ci, pose_i, cj, pose_j, 0.01);
    EXPECT_EQ(g.scenario, Scenario::band_edge);
}

TEST(CylinderCylinder, ThinDiskStraddlingAnEdgeIsBandEdge) {
    // Paper Fig. 2a: i (R 1, L 1, axis z); thin disk j (R 0.5, L 0.1, axis y, tangent to i's rim
    // at the corner (1, 0, 0.5)) centred on the outward diagonal: d = corner + (R_j - 0.01) n,
    // n = (1, 0, 1)/sqrt2. i's edge pierces both faces of j (at y = +-0.05 i's rim is at
    // x = cos(0.05) and lies inside j's radius), so both rims of j touch that one edge of i.
    // On j's band circle f(phi) = R_j - c (sin phi + cos phi) is least at n; leaving the circle
    // costs (L_j/2)|n.y| at first order and gains nothing (the support point of i has y = 0):
    // depth 0.01, normal n, band of j against the edge of i; point = corner - 0.005 n.
    // Covered by the band circle search (d): no special case.
    const double s = 1.0 / std::sqrt(2.0);
    const Vec3 n{s, 0, s}, corner{1, 0, 0.5};
    const Vec3 d = corner + (0.5 - 0.01) * n;
    const Cylinder ci{1.0, 1.0}, cj{0.5, 0.1};
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1}), pose_j = make_pose(d, {0, 1, 0});
    const Vec3 rim_at_face{std::cos(0.05), std::sin(0.05), 0.5};
    const Vec3 in_plane = reject(rim_at_face - d, {0, 1, 0});
    EXPECT_LT(norm(in_plane), 0.5);
    EXPECT_GE(sampled_minimum(ci, pose_i, cj, pose_j, 40000), 0.01 - 1e-12);
    const auto g = collide(ci, pose_i, cj, pose_j);
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-10);
    expect_vec_near(g.normal, n, 1e-7, "normal");
    EXPECT_NEAR(dot(g.point - (corner - 0.005 * n), n), 0.0, 1e-9);
    expect_section_centroid(g, ci, pose_i, cj, pose_j, 0.01);
    EXPECT_EQ(g.scenario, Scenario::band_edge);
}

TEST(CylinderCylinder, CrossingRodEndsAreFoundOffTheAxisSegments) {
    // Paper Fig. 2b: rods R 0.1, L 2; i along x (x in [-1, 1]), j along y centred at
    // (1.04, 1.06, 0) (y in [0.06, 2.06]). The axis lines' closest points (x = 1.04 on i, y = 0 on
    // j) lie off both segments, so the band-band criterion misses it; the crossing direction z
    // gives only the bound 0.2. In the plane z = 0 (mirror), with i's corner (1, 0.1, 0) and j's
    // corner (0.94, 0.06, 0) as support points, f(phi) = 0.06 cos phi + 0.04 sin phi is concave:
    // the minimum is the face of j, n = +y, depth L_j/2 + R_i - d_y = 0.04 (face-band). The
    // contact line of i (y = 0.1) lies under j's face for x in [0.94, 1.0]: point (0.97, 0.08, 0).
    // Covered by the face candidate (a) of j taking the minimum.
    const Cylinder rod{0.1, 2.0};
    const Pose pose_i = make_pose({0, 0, 0}, {1, 0, 0}),
               pose_j = make_pose({1.04, 1.06, 0}, {0, 1, 0});
    EXPECT_GE(sampled_minimum(rod, pose_i, rod, pose_j, 40000), 0.04 - 1e-12);
    const auto g = collide(rod, pose_i, rod, pose_j);
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.04, 1e-12);
    expect_vec_near(g.normal, {0, 1, 0}, 1e-12, "normal");
    expect_vec_near(g.point, {0.97, 0.08, 0}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::face_band);
}

TEST(CylinderCylinder, CrossingRodEndsLiftedOutOfPlaneStayExact) {
    // The same crossing with j lifted by 0.12 along z: the contact now mixes the rods' ends and
    // bands; only the brute-force bound is known, and the result must meet it.
    const Cylinder rod{0.1, 2.0};
    const Pose pose_i = make_pose({0, 0, 0}, {1, 0, 0}),
               pose_j = make_pose({1.04, 1.06, 0.12}, {0, 1, 0});
    const double bound = sampled_minimum(rod, pose_i, rod, pose_j, 200000);
    const auto g = collide(rod, pose_i, rod, pose_j);
    ASSERT_GT(bound, 0.0);
    ASSERT_TRUE(g.touching);
    EXPECT_LE(g.overlap, bound + 1e-12);
    EXPECT_GE(g.overlap, bound - 1e-4);
}

// ------------------------------------------------------------------------- separated pairs

TEST(CylinderCylinder, ClearlyApartPairsDoNotTouch) {
    const Cylinder c{0.5, 1.0};
    EXPECT_FALSE(
        collide(c, make_pose({0, 0, 0}, {0, 0, 1}), c, make_pose({10, 0, 0}, {1, 0, 0})).touching);
    EXPECT_FALSE(
        collide(c, make_pose({0, 0, 0}, {0, 0, 1}), c, make_pose({0, 0, 3}, {0, 0, 1})).touching);
}

TEST(CylinderCylinder, OverlappingBoundingSpheresButApartBodies) {
    // Rods R 0.1, L 2 along x and y with centres (0,0,0) and (1.2, 1.2, 0): bounding spheres
    // (radius 1.005) overlap as |d| = 1.697, but i ends at x = 1 while j starts at x = 1.1.
    const Cylinder rod{0.1, 2.0};
    EXPECT_FALSE(
        collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod, make_pose({1.2, 1.2, 0}, {0, 1, 0}))
            .touching);
    // Two tilted disks rim to rim with a 0.01 gap (the rim construction with negative overlap).
    const RimPairConstruction r = rim_pair(-0.01);
    EXPECT_FALSE(collide(r.shape, make_pose({0, 0, 0}, {0, 0, 1}), r.shape, make_pose(r.x_j, r.a_j))
                     .touching);
}

TEST(CylinderCylinder, TangencyIsResolvedToANanometreOfTheSize) {
    // Each configuration is built with overlap +-1e-9 (sizes about 1): touching exactly when
    // positive. The depth 1e-9 itself is returned.
    const Cylinder disk{1.0, 0.2}, rod{0.1, 1.0};
    for (const double gap : {1e-9, -1e-9}) {
        const bool expected = gap > 0.0;
        const auto stack = collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk,
                                   make_pose({0.3, 0.2, 0.2 - gap}, {0, 0, 1}));
        EXPECT_EQ(stack.touching, expected) << "face-face " << gap;
        const auto crossed = collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod,
                                     make_pose({0.1, -0.05, 0.2 - gap}, {0, 1, 0}));
        EXPECT_EQ(crossed.touching, expected) << "band-band skewed " << gap;
        const RimPairConstruction r = rim_pair(gap);
        const auto rims =
            collide(r.shape, make_pose({0, 0, 0}, {0, 0, 1}), r.shape, make_pose(r.x_j, r.a_j));
        EXPECT_EQ(rims.touching, expected) << "edge-edge " << gap;
        const double c30 = std::sqrt(3.0) / 2.0;
        const double h_j = 0.1 * 0.5 + 0.5 * c30;
        const auto band_edge =
            collide(Cylinder{0.5, 2.0}, make_pose({0, 0, 0}, {0, 0, 1}), Cylinder{0.5, 0.2},
                    make_pose({0.5 + h_j - gap, 0, 0}, {0.5, 0, c30}));
        EXPECT_EQ(band_edge.touching, expected) << "band-edge " << gap;
        if (expected) {
            EXPECT_NEAR(stack.overlap, gap, 1e-15);
            EXPECT_NEAR(crossed.overlap, gap, 1e-15);
            EXPECT_NEAR(rims.overlap, gap, 1e-13);
            EXPECT_NEAR(band_edge.overlap, gap, 1e-13);
        }
    }
}

// ------------------------------------------------------------------------- regressions

// Worst cases printed by narrow_phase_reference_test (family and pair index) before the rim-rim
// search became exhaustive, with the support-function reference's signed depth (m) and normal.
// Every one was a missed global minimum of f: depth or normal off, or separated pairs called
// touching. The rims were sampled at 16 points and Newton-refined from the best few samples;
// rim-rim critical points next to one another (nearly parallel rim tangents: shallow, curved
// valleys of f) and on rims pruned by a plane test without the depth margin went unseen.
struct ReferenceRow {
    const char* name;
    Cylinder ci;
    Pose pi_;
    Cylinder cj;
    Pose pj;
    double signed_depth;  // reference min of f over the sphere (m)
    Vec3 normal;          // its minimiser
};

const ReferenceRow reference_rows[] = {
    {"edge_on_edge 120",
     {0.0034931065173681702, 0.020488791860110076},
     {{-0.032599226789864592, -0.0071727275214493336, 0.021087755249060623},
      {-0.28204629579800194, 0.2600595064806403, 0.92301477761840678, 0.029371081248650909}},
     {0.0040121075971371401, 0.015530837144940867},
     {{-0.047947964614319771, -0.010950399753895623, 0.015905235349530557},
      {0.1161083411220723, 0.76373171584827593, 0.10890985866564225, -0.62559680467115442}},
     1.7350530734372427e-12,
     {-0.91421782543370278, -0.40346682969209835, 0.037686668697021745}},
    {"edge_on_edge 139",
     {0.010554177426062569, 0.0022443533186680318},
     {{0.0073855821076619591, 0.023093739685911132, -0.018873614300612004},
      {0.85563516612502943, -0.26209674250449916, -0.43527780795577109, -0.098625503597914874}},
     {0.0034906060936397724, 0.020518155820965341},
     {{0.0066678399704697489, 0.02868402855255921, -0.0021482031205560747},
      {0.84857332674842756, -0.3039769109464856, -0.43158913283625772, 0.035385974060154826}},
     2.2427877214292735e-05,
     {-0.43459739284222854, 0.48293310878860474, 0.76019781542077025}},
    {"edge_on_edge 2104",
     {0.003530133272734777, 0.020061241476224588},
     {{-0.026191577906980186, 0.040092189190514632, 0.029702898401430755},
      {-0.28980142226562428, 0.3778260065302575, -0.84530978959687364, -0.24230972752637986}},
     {0.0083985012176451216, 0.0035443485986124605},
     {{-0.016143445053119671, 0.054344963851484615, 0.0219161781748765},
      {-0.25117331259488979, -0.094123839169059462, -0.036033281109732959, -0.96268077398099816}},
     7.6571106647362053e-05,
     {0.4977123894977265, 0.72762479780042477, -0.47206411743147181}},
    {"edge_on_edge 219",
     {0.0093656659620463649, 0.0028501169471271482},
     {{0.0033724058167831929, -0.0018084990211791397, 0.027612248195994893},
      {-0.54621892472213585, 0.66982374642026365, -0.24240497740475281, -0.44070496019028155}},
     {0.003392636279006754, 0.021720279269110663},
     {{0.0039829148973697555, 0.011130774384045052, 0.034201833206676906},
      {0.2868918576218531, -0.56748055281359644, -0.65586746880319058, -0.40681291470939474}},
     -3.375989326009389e-05,
     {-0.2081928219470062, 0.81717623911240844, 0.53747441159541909}},
    {"edge_on_edge 1862",
     {0.0072916649105730638, 0.0047020430811658756},
     {{0.048953087878782393, 0.0079156104889602473, 0.024107333310573874},
      {-0.42932678993769524, 0.88637512809233299, -0.043922483918366409, 0.1675961071968422}},
     {0.0038864836662369099, 0.016551079129354242},
     {{0.05402936036645023, 0.011172877194628839, 0.011664876475269965},
      {0.82304910562226907, 0.53152884689309166, 0.13259272691238158, -0.14995473792055367}},
     3.3986355396642409e-13,
     {0.49997672944280408, -0.11137065401808724, -0.85884797690817238}},
    {"stacked_disks 7660",
     {0.0099713385233810622, 0.0025143925856224349},
     {{0.039434654674821309, -0.035065427384155946, -0.036359028646740468},
      {0.18754378093612678, -0.68928880730345199, -0.59618242011747657, 0.36643524980715919}},
     {0.0078939237733510331, 0.0040119374370712153},
     {{0.0338332038106487, -0.020979606101104675, -0.02896067248414054},
      {0.18996709149074473, -0.69070609835588737, -0.59539844918046214, 0.36378328240593333}},
     1.7714068059615506e-12,
     {0.72638089474709877, 0.18064365861913859, 0.66312793965199235}},
    {"stacked_disks 11155",
     {0.010736699862329504, 0.0021686945245224351},
     {{0.047669212999599947, 0.025391655427467665, -0.0026681061389222018},
      {0.50420896105335955, -0.76424858907176496, 0.23539463216052234, -0.32601654075417824}},
     {0.0067592961472272596, 0.0054718862314043397},
     {{0.049399788711829977, 0.012330040221127138, -0.013307590494804058},
      {0.50420927889330802, -0.7642488501167265, 0.23539410165585931, -0.32601582028911236}},
     -2.6527755903407724e-10,
     {-0.73569022963252895, -0.61719913944570393, 0.278971518780537}},
    {"perpendicular 7075",
     {0.0079625478113960896, 0.0039430828514402591},
     {{-0.049227540839526754, -0.036552824751737746, 0.0020528274721493388},
      {0.14070234353282932, 0.26635073469049297, 0.39267389769618039, 0.86894611266884314}},
     {0.0063307487943411169, 0.0062377770295869994},
     {{-0.047392996502210183, -0.037097004058613901, 0.01582780525029541},
      {-0.1100563843345566, 0.24762017727032726, -0.9040867642714796, -0.33045266339514073}},
     -3.2938947656444353e-05,
     {0.43976705683363021, 0.4002684309731328, 0.80398390462135072}},
    {"perpendicular 1694",
     {0.01075444333294028, 0.0021615442848185733},
     {{0.0078295792317096165, -0.0013984847495878494, -0.030842175157409345},
      {0.01170495578602314, 0.024543885341646025, 0.97734424306098866, 0.20990193485989228}},
     {0.0051150434551401874, 0.0095552345798287884},
     {{0.0051901574840382157, -0.01283583015077224, -0.042739287566801072},
      {0.38651240661771452, 0.56961858852017822, -0.61722637366504329, 0.38101762005865675}},
     5.5347848697234747e-05,
     {-0.11770182693568598, -0.58256308420237934, -0.80421796352768282}},
    {"generic 965",
     {0.0073829888627531901, 0.0045864385813997113},
     {{-0.0025985985810120927, -0.021969311659765341, 0.01328750655750933},
      {0.61975122702773255, -0.070707223903604052, -0.73277742458930906, 0.27193041591135986}},
     {0.0033422548030912192, 0.022380041963703242},
     {{0.0075938792130831063, -0.035227746721269423, 0.023106672527882351},
      {-0.81870850221710034, -0.3322030891999132, -0.31616318863698889, 0.34554064026443898}},
     -4.2831594881942436e-08,
     {0.39171560118214249, -0.73942156165865891, 0.54755332338027396}},
    {"generic 5298",
     {0.0031146516919194137, 0.025770392583672908},
     {{0.033099173240780717, -0.020648065641707659, 0.012916616497828191},
      {-0.41798084383567968, -0.24445319268593727, -0.34790141355771237, 0.80280711084083634}},
     {0.0051347169613966386, 0.0094821536916477774},
     {{0.02540560369125654, -0.013681818324688552, 0.0024796076210404569},
      {-0.53608966112150835, 0.28662361388352353, -0.65717440685773298, 0.44561931979455521}},
     8.1813541382390331e-07,
     {-0.99393800004926003, 0.09175284110729276, -0.060569532000975541}},
    {"nearly_parallel 5878",
     {0.0066900751341730088, 0.0055857052934807335},
     {{0.04969869206018418, 0.041792897803326831, 0.011527625435174419},
      {-0.20158801855350955, -0.87454506182556535, 0.43523709855710269, 0.071427401267183138}},
     {0.0033035268397768, 0.022907849933018351},
     {{0.060311217290972267, 0.050443061000474763, 0.020934916528211125},
      {-0.20161216253748343, -0.87454814397737535, 0.43522676500687463, 0.071384471731168228}},
     7.4098019386958924e-13,
     {0.30044787306773252, 0.29048112891939631, 0.90848873923169171}},
    // Same generator, another seed: nearly equal rim radii, a very shallow valley of f (budget).
    {"edge_on_edge 8626 (seed 12345)",
     {0.0036117989326503444, 0.01916429635063114},
     {{0.049551386657309723, -0.049513476399888207, -0.038944474519724014},
      {-0.31723717905582038, -0.65709483935436086, -0.62370884461825771, -0.28031093711007815}},
     {0.0035853223279245692, 0.019448387417899667},
     {{0.063549758358325173, -0.040721233185013105, -0.050837990962685049},
      {0.087879879907651226, -0.89796115621635619, -0.10065667492103525, -0.41929836921676955}},
     1.103409092984009e-06,
     {0.6585099993338871, 0.50017561944467925, -0.56230679392162397}}};

TEST(CylinderCylinderRegression, ReferenceWorstCasesAreExact) {
    const double tangency = 1e-11;  // 1e-9 d_p with d_p = 10 mm, as in the reference test
    for (const ReferenceRow& row : reference_rows) {
        const auto g = collide(row.ci, row.pi_, row.cj, row.pj);
        expect_finite(g);
        if (row.signed_depth < -tangency) {
            EXPECT_FALSE(g.touching) << row.name << ": apart by " << -row.signed_depth;
            continue;
        }
        if (row.signed_depth <= tangency) {  // either verdict, but no deep contact
            if (g.touching) {
                EXPECT_LE(g.overlap, row.signed_depth + tangency) << row.name;
            }
            continue;
        }
        ASSERT_TRUE(g.touching) << row.name;
        EXPECT_NEAR(g.overlap, row.signed_depth, 0.02 * row.signed_depth + tangency) << row.name;
        // Never below the true minimum (f at any normal bounds the depth from above).
        EXPECT_GE(g.overlap, row.signed_depth * (1.0 - 1e-8) - 1e-14) << row.name;
        EXPECT_NEAR(directional(row.ci, row.pi_, row.cj, row.pj, g.normal), g.overlap, 1e-14)
            << row.name;
        {
            const double angle =
                std::atan2(norm(cross(g.normal, row.normal)), dot(g.normal, row.normal));
            EXPECT_LT(angle, pi / 180.0) << row.name;
        }
    }
}

}  // namespace
}  // namespace cylpack
