// Cylinder-cylinder narrow phase against hand-derived contacts, separation proofs and properties.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

Pose make_pose(Vec3 position, Vec3 cylinder_axis) {
    return {position, quat_from_z_to(normalized(cylinder_axis))};
}

// Support extent written out again here, so that the checks do not lean on the code under test;
// the sine as |n x a| (unit a) keeps it exact next to a face.
double extent(const Cylinder& c, Vec3 a, Vec3 n) {
    a = normalized(a);
    return 0.5 * c.length * std::fabs(dot(n, a)) + c.radius * norm(cross(n, a));
}

// Directional overlap f(n) = h_i(n) + h_j(n) - n.d: an upper bound on the depth for every n.
double directional(const Cylinder& ci, const Pose& pi_, const Cylinder& cj, const Pose& pj, Vec3 n) {
    return extent(ci, axis(pi_), n) + extent(cj, axis(pj), n) - dot(n, pj.position - pi_.position);
}

// Minimum of f over a Fibonacci grid of directions (brute force): an upper bound on the depth.
double sampled_minimum(const Cylinder& ci, const Pose& pi_, const Cylinder& cj, const Pose& pj,
                       int count) {
    double lowest = HUGE_VAL;
    const double golden = pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / count;
        const double r = std::sqrt(1.0 - z * z);
        const Vec3 n{r * std::cos(golden * k), r * std::sin(golden * k), z};
        lowest = std::fmin(lowest, directional(ci, pi_, cj, pj, n));
    }
    return lowest;
}

void expect_vec_near(Vec3 actual, Vec3 expected, double tolerance, const char* what) {
    EXPECT_NEAR(actual.x, expected.x, tolerance) << what;
    EXPECT_NEAR(actual.y, expected.y, tolerance) << what;
    EXPECT_NEAR(actual.z, expected.z, tolerance) << what;
}

// Whether q lies in the posed cylinder (written out again, independent of the narrow phase).
bool in_cylinder(const Cylinder& c, const Pose& pose, Vec3 q) {
    const Vec3 a = normalized(axis(pose));
    const Vec3 r = q - pose.position;
    const double along = dot(r, a);
    return std::fabs(along) <= 0.5 * c.length && norm_squared(r - along * a) <= c.radius * c.radius;
}

// Brute-force centroid of the contact section (the points of the plane through `level`
// perpendicular to n that lie in both bodies), by point membership on a grid: a coarse pass over
// the bodies' extents in the plane finds part of the section, passes over the box found so far
// widened by half its size on each side find the rest (a coarse cell can miss the thin tips of a
// sliver, and a box grown by a cell or two would keep them missed: that biased the reference by
// up to 8 % of the section), and two fine ones (cells of at most 1/500 of the box) average the
// cell centres inside both. It shares nothing with the narrow phase; its own error is about a
// cell, 0.2-0.5 % of the section's size. size: the larger side of the section's bounding box.
// False if fewer than 2,000 cells hit (a sliver thinner than a coarse cell).
bool brute_force_section_centroid(const Cylinder& ci, const Pose& pi_, const Cylinder& cj,
                                  const Pose& pj, Vec3 n, Vec3 level, Vec3& centroid,
                                  double& size) {
    Vec3 u, v;
    orthonormal_basis(n, u, v);
    const double reach = 0.5 * std::fmin(extent(ci, axis(pi_), u) + extent(ci, axis(pi_), v),
                                          extent(cj, axis(pj), u) + extent(cj, axis(pj), v));
    double lo_u = -reach, hi_u = reach;  // about `level`, which the caller puts in the section
    double lo_v = lo_u, hi_v = hi_u;
    double hits = 0.0;
    for (int pass = 0; pass < 5; ++pass) {
        const int cells = pass < 4 ? 400 : 500;
        const double du = (hi_u - lo_u) / cells, dv = (hi_v - lo_v) / cells;
        double min_u = HUGE_VAL, max_u = -HUGE_VAL, min_v = HUGE_VAL, max_v = -HUGE_VAL;
        Vec3 sum{};
        hits = 0.0;
        for (int a = 0; a < cells; ++a) {
            for (int b = 0; b < cells; ++b) {
                const double x = lo_u + (a + 0.5) * du, y = lo_v + (b + 0.5) * dv;
                const Vec3 q = level + x * u + y * v;
                if (!in_cylinder(ci, pi_, q) || !in_cylinder(cj, pj, q)) continue;
                sum += q;
                hits += 1.0;
                min_u = std::fmin(min_u, x);
                max_u = std::fmax(max_u, x);
                min_v = std::fmin(min_v, y);
                max_v = std::fmax(max_v, y);
            }
        }
        if (hits == 0.0) return false;
        centroid = sum / hits;
        size = std::fmax(max_u - min_u, max_v - min_v);
        const double widen = pass < 2 ? 0.5 : 0.0;
        lo_u = min_u - 1.5 * du - widen * (max_u - min_u);
        hi_u = max_u + 1.5 * du + widen * (max_u - min_u);
        lo_v = min_v - 1.5 * dv - widen * (max_v - min_v);
        hi_v = max_v + 1.5 * dv + widen * (max_v - min_v);
    }
    return hits >= 2000.0;
}

// The contact point: on the mid-depth plane, inside both bodies, and at the brute-force centroid
// of the contact section within `fraction` of its size.
void expect_section_centroid(const ContactGeometry& g, const Cylinder& ci, const Pose& pi_,
                             const Cylinder& cj, const Pose& pj, double fraction) {
    const Vec3 n = g.normal;
    const double level = dot(pi_.position, n) + extent(ci, axis(pi_), n) - 0.5 * g.overlap;
    EXPECT_NEAR(dot(g.point, n), level, 1e-12 * (1.0 + std::fabs(level)));
    const Vec3 inward = g.point;  // on the plane; rounding may leave it 1e-16 outside
    EXPECT_TRUE(in_cylinder(Cylinder{ci.radius * (1 + 1e-9), ci.length * (1 + 1e-9)}, pi_, inward));
    EXPECT_TRUE(in_cylinder(Cylinder{cj.radius * (1 + 1e-9), cj.length * (1 + 1e-9)}, pj, inward));
    Vec3 reference;
    double size = 0.0;
    ASSERT_TRUE(brute_force_section_centroid(ci, pi_, cj, pj, n, g.point, reference, size));
    EXPECT_LE(norm(g.point - reference), fraction * size)
        << "point " << g.point.x << " " << g.point.y << " " << g.point.z << " reference "
        << reference.x << " " << reference.y << " " << reference.z << " size " << size;
}

void expect_finite(const ContactGeometry& g) {
    EXPECT_TRUE(std::isfinite(g.overlap));
    EXPECT_TRUE(std::isfinite(g.normal.x) && std::isfinite(g.normal.y) && std::isfinite(g.normal.z));
    EXPECT_TRUE(std::isfinite(g.point.x) && std::isfinite(g.point.y) && std::isfinite(g.point.z));
}

// ------------------------------------------------------------------------- hand-derived cases

TEST(CylinderCylinder, CoaxialStackedDisksAreFaceFaceWithLensAtCentre) {
    // Two disks R = 1, L = 0.2 on the z axis, centres 0.19 apart: overlap 0.2 - 0.19 = 0.01 along
    // +z (the band would need 2R = 2). The lens is the whole disk: point on the axis at mid-depth,
    // z = L/2 - overlap/2 = 0.095.
    const Cylinder disk{1.0, 0.2};
    const auto g = collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk,
                           make_pose({0, 0, 0.19}, {0, 0, 1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    expect_vec_near(g.point, {0, 0, 0.095}, 1e-12, "point");
    EXPECT_EQ(g.scenario, Scenario::face_face);
}

TEST(CylinderCylinder, AntiparallelStackedDisksAreFaceFace) {
    // Same as above with j's axis reversed (a cylinder is symmetric): identical answer.
    const Cylinder disk{1.0, 0.2};
    const auto g = collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk,
                           make_pose({0, 0, 0.19}, {0, 0, -1}));
    ASSERT_TRUE(g.touching);
    EXPECT_NEAR(g.overlap, 0.01, 1e-12);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-12, "normal");
    EXPECT_EQ(g.scenario, Scenario::face_face);
}

TEST(CylinderCylinder, OffsetStackedDisksPutPointAtLensCentroid) {
    // Equal disks R = 1 offset by e = 1 sideways: symmetric lens, centroid at e/2 = 0.5.
    // The band direction gives 2R - e = 1 > 0.01, so the face wins.
    const Cylinder disk{1.0, 0.2};
    const auto g = collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk,
                           make_pose({1.0, 0, 0.19}, {0, 0, 1}));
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
    // h_j(z) = (L_j/2) cos30 + R_j sin30 = 0.4330127 + 0.25; with d = (0.2, 0.1, 0.5 + h_j(z) - 0.01)
    // the face of i gives depth L_i/2 + h_j(a_i) - a_i.d = 0.01. The deepest rim point of j is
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
    const auto g = collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod,
                           make_pose({0.3, 0.19, 0}, {1, 0, 0}));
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
    // d = (R_i + h_j(x) - 0.01, 0, 0), h_j(x) = 0.1 sin30 + 0.5 cos30. n = x is critical on the band
    // circle by the y -> -y mirror; tilting n towards +-z costs L_i/2 = 1 per radian against a gain
    // of at most |z . P_j| = 0.163, so it is the minimum: depth 0.01. Deepest point of j:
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
    const Pose pose_i = make_pose({0, 0, 0}, {1, 0, 0}), pose_j = make_pose({1.04, 1.06, 0}, {0, 1, 0});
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
    const Pose pose_i = make_pose({0, 0, 0}, {1, 0, 0}), pose_j = make_pose({1.04, 1.06, 0.12}, {0, 1, 0});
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
    EXPECT_FALSE(collide(c, make_pose({0, 0, 0}, {0, 0, 1}), c, make_pose({10, 0, 0}, {1, 0, 0})).touching);
    EXPECT_FALSE(collide(c, make_pose({0, 0, 0}, {0, 0, 1}), c, make_pose({0, 0, 3}, {0, 0, 1})).touching);
}

TEST(CylinderCylinder, OverlappingBoundingSpheresButApartBodies) {
    // Rods R 0.1, L 2 along x and y with centres (0,0,0) and (1.2, 1.2, 0): bounding spheres
    // (radius 1.005) overlap as |d| = 1.697, but i ends at x = 1 while j starts at x = 1.1.
    const Cylinder rod{0.1, 2.0};
    EXPECT_FALSE(collide(rod, make_pose({0, 0, 0}, {1, 0, 0}), rod, make_pose({1.2, 1.2, 0}, {0, 1, 0})).touching);
    // Two tilted disks rim to rim with a 0.01 gap (the rim construction with negative overlap).
    const RimPairConstruction r = rim_pair(-0.01);
    EXPECT_FALSE(collide(r.shape, make_pose({0, 0, 0}, {0, 0, 1}), r.shape, make_pose(r.x_j, r.a_j)).touching);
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
        const auto rims = collide(r.shape, make_pose({0, 0, 0}, {0, 0, 1}), r.shape, make_pose(r.x_j, r.a_j));
        EXPECT_EQ(rims.touching, expected) << "edge-edge " << gap;
        const double c30 = std::sqrt(3.0) / 2.0;
        const double h_j = 0.1 * 0.5 + 0.5 * c30;
        const auto band_edge = collide(Cylinder{0.5, 2.0}, make_pose({0, 0, 0}, {0, 0, 1}), Cylinder{0.5, 0.2},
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

// ------------------------------------------------------------------------- properties

Vec3 random_unit(std::mt19937_64& rng) {
    std::normal_distribution<double> gauss(0.0, 1.0);
    return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
}

Quat random_rotation(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> angle(0.0, 2.0 * pi);
    return quat_from_axis_angle(random_unit(rng), angle(rng));
}

struct RandomPair {
    Cylinder ci, cj;
    Pose pi_, pj;
    // Deep overlaps can have tied minima (a coaxial pair pushed sideways: any direction across
    // the axis), where the normal is not unique; normals and points are compared below this.
    double unique_normal_depth() const {
        return 0.25 * std::fmin(std::fmin(ci.radius, cj.radius), std::fmin(ci.length, cj.length));
    }
};

// Equal-volume cylinders (d_p = 1) with L/D from 0.1 to 6; axes are random, or (one in four each)
// exactly parallel, antiparallel or perpendicular; centres within the bounding-sphere reach.
RandomPair random_pair(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> log_ratio(std::log(0.1), std::log(6.0)), unit(0.0, 1.0);
    RandomPair p;
    p.ci = equal_volume_cylinder(1.0, std::exp(log_ratio(rng)));
    p.cj = equal_volume_cylinder(1.0, std::exp(log_ratio(rng)));
    const Vec3 a_i = random_unit(rng);
    Vec3 a_j = random_unit(rng);
    const double kind = unit(rng);
    if (kind < 0.2) a_j = a_i;
    else if (kind < 0.3) a_j = -a_i;
    else if (kind < 0.45) a_j = normalized(cross(a_i, a_j));
    const double reach = bounding_radius(p.ci) + bounding_radius(p.cj);
    Vec3 offset = (reach * std::cbrt(unit(rng))) * random_unit(rng);
    if (unit(rng) < 0.1) offset = (0.9 * reach * unit(rng)) * a_i;  // coaxial
    p.pi_ = {Vec3{unit(rng), unit(rng), unit(rng)}, quat_from_z_to(a_i)};
    p.pj = {p.pi_.position + offset, quat_from_z_to(a_j)};
    return p;
}

TEST(CylinderCylinderProperties, NeverExceedsAnySampledDirectionAndNeverMissesSeparation) {
    std::mt19937_64 rng(20240611);
    int touching = 0;
    const int pairs = 400;
    for (int k = 0; k < pairs; ++k) {
        const RandomPair p = random_pair(rng);
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        expect_finite(g);
        const double bound = sampled_minimum(p.ci, p.pi_, p.cj, p.pj, 20000);
        if (g.touching) {
            ++touching;
            EXPECT_GT(g.overlap, 0.0);
            EXPECT_NEAR(norm(g.normal), 1.0, 1e-12);
            // The overlap is f at the returned normal ...
            EXPECT_NEAR(directional(p.ci, p.pi_, p.cj, p.pj, g.normal), g.overlap, 1e-12) << k;
            // ... it is no worse than the dense sampling, and no sampled direction separates.
            EXPECT_LE(g.overlap, bound + 1e-12) << k;
            EXPECT_GE(bound, -1e-12) << k;
        }
    }
    EXPECT_GT(touching, pairs / 5);
}

TEST(CylinderCylinderProperties, SwappingBodiesFlipsTheNormalOnly) {
    std::mt19937_64 rng(7);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.cj, p.pj, p.ci, p.pi_);
        ASSERT_EQ(g.touching, h.touching) << k;
        if (!g.touching) continue;
        EXPECT_NEAR(g.overlap, h.overlap, 1e-12) << k;
        if (g.overlap > p.unique_normal_depth()) continue;
        EXPECT_EQ(g.scenario, h.scenario) << k;
        expect_vec_near(g.normal, -h.normal, 1e-6, "normal");
        expect_vec_near(g.point, h.point, 1e-6, "point");
    }
}

TEST(CylinderCylinderProperties, RigidMotionOfThePairMovesTheResult) {
    std::mt19937_64 rng(11);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const Quat q = random_rotation(rng);
        const Vec3 shift = 3.0 * random_unit(rng);
        const auto move = [&](const Pose& pose) {
            return Pose{rotate(q, pose.position) + shift, q * pose.orientation};
        };
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.ci, move(p.pi_), p.cj, move(p.pj));
        ASSERT_EQ(g.touching, h.touching) << k;
        if (!g.touching) continue;
        EXPECT_NEAR(g.overlap, h.overlap, 1e-11) << k;
        if (g.overlap > p.unique_normal_depth()) continue;
        EXPECT_EQ(g.scenario, h.scenario) << k;
        expect_vec_near(rotate(q, g.normal), h.normal, 1e-6, "normal");
        expect_vec_near(rotate(q, g.point) + shift, h.point, 1e-6, "point");
    }
}

TEST(CylinderCylinderProperties, OverlapIsLipschitzInThePose) {
    // Moving j by dx and turning it by dtheta about its centre moves each of its points by at most
    // |dx| + |dtheta| b_j, so the depth changes by no more than that.
    std::mt19937_64 rng(13);
    for (int k = 0; k < 2000; ++k) {
        const RandomPair p = random_pair(rng);
        const double step = 1e-7;
        const Vec3 dx = step * random_unit(rng);
        const Quat turn = quat_from_axis_angle(random_unit(rng), step);
        const Pose moved{p.pj.position + dx, turn * p.pj.orientation};
        const auto g = collide(p.ci, p.pi_, p.cj, p.pj);
        const auto h = collide(p.ci, p.pi_, p.cj, moved);
        const double change = std::fabs(g.overlap - h.overlap);
        EXPECT_LE(change, step + step * bounding_radius(p.cj) + 1e-12) << k;
    }
}

TEST(CylinderCylinderProperties, DegenerateAxesGiveFiniteResults) {
    // Exactly parallel, antiparallel, coaxial and perpendicular axes at every aspect ratio, and
    // near-parallel axes down to 1e-15 rad, over a sweep of offsets.
    for (double ratio_i : {0.1, 0.5, 1.0, 3.0, 6.0}) {
        for (double ratio_j : {0.1, 1.0, 6.0}) {
            const Cylinder ci = equal_volume_cylinder(1.0, ratio_i), cj = equal_volume_cylinder(1.0, ratio_j);
            const double reach = bounding_radius(ci) + bounding_radius(cj);
            for (double tilt : {0.0, 1e-15, 1e-12, 1e-9, 1e-6, pi / 2, pi / 2 - 1e-12, pi, pi - 1e-13}) {
                const Vec3 a_j{std::sin(tilt), 0, std::cos(tilt)};
                for (int s = 0; s <= 20; ++s) {
                    for (const Vec3 dir : {Vec3{0, 0, 1}, Vec3{1, 0, 0}, normalized(Vec3{1, 1, 1}), Vec3{0, 1, 0}}) {
                        const Vec3 offset = (reach * s / 20.0) * dir;
                        const auto g = collide(ci, make_pose({0, 0, 0}, {0, 0, 1}), cj, make_pose(offset, a_j));
                        expect_finite(g);
                        if (g.touching) {
                            EXPECT_GT(g.overlap, 0.0);
                            EXPECT_NEAR(norm(g.normal), 1.0, 1e-12);
                            EXPECT_NEAR(directional(ci, make_pose({0, 0, 0}, {0, 0, 1}), cj, make_pose(offset, a_j), g.normal),
                                        g.overlap, 1e-12);
                        }
                    }
                }
            }
        }
    }
}

// ------------------------------------------------------------------ contact point (section)

// Places j (axis a_j) along the unit direction `towards` from i so that the depth is `depth`
// (bisection on the distance; the depth grows as j moves in).
Pose place_at_depth(const Cylinder& ci, const Pose& pose_i, const Cylinder& cj, Vec3 a_j,
                    Vec3 towards, double depth) {
    double in = 0.0, out = bounding_radius(ci) + bounding_radius(cj);
    for (int k = 0; k < 100; ++k) {
        const double middle = 0.5 * (in + out);
        const auto g = collide(ci, pose_i, cj, make_pose(pose_i.position + middle * towards, a_j));
        if (g.touching && g.overlap > depth) {
            in = middle;
        } else {
            out = middle;
        }
    }
    return make_pose(pose_i.position + out * towards, a_j);
}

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
// Whether every sampled point of a feature of j lies in i: the brute-force meaning of "the whole
// feature presses", against which the reported label is checked (independent of its formula).
template <class PointAt>
bool all_inside(const Cylinder& ci, const Pose& pose_i, int samples, PointAt point_at) {
    for (int k = 0; k <= samples; ++k)
        if (!in_cylinder(ci, pose_i, point_at(static_cast<double>(k) / samples))) return false;
    return true;
}

// The reported label is overlap-relative (reported_scenario): a face, a band or two parallel bands
// where the whole shared feature lies within the overlap, else the exact edge class. Each case is
// posed on both sides of that line, by a factor of 2 to 3 in the tilt, and the label is checked
// against a brute-force test of whether the feature of j lies wholly inside i.
TEST(CylinderCylinderScenario, FlatFeaturesAreLabelledRelativeToTheOverlap) {
    const Pose pose_i = make_pose({0, 0, 0}, {0, 0, 1});
    // Face-face: equal disks, j tilted by theta about y; its lower face spans 2R.
    {
        const Cylinder disk{0.5, 0.2};
        const double depth = 1e-3;
        for (const double ratio : {0.5, 2.0}) {
            const double theta = std::asin(ratio * depth / (2.0 * disk.radius));
            const Vec3 a_j{std::sin(theta), 0, std::cos(theta)};
            const Pose pose_j = place_at_depth(disk, pose_i, disk, a_j, {0, 0, 1}, depth);
            const auto g = collide(disk, pose_i, disk, pose_j);
            ASSERT_TRUE(g.touching);
            // Points of j's lower face across the diameter along the tilt (x), nudged inwards.
            const Vec3 centre = pose_j.position - (0.5 * disk.length) * a_j;
            const Vec3 across = normalized(cross(a_j, Vec3{0, 1, 0}));
            const bool whole = all_inside(disk, pose_i, 200, [&](double t) {
                return centre + ((2.0 * t - 1.0) * 0.999 * disk.radius) * across;
            });
            EXPECT_EQ(whole, ratio < 1.0) << ratio;
            EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::face_face : Scenario::face_edge) << ratio;
        }
    }
    // Face-band: a rod lying on a plate, tilted by eps about y; its lowest generator spans L.
    {
        const Cylinder plate{2.0, 1.0}, rod{0.1, 1.0};
        const double depth = 2e-3;
        for (const double ratio : {0.5, 2.0}) {
            const double eps = std::asin(ratio * depth / rod.length);
            const Vec3 a_j{std::cos(eps), 0, std::sin(eps)};
            const Pose pose_j = place_at_depth(plate, pose_i, rod, a_j, {0, 0, 1}, depth);
            const auto g = collide(plate, pose_i, rod, pose_j);
            ASSERT_TRUE(g.touching);
            const Vec3 down = normalized(reject(Vec3{0, 0, -1}, a_j));
            const bool whole = all_inside(plate, pose_i, 200, [&](double t) {
                return pose_j.position + ((t - 0.5) * 0.999 * rod.length) * a_j + rod.radius * down;
            });
            EXPECT_EQ(whole, ratio < 1.0) << ratio;
            EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::face_band : Scenario::face_edge) << ratio;
        }
    }
    // Band-band: a rod beside a column, its generator facing the column checked point by point.
    const Cylinder column{0.5, 2.0}, rod{0.1, 1.0};
    const double depth = 2e-3;
    const double gap = column.radius + rod.radius - depth;
    const auto facing_generator_inside = [&](Vec3 a_j) {
        const Vec3 centre{gap, 0, 0};
        return all_inside(column, pose_i, 200, [&](double t) {
            return centre + ((t - 0.5) * 0.999 * rod.length) * a_j - rod.radius * Vec3{1, 0, 0};
        });
    };
    // Tilted out of the contact plane (about y, towards the column at one end).
    for (const double ratio : {0.5, 2.0}) {
        const double eps = std::asin(ratio * depth / rod.length);
        const Vec3 a_j{-std::sin(eps), 0, std::cos(eps)};
        const Pose pose_j = place_at_depth(column, pose_i, rod, a_j, {1, 0, 0}, depth);
        const auto g = collide(column, pose_i, rod, pose_j);
        ASSERT_TRUE(g.touching);
        const Vec3 centre = pose_j.position;
        const bool whole = all_inside(column, pose_i, 200, [&](double t) {
            return centre + ((t - 0.5) * 0.999 * rod.length) * a_j -
                   rod.radius * normalized(reject(Vec3{1, 0, 0}, a_j));
        });
        EXPECT_EQ(whole, ratio < 1.0) << ratio;
        EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::band_band_parallel : Scenario::band_edge)
            << ratio;
    }
    // Turned within the contact plane (about x) by gamma: parallel while the generator stays in
    // the overlap strip, skewed beyond. Strip width of circles 0.5 and 0.1 at depth 0.002:
    // 2 sqrt(r1^2 - x^2) with x from the two circle equations (written out here).
    const double x = (gap * gap + column.radius * column.radius - rod.radius * rod.radius) / (2.0 * gap);
    const double strip = 2.0 * std::sqrt(column.radius * column.radius - x * x);
    for (const double ratio : {0.3, 3.0}) {
        const double gamma = std::asin(ratio * strip / rod.length);
        const Vec3 a_j{0, std::sin(gamma), std::cos(gamma)};
        const auto g = collide(column, pose_i, rod, make_pose({gap, 0, 0}, a_j));
        ASSERT_TRUE(g.touching);
        EXPECT_NEAR(g.overlap, depth, 1e-12);
        EXPECT_EQ(facing_generator_inside(a_j), ratio < 1.0) << ratio;
        EXPECT_EQ(g.scenario, ratio < 1.0 ? Scenario::band_band_parallel : Scenario::band_band_skewed)
            << ratio;
    }
}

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
            const auto g = collide(ci, pose_i, cj,
                                   make_pose({0.2, 0, extent(cj, a_j, {0, 0, 1}) + 0.5 - 0.004}, a_j));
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
            return collide(plate, pose_i, rod, place_at_depth(plate, pose_i, rod, a, {0, 0, 1}, depth));
        };
        const auto a = on_face(plus), b = on_face(minus);
        ASSERT_TRUE(a.touching && b.touching);
        EXPECT_LE(norm(a.point - b.point),
                  2.0 * tilt_shift(eps, rod.length, 0.5 * (depth - eps * rod.length)) + 1e-9)
            << eps;
        const Vec3 up_plus{std::sin(eps), 0, std::cos(eps)}, up_minus{-std::sin(eps), 0, std::cos(eps)};
        const auto beside = [&](Vec3 a_j) {
            return collide(column, pose_i, rod,
                           make_pose({0.598, 0, 0.1}, a_j));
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
        const double smallest = std::fmin(std::fmin(p.ci.radius, p.ci.length),
                                          std::fmin(p.cj.radius, p.cj.length));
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

TEST(CylinderCylinderProperties, NearParallelStackIsContinuous) {
    // Disks R 1, L 0.2; j at (0.2, 0, 0.19) tilted by theta about y, a_j = (sin, 0, cos). Face of i:
    // L_i/2 + (L_j/2) cos + R_j sin - 0.19; face of j: L_j/2 + (L_i/2) cos + R_i sin - a_j.d
    // = 0.1 - 0.09 cos + 0.8 sin, the lower one for theta > 0 (the lateral offset tips it): depth
    // and normal a_j go smoothly to the parallel stack (0.01 along z) as theta -> 0.
    const Cylinder disk{1.0, 0.2};
    for (double tilt : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3}) {
        const Vec3 a_j{std::sin(tilt), 0, std::cos(tilt)};
        const auto g = collide(disk, make_pose({0, 0, 0}, {0, 0, 1}), disk, make_pose({0.2, 0, 0.19}, a_j));
        ASSERT_TRUE(g.touching) << tilt;
        const double face_i = 0.1 + 0.1 * std::cos(tilt) + std::sin(tilt) - 0.19;
        const double face_j = 0.1 - 0.09 * std::cos(tilt) + 0.8 * std::sin(tilt);
        EXPECT_NEAR(g.overlap, std::fmin(face_i, face_j), 1e-12) << tilt;
        expect_vec_near(g.normal, a_j, 1e-12, "normal");
    }
}


// The closed-form band-circle minimum (detail::solve_band_circle) against dense sampling of f on
// the same great circle and against the sampled search it replaced: never above either (it is
// the minimum), an f value at a normal on the circle, and not below the proven lower bound.
// (Dense sampling can stay well above it: next to the other body's face normal, with its axis
// nearly in the plane, f has a valley narrower than any fixed spacing.)
TEST(CylinderCylinderDetail, ClosedFormBandCircleMinimumMatchesDenseSampling) {
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto random_unit = [&] {
        return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
    };
    int solved = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Cylinder ci{0.2 + uniform(rng), 0.1 + 2.0 * uniform(rng)};
        const Cylinder cj{0.2 + uniform(rng), 0.1 + 2.0 * uniform(rng)};
        Vec3 a_i = random_unit(), a_j = random_unit();
        if (trial % 4 == 1) a_j = a_i;                                          // parallel
        if (trial % 4 == 2) a_j = normalized(cross(a_i, random_unit()));        // perpendicular
        const Vec3 offset = (0.5 + 2.5 * uniform(rng)) * random_unit();
        const double size = ci.radius + cj.radius + ci.length + cj.length;
        const detail::PairFrame pair{ci, cj, a_i, a_j, offset, 1e-14 * size};
        detail::BestDirection best;
        if (!detail::solve_band_circle(pair, a_i, a_j, cj, best)) continue;
        ++solved;
        Vec3 e1, e2;
        orthonormal_basis(a_i, e1, e2);
        double lowest = HUGE_VAL;
        constexpr int samples = 20000;
        for (int k = 0; k < samples; ++k) {
            const double psi = 2.0 * pi * k / samples;
            Vec3 n = std::cos(psi) * e1 + std::sin(psi) * e2;
            lowest = std::fmin(lowest, directional(ci, make_pose({0, 0, 0}, a_i), cj,
                                                   make_pose(offset, a_j), n));
        }
        EXPECT_LE(best.value, lowest + 1e-12 * size) << trial;
        EXPECT_NEAR(best.value, directional(ci, make_pose({0, 0, 0}, a_i), cj,
                                            make_pose(offset, a_j), best.normal),
                    1e-12 * size)
            << trial;
        EXPECT_GE(best.value,
                  detail::band_circle_lower_bound(pair, a_i, ci.radius, a_j, cj) - 1e-12 * size)
            << trial;
        EXPECT_NEAR(std::fabs(dot(best.normal, a_i)), 0.0, 1e-12) << trial;
        detail::BestDirection sampled;
        detail::search_band_circle(pair, a_i, ci.radius, a_j, cj, sampled);
        EXPECT_LE(best.value, sampled.value + 1e-12 * size) << trial;
    }
    EXPECT_GT(solved, 500);
}

// A rim-rim critical point needs each rim point on the inner side of the other rim's plane and
// within (to best^2 / R) the other's radius (detail::rim_crossing_possible). By hand: two parallel
// rims of equal radius, coaxial, a small height apart. Rim j's outward face normal is +z (j lies
// below z = 0); rim i just above that plane is on j's outer side and is ruled out, just below it
// it is not, though both are within best of circle j (the distance test alone kept both).
TEST(CylinderCylinderDetail, RimCrossingNeedsTheInnerSideOfTheOtherRim) {
    const double radius = 0.005, best = 1e-4;
    const Vec3 z{0, 0, 1}, centre_j{0, 0, 0};
    EXPECT_FALSE(detail::rim_crossing_possible({0, 0, 0.5 * best}, z, radius, centre_j, z, radius,
                                               +1.0, best));
    EXPECT_TRUE(detail::rim_crossing_possible({0, 0, -0.5 * best}, z, radius, centre_j, z, radius,
                                              +1.0, best));
    // The same rim j facing down (j above the plane) takes the opposite side.
    EXPECT_TRUE(detail::rim_crossing_possible({0, 0, 0.5 * best}, z, radius, centre_j, z, radius,
                                              -1.0, best));
    // A small rim of i in a vertical plane (axis y), its nearest point 0.5 best from circle j
    // but outside j's radius (further out than best^2 / R_j), and the whole rim with it: ruled
    // out; the mirror image inside j's radius is not.
    const double r_i = 0.001;
    const Vec3 y{0, 1, 0};
    EXPECT_FALSE(detail::rim_crossing_possible({radius + 0.5 * best + r_i, 0, -0.2 * best}, y, r_i,
                                               centre_j, z, radius, +1.0, best));
    EXPECT_TRUE(detail::rim_crossing_possible({radius - 0.5 * best - r_i, 0, -0.2 * best}, y, r_i,
                                              centre_j, z, radius, +1.0, best));
}

// detail::rim_crossing_possible only rules out: against dense sampling of circle i (20,000
// points), whenever a sampled point lies within best of circle j, strictly on the inner side of
// rim j's plane and within its radius, it must say possible. Random pairs of nearby rims, tilted
// and nearly parallel; it must also rule some out that the distance alone would keep.
TEST(CylinderCylinderDetail, RimCrossingNeverRulesOutASampledQualifyingPoint) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto random_unit = [&] { return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)}); };
    int qualifying = 0, close_but_ruled_out = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const double r_i = 0.002 + 0.006 * uniform(rng), r_j = 0.002 + 0.006 * uniform(rng);
        const Vec3 a_j = random_unit();
        Vec3 a_i = random_unit();
        if (trial % 3 == 0) a_i = normalized(a_j + 0.05 * uniform(rng) * random_unit());
        const double best = std::pow(10.0, -5.0 + 2.0 * uniform(rng));
        const Vec3 c_j{0, 0, 0};
        const Vec3 c_i = (std::fabs(r_i - r_j) + 2.0 * best) * uniform(rng) * random_unit() +
                         (0.5 * r_i * uniform(rng)) * random_unit();
        const double outward = trial % 2 == 0 ? 1.0 : -1.0;
        Vec3 u, v;
        orthonormal_basis(a_i, u, v);
        const double margin = 1e-9 * (r_i + r_j);
        bool sampled_qualifies = false, sampled_close = false;
        constexpr int samples = 20000;
        for (int k = 0; k < samples && !sampled_qualifies; ++k) {
            const double phi = 2.0 * pi * k / samples;
            const Vec3 p = c_i + r_i * (std::cos(phi) * u + std::sin(phi) * v) - c_j;
            const double height = dot(p, a_j);
            const double rho = norm(p - height * a_j);
            const double gap = std::hypot(height, rho - r_j);
            sampled_close = sampled_close || gap <= best;
            sampled_qualifies =
                gap <= best - margin && outward * height <= -margin && rho <= r_j - margin;
        }
        const bool possible =
            detail::rim_crossing_possible(c_i, a_i, r_i, c_j, a_j, r_j, outward, best);
        if (sampled_qualifies) {
            ++qualifying;
            EXPECT_TRUE(possible) << trial;
        }
        if (sampled_close && !possible) ++close_but_ruled_out;
    }
    EXPECT_GT(qualifying, 200);
    EXPECT_GT(close_but_ruled_out, 100);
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
        const Vec3 origin = centre + (0.4 * c.radius * uniform(rng)) * n +
                            (0.3 * c.radius * uniform(rng)) * e1;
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
     {0.0034931065173681702, 0.020488791860110076}, {{-0.032599226789864592, -0.0071727275214493336, 0.021087755249060623}, {-0.28204629579800194, 0.2600595064806403, 0.92301477761840678, 0.029371081248650909}},
     {0.0040121075971371401, 0.015530837144940867}, {{-0.047947964614319771, -0.010950399753895623, 0.015905235349530557}, {0.1161083411220723, 0.76373171584827593, 0.10890985866564225, -0.62559680467115442}},
     1.7350530734372427e-12, {-0.91421782543370278, -0.40346682969209835, 0.037686668697021745}},
    {"edge_on_edge 139",
     {0.010554177426062569, 0.0022443533186680318}, {{0.0073855821076619591, 0.023093739685911132, -0.018873614300612004}, {0.85563516612502943, -0.26209674250449916, -0.43527780795577109, -0.098625503597914874}},
     {0.0034906060936397724, 0.020518155820965341}, {{0.0066678399704697489, 0.02868402855255921, -0.0021482031205560747}, {0.84857332674842756, -0.3039769109464856, -0.43158913283625772, 0.035385974060154826}},
     2.2427877214292735e-05, {-0.43459739284222854, 0.48293310878860474, 0.76019781542077025}},
    {"edge_on_edge 2104",
     {0.003530133272734777, 0.020061241476224588}, {{-0.026191577906980186, 0.040092189190514632, 0.029702898401430755}, {-0.28980142226562428, 0.3778260065302575, -0.84530978959687364, -0.24230972752637986}},
     {0.0083985012176451216, 0.0035443485986124605}, {{-0.016143445053119671, 0.054344963851484615, 0.0219161781748765}, {-0.25117331259488979, -0.094123839169059462, -0.036033281109732959, -0.96268077398099816}},
     7.6571106647362053e-05, {0.4977123894977265, 0.72762479780042477, -0.47206411743147181}},
    {"edge_on_edge 219",
     {0.0093656659620463649, 0.0028501169471271482}, {{0.0033724058167831929, -0.0018084990211791397, 0.027612248195994893}, {-0.54621892472213585, 0.66982374642026365, -0.24240497740475281, -0.44070496019028155}},
     {0.003392636279006754, 0.021720279269110663}, {{0.0039829148973697555, 0.011130774384045052, 0.034201833206676906}, {0.2868918576218531, -0.56748055281359644, -0.65586746880319058, -0.40681291470939474}},
     -3.375989326009389e-05, {-0.2081928219470062, 0.81717623911240844, 0.53747441159541909}},
    {"edge_on_edge 1862",
     {0.0072916649105730638, 0.0047020430811658756}, {{0.048953087878782393, 0.0079156104889602473, 0.024107333310573874}, {-0.42932678993769524, 0.88637512809233299, -0.043922483918366409, 0.1675961071968422}},
     {0.0038864836662369099, 0.016551079129354242}, {{0.05402936036645023, 0.011172877194628839, 0.011664876475269965}, {0.82304910562226907, 0.53152884689309166, 0.13259272691238158, -0.14995473792055367}},
     3.3986355396642409e-13, {0.49997672944280408, -0.11137065401808724, -0.85884797690817238}},
    {"stacked_disks 7660",
     {0.0099713385233810622, 0.0025143925856224349}, {{0.039434654674821309, -0.035065427384155946, -0.036359028646740468}, {0.18754378093612678, -0.68928880730345199, -0.59618242011747657, 0.36643524980715919}},
     {0.0078939237733510331, 0.0040119374370712153}, {{0.0338332038106487, -0.020979606101104675, -0.02896067248414054}, {0.18996709149074473, -0.69070609835588737, -0.59539844918046214, 0.36378328240593333}},
     1.7714068059615506e-12, {0.72638089474709877, 0.18064365861913859, 0.66312793965199235}},
    {"stacked_disks 11155",
     {0.010736699862329504, 0.0021686945245224351}, {{0.047669212999599947, 0.025391655427467665, -0.0026681061389222018}, {0.50420896105335955, -0.76424858907176496, 0.23539463216052234, -0.32601654075417824}},
     {0.0067592961472272596, 0.0054718862314043397}, {{0.049399788711829977, 0.012330040221127138, -0.013307590494804058}, {0.50420927889330802, -0.7642488501167265, 0.23539410165585931, -0.32601582028911236}},
     -2.6527755903407724e-10, {-0.73569022963252895, -0.61719913944570393, 0.278971518780537}},
    {"perpendicular 7075",
     {0.0079625478113960896, 0.0039430828514402591}, {{-0.049227540839526754, -0.036552824751737746, 0.0020528274721493388}, {0.14070234353282932, 0.26635073469049297, 0.39267389769618039, 0.86894611266884314}},
     {0.0063307487943411169, 0.0062377770295869994}, {{-0.047392996502210183, -0.037097004058613901, 0.01582780525029541}, {-0.1100563843345566, 0.24762017727032726, -0.9040867642714796, -0.33045266339514073}},
     -3.2938947656444353e-05, {0.43976705683363021, 0.4002684309731328, 0.80398390462135072}},
    {"perpendicular 1694",
     {0.01075444333294028, 0.0021615442848185733}, {{0.0078295792317096165, -0.0013984847495878494, -0.030842175157409345}, {0.01170495578602314, 0.024543885341646025, 0.97734424306098866, 0.20990193485989228}},
     {0.0051150434551401874, 0.0095552345798287884}, {{0.0051901574840382157, -0.01283583015077224, -0.042739287566801072}, {0.38651240661771452, 0.56961858852017822, -0.61722637366504329, 0.38101762005865675}},
     5.5347848697234747e-05, {-0.11770182693568598, -0.58256308420237934, -0.80421796352768282}},
    {"generic 965",
     {0.0073829888627531901, 0.0045864385813997113}, {{-0.0025985985810120927, -0.021969311659765341, 0.01328750655750933}, {0.61975122702773255, -0.070707223903604052, -0.73277742458930906, 0.27193041591135986}},
     {0.0033422548030912192, 0.022380041963703242}, {{0.0075938792130831063, -0.035227746721269423, 0.023106672527882351}, {-0.81870850221710034, -0.3322030891999132, -0.31616318863698889, 0.34554064026443898}},
     -4.2831594881942436e-08, {0.39171560118214249, -0.73942156165865891, 0.54755332338027396}},
    {"generic 5298",
     {0.0031146516919194137, 0.025770392583672908}, {{0.033099173240780717, -0.020648065641707659, 0.012916616497828191}, {-0.41798084383567968, -0.24445319268593727, -0.34790141355771237, 0.80280711084083634}},
     {0.0051347169613966386, 0.0094821536916477774}, {{0.02540560369125654, -0.013681818324688552, 0.0024796076210404569}, {-0.53608966112150835, 0.28662361388352353, -0.65717440685773298, 0.44561931979455521}},
     8.1813541382390331e-07, {-0.99393800004926003, 0.09175284110729276, -0.060569532000975541}},
    {"nearly_parallel 5878",
     {0.0066900751341730088, 0.0055857052934807335}, {{0.04969869206018418, 0.041792897803326831, 0.011527625435174419}, {-0.20158801855350955, -0.87454506182556535, 0.43523709855710269, 0.071427401267183138}},
     {0.0033035268397768, 0.022907849933018351}, {{0.060311217290972267, 0.050443061000474763, 0.020934916528211125}, {-0.20161216253748343, -0.87454814397737535, 0.43522676500687463, 0.071384471731168228}},
     7.4098019386958924e-13, {0.30044787306773252, 0.29048112891939631, 0.90848873923169171}},
    // Same generator, another seed: nearly equal rim radii, a very shallow valley of f (budget).
    {"edge_on_edge 8626 (seed 12345)",
     {0.0036117989326503444, 0.01916429635063114}, {{0.049551386657309723, -0.049513476399888207, -0.038944474519724014}, {-0.31723717905582038, -0.65709483935436086, -0.62370884461825771, -0.28031093711007815}},
     {0.0035853223279245692, 0.019448387417899667}, {{0.063549758358325173, -0.040721233185013105, -0.050837990962685049}, {0.087879879907651226, -0.89796115621635619, -0.10065667492103525, -0.41929836921676955}},
     1.103409092984009e-06, {0.6585099993338871, 0.50017561944467925, -0.56230679392162397}}
};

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
            const double angle = std::atan2(norm(cross(g.normal, row.normal)), dot(g.normal, row.normal));
            EXPECT_LT(angle, pi / 180.0) << row.name;
        }
    }
}

}  // namespace
}  // namespace cylpack
