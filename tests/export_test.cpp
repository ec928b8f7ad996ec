// The bed's shells for CFD (src/mesh): clip, watertightness, orientation, volumes against exact
// and Monte Carlo references, shrink, and the STL and OBJ files read back by this file's own
// readers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/config.hpp"
#include "mesh/bed_export.hpp"
#include "mesh/bed_mesh.hpp"
#include "mesh/convex_polyhedron.hpp"
#include "mesh/mesh_files.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cylpack;
using mesh::BedMesh;
using mesh::TriangleShell;

constexpr double pi = std::numbers::pi;
constexpr double radius = 0.005;  // m
constexpr double length = 0.01;   // m, L/D = 1
constexpr double width = 0.04;    // m, the box in x and y
const PeriodicBox box{{0.0, 0.0, 0.0}, {width, width, 1.0}, true, true};

Pose posed(Vec3 centre, Vec3 axis_direction) {
    return {centre, quat_from_z_to(normalized(axis_direction))};
}

// Area of the part of a circle of radius r beyond a chord at distance d from its centre.
double circular_segment(double r, double d) {
    return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
}

// Area of the regular K-gon inscribed in a circle of radius r.
double polygon_area(double r, int k) {
    return 0.5 * k * r * r * std::sin(2.0 * pi / k);
}

// Watertight and consistently oriented: every undirected edge used by exactly two triangles, once
// in each direction (the definition itself, counted over the triangles' index pairs). Vertices are
// keyed by Key; an empty string means it holds.
template <typename Key>
std::string edge_problems(const std::vector<std::array<Key, 3>>& triangles) {
    std::map<std::pair<Key, Key>, int> directed;
    for (const auto& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            if (t[k] == t[(k + 1) % 3]) return "a triangle with a repeated vertex";
            ++directed[{t[k], t[(k + 1) % 3]}];
        }
    }
    for (const auto& [edge, count] : directed) {
        if (count != 1) return "a directed edge used " + std::to_string(count) + " times";
        if (!directed.contains({edge.second, edge.first})) return "an edge used by one triangle";
    }
    return "";
}

std::string shell_problems(const TriangleShell& shell) {
    return edge_problems(shell.triangles);
}

// Signed volume by the divergence theorem, written out here rather than taken from the library.
double volume_of(const std::vector<Vec3>& v, const std::vector<std::array<std::uint32_t, 3>>& t) {
    double six = 0.0;
    for (const auto& tri : t) six += dot(v[tri[0]], cross(v[tri[1]], v[tri[2]]));
    return six / 6.0;
}
double volume_of(const TriangleShell& s) {
    return volume_of(s.vertices, s.triangles);
}

// Checks every shell of a mesh: closed, outward (positive volume), inside the box's periodic faces
// and above the floor (to rounding of a cap's centre vertex).
void expect_closed_outward_inside(const BedMesh& bed, const PeriodicBox& b) {
    for (const auto& piece : bed.shells) {
        SCOPED_TRACE("particle " + std::to_string(piece.particle_id) + " image " +
                     std::to_string(piece.image_x) + "," + std::to_string(piece.image_y));
        EXPECT_EQ(shell_problems(piece.shell), "");
        EXPECT_GT(volume_of(piece.shell), 0.0);
        const double slack = 1e-12 * b.high.x;
        for (const Vec3& v : piece.shell.vertices) {
            EXPECT_GE(v.x, b.low.x - slack);
            EXPECT_LE(v.x, b.high.x + slack);
            EXPECT_GE(v.y, b.low.y - slack);
            EXPECT_LE(v.y, b.high.y + slack);
            EXPECT_GE(v.z, b.low.z - slack);
        }
    }
}

BedMesh mesh_of(const std::vector<Pose>& poses, const std::vector<Cylinder>& shapes,
                double shrink = 1.0, int segments = 0, const PeriodicBox& b = box) {
    return mesh::bed_mesh(poses, shapes, b, {shrink, segments});
}
BedMesh mesh_of(const std::vector<Pose>& poses, double shrink = 1.0, int segments = 0) {
    return mesh_of(poses, std::vector<Cylinder>(poses.size(), {radius, length}), shrink, segments);
}

std::map<std::pair<int, int>, double> volume_by_image(const BedMesh& bed) {
    std::map<std::pair<int, int>, double> v;
    for (const auto& s : bed.shells) v[{s.image_x, s.image_y}] += volume_of(s.shell);
    return v;
}

// ---- the default resolution ----

// Truth: the inscribed polygon's area formula, evaluated here for K = 25 and 26.
TEST(BedMesh, DefaultResolutionIsTheFewestSegmentsWithinOnePercent) {
    EXPECT_EQ(mesh::default_segments(), 26);
    const auto deficit = [](int k) { return 1.0 - polygon_area(1.0, k) / pi; };
    EXPECT_LE(deficit(26), 0.01);
    EXPECT_GT(deficit(25), 0.01);
    EXPECT_NEAR(mesh::prism_volume_fraction(26), 1.0 - deficit(26), 1e-15);
}

// Truth: a whole prism's volume is the polygon's area times L; its vertices lie on the cylinder's
// rims (distance R from the axis, +-L/2 along it), whatever the orientation.
TEST(BedMesh, WholeCylinderIsAClosedInscribedPrism) {
    const Pose pose = posed({0.02, 0.02, 0.03}, {1.0, -2.0, 0.7});
    for (const int k : {3, 4, 5, 26, 64}) {
        SCOPED_TRACE(k);
        const BedMesh bed = mesh_of({pose}, 1.0, k);
        ASSERT_EQ(bed.shells.size(), 1u);
        const TriangleShell& s = bed.shells[0].shell;
        EXPECT_EQ(shell_problems(s), "");
        EXPECT_NEAR(volume_of(s), polygon_area(radius, k) * length,
                    1e-12 * radius * radius * length);
        EXPECT_FALSE(bed.shells[0].clipped);
        const Vec3 a = axis(pose);
        for (const Vec3& v : s.vertices) {
            const Vec3 d = v - pose.position;
            const double along = dot(d, a), across = norm(reject(d, a));
            const bool centre_vertex = std::fabs(across) < 1e-12;  // an end fan's centre
            if (!centre_vertex) {
                EXPECT_NEAR(across, radius, 1e-15);
            }
            EXPECT_NEAR(std::fabs(along), 0.5 * length, 1e-15);
        }
    }
    const BedMesh bed = mesh_of({pose});
    // Default K = 26: two end fans of 26 around a centre, 26 band rectangles of 2.
    EXPECT_EQ(bed.shells[0].shell.triangles.size(), 4u * 26u);
    EXPECT_LT(std::fabs(volume_of(bed.shells[0].shell) / (pi * radius * radius * length) - 1.0),
              0.01);
}

// ---- clips with analytic volumes ----

// A vertical cylinder cut by x = 0 parallel to its axis, its axis d = 0.3 R inside. Truth: the
// circular-segment area R^2 acos(d/R) - d sqrt(R^2 - d^2) times L for the piece beyond the plane
// (the image at x ~ W), the rest inside; at K = 1024 the polygon is short of the circle by 6e-6.
TEST(BedMesh, CutParallelToTheAxisGivesCircularSegments) {
    const double d = 0.3 * radius;
    const BedMesh bed = mesh_of({posed({d, 0.02, 0.02}, {0, 0, 1})}, 1.0, 1024);
    ASSERT_EQ(bed.shells.size(), 2u);
    expect_closed_outward_inside(bed, box);
    const auto v = volume_by_image(bed);
    const double segment = circular_segment(radius, d) * length;
    const double whole = pi * radius * radius * length;
    EXPECT_NEAR(v.at({0, 0}), whole - segment, 1e-4 * (whole - segment));
    EXPECT_NEAR(v.at({1, 0}), segment, 1e-4 * segment);

    // And at the default K the two pieces still add up to the prism (they partition it).
    const BedMesh coarse = mesh_of({posed({d, 0.02, 0.02}, {0, 0, 1})});
    EXPECT_NEAR(coarse.volume(), polygon_area(radius, 26) * length, 1e-12 * whole);
}

// A cylinder with its axis along x, cut by x = W perpendicular to its axis. Truth: each piece is
// the polygon's area times the length of the axis on its side of the plane, exactly.
TEST(BedMesh, CutPerpendicularToTheAxisGivesShorterPrisms) {
    const double inside = 0.65 * length;  // of the axis inside the box, the rest beyond x = W
    const BedMesh bed = mesh_of({posed({width - inside + 0.5 * length, 0.015, 0.04}, {1, 0, 0})});
    ASSERT_EQ(bed.shells.size(), 2u);
    expect_closed_outward_inside(bed, box);
    const auto v = volume_by_image(bed);
    const double area = polygon_area(radius, 26);
    EXPECT_NEAR(v.at({0, 0}), area * inside, 1e-12 * area * length);
    EXPECT_NEAR(v.at({-1, 0}), area * (length - inside), 1e-12 * area * length);
    for (const auto& s : bed.shells) {
        EXPECT_TRUE(s.clipped);
        double low = 1e9, high = -1e9;
        for (const Vec3& p : s.shell.vertices) {
            low = std::min(low, p.x);
            high = std::max(high, p.x);
        }
        if (s.image_x == 0) {
            EXPECT_EQ(high, width);  // the cap lies on the plane exactly
        }
        if (s.image_x == -1) {
            EXPECT_EQ(low, 0.0);
        }
    }
}

// A cylinder lying along y cut by x = W parallel to its axis: segment prisms, as for the vertical
// one but with the cut along the band rather than across the end faces.
TEST(BedMesh, CutAlongALyingCylinderGivesSegmentPrisms) {
    const double d = 0.5 * radius;
    const BedMesh bed = mesh_of({posed({width - d, 0.025, 0.1}, {0, 1, 0})}, 1.0, 1024);
    ASSERT_EQ(bed.shells.size(), 2u);
    expect_closed_outward_inside(bed, box);
    const auto v = volume_by_image(bed);
    const double segment = circular_segment(radius, d) * length;
    const double whole = pi * radius * radius * length;
    EXPECT_NEAR(v.at({-1, 0}), segment, 1e-4 * segment);
    EXPECT_NEAR(v.at({0, 0}), whole - segment, 1e-4 * whole);
}

// A vertical cylinder whose bottom dips below the floor by delta. Truth: polygon area times
// (L - delta); its lowest vertices at z = 0 exactly.
TEST(BedMesh, FloorClipRemovesWhatDipsBelowZero) {
    const double delta = 0.2 * length;
    const BedMesh bed = mesh_of({posed({0.02, 0.02, 0.5 * length - delta}, {0, 0, 1})});
    ASSERT_EQ(bed.shells.size(), 1u);
    expect_closed_outward_inside(bed, box);
    EXPECT_TRUE(bed.shells[0].clipped);
    EXPECT_NEAR(bed.volume(), polygon_area(radius, 26) * (length - delta), 1e-12 * length);
    double lowest = 1.0;
    for (const Vec3& p : bed.shells[0].shell.vertices) lowest = std::min(lowest, p.z);
    EXPECT_EQ(lowest, 0.0);
}

// A tilted cylinder across the corner x = y = 0, so that four periodic images enter the box.
// Truth: a Monte Carlo estimate of the exact cylinder's volume in each image, from 400,000 points
// uniform in the cylinder (body frame: r = R sqrt(u), uniform angle and height), each point's
// image being the box cell it falls in. Tolerance: 5 standard errors of the estimate,
// 5 V sqrt(p (1 - p) / N), plus the K = 512 prism's whole shortfall, (1 - sin(x)/x) V.
TEST(BedMesh, CornerCutMatchesMonteCarloOfTheExactCylinder) {
    const Pose pose = posed({0.2 * radius, 0.1 * radius, 0.06}, {1.0, 2.0, 1.5});
    const int k = 512;
    const BedMesh bed = mesh_of({pose}, 1.0, k);
    ASSERT_EQ(bed.shells.size(), 4u);
    expect_closed_outward_inside(bed, box);
    const auto v = volume_by_image(bed);

    std::mt19937_64 rng(20261224);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    constexpr int samples = 400000;
    std::map<std::pair<int, int>, int> hits;
    for (int n = 0; n < samples; ++n) {
        const double r = radius * std::sqrt(u(rng)), angle = 2.0 * pi * u(rng);
        const double z = length * (u(rng) - 0.5);
        const Vec3 p = body_to_world(pose, {r * std::cos(angle), r * std::sin(angle), z});
        // The point lies in cell (cx, cy); the image that brings it into the box is (-cx, -cy).
        ++hits[{-static_cast<int>(std::floor(p.x / width)),
                -static_cast<int>(std::floor(p.y / width))}];
    }
    const double whole = pi * radius * radius * length;
    ASSERT_EQ(hits.size(), 4u);
    for (const auto& [image, count] : hits) {
        SCOPED_TRACE(std::to_string(image.first) + "," + std::to_string(image.second));
        const double p = static_cast<double>(count) / samples;
        const double tolerance = 5.0 * whole * std::sqrt(p * (1.0 - p) / samples) +
                                 (1.0 - mesh::prism_volume_fraction(k)) * whole;
        ASSERT_TRUE(v.contains(image));
        EXPECT_NEAR(v.at(image), p * whole, tolerance);
    }
    EXPECT_NEAR(bed.volume(), polygon_area(radius, k) * length, 1e-12 * whole);
}

// Planes through vertices, along edges and on a whole end face: the clip's edge cases. Truth: a
// particle that only touches a face is one whole prism; one cut through its vertices is still
// partitioned into closed pieces.
TEST(BedMesh, PlanesThroughVerticesEdgesAndFaces) {
    const double area = polygon_area(radius, 26);
    // An end face lying on x = 0 (axis along x): one whole prism.
    BedMesh bed = mesh_of({posed({0.5 * length, 0.02, 0.05}, {1, 0, 0})});
    ASSERT_EQ(bed.shells.size(), 1u);
    EXPECT_NEAR(bed.volume(), area * length, 1e-12 * area * length);
    // A vertical prism whose band edge at angle pi (vertex 13 of 26 on each rim) lies on x = 0:
    // touching, one whole prism.
    bed = mesh_of({posed({radius, 0.02, 0.05}, {0, 0, 1})});
    ASSERT_EQ(bed.shells.size(), 1u);
    EXPECT_EQ(shell_problems(bed.shells[0].shell), "");
    EXPECT_NEAR(bed.volume(), area * length, 1e-12 * area * length);
    // K = 4 (vertices at angles 0, pi/2, pi, 3 pi/2) centred on x = 0: the plane runs along the two
    // band edges at pi/2 and 3 pi/2, and cuts the square prism into halves.
    bed = mesh_of({posed({0.0, 0.02, 0.05}, {0, 0, 1})}, 1.0, 4);
    ASSERT_EQ(bed.shells.size(), 2u);
    expect_closed_outward_inside(bed, box);
    for (const auto& s : bed.shells)
        EXPECT_NEAR(volume_of(s.shell), 0.5 * polygon_area(radius, 4) * length, 1e-12 * length);
    // Through the vertices at 0 and pi of the default K = 26 (K even), likewise in halves.
    bed = mesh_of({posed({0.02, 0.0, 0.05}, {0, 0, 1})});
    ASSERT_EQ(bed.shells.size(), 2u);
    expect_closed_outward_inside(bed, box);
    for (const auto& s : bed.shells)
        EXPECT_NEAR(volume_of(s.shell), 0.5 * area * length, 1e-12 * area * length);
}

// ---- the whole bed ----

// A hand-made bed of seven cylinders: one inside, the others across x = 0, x = W, the corner,
// y = W with the floor, a centre given outside the box (x = W + R/2, wrapped to R/2), and a lying
// one cut along its band. Truth: the count of pieces by hand (1 + 2 + 2 + 4 + 2 + 2 + 2 = 15) and
// the exact volume, the sum of pi (F R)^2 times each cylinder's length above the floor.
std::vector<Pose> hand_bed() {
    return {
        posed({0.02, 0.02, 0.03}, {1, 1, 1}),                          // inside
        posed({0.3 * radius, 0.02, 0.02}, {0, 0, 1}),                  // x = 0
        posed({width - 0.15 * length, 0.015, 0.04}, {1, 0, 0}),        // x = W
        posed({0.2 * radius, 0.1 * radius, 0.06}, {1, 2, 1.5}),        // the corner
        posed({0.02, width - 0.2 * radius, 0.4 * length}, {0, 0, 1}),  // y = W, the floor
        posed({width + 0.5 * radius, 0.03, 0.08}, {0, 0, 1}),          // outside, wraps
        posed({width - 0.5 * radius, 0.025, 0.1}, {0, 1, 0}),          // along its band
    };
}

// pi r^2 l with l the length above the floor: only the fifth cylinder (vertical, centre 0.4 L)
// reaches below it.
double hand_bed_exact_volume(double shrink) {
    const double r = shrink * radius, l = shrink * length;
    const double fifth = std::min(l, 0.4 * length + 0.5 * l);
    return pi * r * r * (6.0 * l + fifth);
}

TEST(BedMesh, HandBedShellsVolumeAndCount) {
    const BedMesh bed = mesh_of(hand_bed());
    EXPECT_EQ(bed.shells.size(), 15u);
    expect_closed_outward_inside(bed, box);
    std::map<std::int64_t, int> pieces;
    for (const auto& s : bed.shells) ++pieces[s.particle_id];
    EXPECT_EQ(pieces, (std::map<std::int64_t, int>{
                          {0, 1}, {1, 2}, {2, 2}, {3, 4}, {4, 2}, {5, 2}, {6, 2}}));
    const double exact = hand_bed_exact_volume(1.0);
    const double error = bed.volume() / exact - 1.0;
    std::printf("hand bed, K = %d: mesh volume %.6e m^3, exact %.6e m^3, error %+.4f %%\n",
                bed.segments, bed.volume(), exact, 100.0 * error);
    EXPECT_LT(std::fabs(error), 0.01);
    // The pieces partition each prism (the floor's cut aside): the shortfall is the polygon's.
    EXPECT_NEAR(bed.volume(), mesh::prism_volume_fraction(26) * exact, 1e-12 * exact);
}

// Truth: scaling a solid by F about a point scales its volume by F^3, exactly; and the exact
// volume of the shrunk cylinders as above.
TEST(BedMesh, ShrinkScalesTheVolumeByTheCube) {
    for (const double f : {0.99, 0.9, 0.5}) {
        SCOPED_TRACE(f);
        const BedMesh bed = mesh_of(hand_bed(), f);
        expect_closed_outward_inside(bed, box);
        const double exact = hand_bed_exact_volume(f);
        const double error = bed.volume() / exact - 1.0;
        std::printf(
            "hand bed, K = %d, shrink %.2f: mesh volume %.6e m^3, exact %.6e m^3, error "
            "%+.4f %%\n",
            bed.segments, f, bed.volume(), exact, 100.0 * error);
        EXPECT_LT(std::fabs(error), 0.01);
        EXPECT_NEAR(bed.volume(), mesh::prism_volume_fraction(26) * exact, 1e-12 * exact);
    }
}

// Two stacked cylinders whose faces overlap by 10 um, and two side by side whose bands overlap by
// 10 um. Truth: the geometry by hand: at F = 1 the shells' extents overlap along the line of
// centres; at F = 0.99 each shrinks by 0.005 L (or R) at the contact, 50 um, and a gap opens.
TEST(BedMesh, ShrinkSeparatesTouchingShells) {
    const double overlap = 1e-5;
    const std::vector<Pose> stacked{posed({0.02, 0.02, 0.5 * length}, {0, 0, 1}),
                                    posed({0.02, 0.02, 1.5 * length - overlap}, {0, 0, 1})};
    const std::vector<Pose> side{posed({0.01, 0.03, 0.05}, {0, 0, 1}),
                                 posed({0.01 + 2.0 * radius - overlap, 0.03, 0.05}, {0, 0, 1})};
    const auto gap = [](const BedMesh& bed, int coordinate) {
        const auto extreme = [&](const TriangleShell& s, bool highest) {
            double e = highest ? -1e9 : 1e9;
            for (const Vec3& v : s.vertices) {
                const double c = coordinate == 0 ? v.x : v.z;
                e = highest ? std::max(e, c) : std::min(e, c);
            }
            return e;
        };
        return extreme(bed.shells[1].shell, false) - extreme(bed.shells[0].shell, true);
    };
    EXPECT_LT(gap(mesh_of(stacked), 2), 0.0);
    EXPECT_NEAR(gap(mesh_of(stacked, 0.99), 2), 0.01 * length - overlap, 1e-12);
    EXPECT_LT(gap(mesh_of(side), 0), 0.0);
    // The inscribed polygon's vertices at angles 0 and pi lie on the line of centres.
    EXPECT_NEAR(gap(mesh_of(side, 0.99), 0), 0.02 * radius - overlap, 1e-12);
}

// Random beds (random centres, many near the faces, random axes, L/D 0.2 to 4): every shell closed
// and outward, and the pieces of each particle add up to its whole prism. Truth: a convex solid cut
// by planes is partitioned among its pieces, and a prism's volume is its base times its length;
// to the clip's tolerance, which moves a vertex within 1e-6 of the shell's largest coordinate
// (here < 0.1 m) onto a plane, and so each of two planes the volume by at most 1e-7 m times the
// surface area.
TEST(BedMesh, RandomBedsPartitionEveryPrism) {
    std::mt19937_64 rng(27);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<Pose> poses;
        std::vector<Cylinder> shapes;
        for (int p = 0; p < 200; ++p) {
            const double aspect = 0.2 * std::pow(20.0, u(rng));
            const Cylinder c = equal_volume_cylinder(0.01, aspect);
            // Half the centres within a radius of a face, at a random side.
            Vec3 centre{width * u(rng), width * u(rng), bounding_radius(c) + 0.05 * u(rng)};
            if (p % 2 == 0) centre.x = (u(rng) - 0.5) * 2.0 * c.radius;
            if (p % 4 == 0) centre.y = width + (u(rng) - 0.5) * 2.0 * c.radius;
            const Vec3 direction{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
            poses.push_back(posed(centre, p % 8 == 0 ? Vec3{0, 0, 1} : direction));
            shapes.push_back(c);
        }
        for (const int k : {7, 26}) {
            const BedMesh bed = mesh_of(poses, shapes, 1.0, k);
            expect_closed_outward_inside(bed, box);
            std::vector<double> per_particle(poses.size(), 0.0);
            for (const auto& s : bed.shells)
                per_particle[static_cast<std::size_t>(s.particle_id)] += volume_of(s.shell);
            for (std::size_t p = 0; p < poses.size(); ++p) {
                const double prism = polygon_area(shapes[p].radius, k) * shapes[p].length;
                EXPECT_NEAR(per_particle[p], prism, 2.0 * 1e-7 * surface_area(shapes[p]))
                    << "particle " << p;
                worst = std::max(worst, std::fabs(per_particle[p] / prism - 1.0));
            }
        }
    }
    std::printf("random beds: pieces against the whole prism, worst relative difference %.2e\n",
                worst);
}

// Truth: the convex clip against a hand count: a unit cube cut by the plane x + y + z <= 1.5 (a
// hexagonal cap) keeps half the volume by symmetry; cut at <= 0.5 it keeps the corner tetrahedron,
// 1/48; a plane missing it keeps all of it or nothing.
TEST(ConvexClip, UnitCubeCuts) {
    mesh::ConvexPolyhedron cube;
    for (int k = 0; k < 8; ++k)
        cube.vertices.push_back({double(k & 1), double((k >> 1) & 1), double(k >> 2)});
    cube.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    ASSERT_NEAR(mesh::signed_volume(mesh::triangulate(cube)), 1.0, 1e-15);
    const Vec3 n = normalized(Vec3{1, 1, 1});
    const auto cut = [&](double offset) {
        return mesh::triangulate(mesh::clip(cube, {n, offset / std::sqrt(3.0)}, 1e-12));
    };
    TriangleShell half = cut(1.5);
    EXPECT_EQ(shell_problems(half), "");
    EXPECT_NEAR(volume_of(half), 0.5, 1e-14);
    TriangleShell corner = cut(0.5);
    EXPECT_EQ(shell_problems(corner), "");
    EXPECT_NEAR(volume_of(corner), 1.0 / 48.0, 1e-14);
    EXPECT_NEAR(volume_of(cut(3.5)), 1.0, 1e-14);
    EXPECT_TRUE(mesh::clip(cube, {n, -1.0}, 1e-12).empty());
    // Through the corner vertex 0 only: nothing strictly inside.
    EXPECT_TRUE(mesh::clip(cube, {n, 0.0}, 1e-12).empty());
    // Through three vertices (1, 2, 4): the corner tetrahedron of volume 1/6, no new vertex.
    const mesh::ConvexPolyhedron tetra = mesh::clip(cube, {n, 1.0 / std::sqrt(3.0)}, 1e-12);
    EXPECT_EQ(tetra.vertices.size(), 4u);
    EXPECT_NEAR(volume_of(mesh::triangulate(tetra)), 1.0 / 6.0, 1e-14);
    EXPECT_EQ(shell_problems(mesh::triangulate(tetra)), "");
    // The face x = 1 lying on the plane of x <= 1: unchanged.
    const mesh::ConvexPolyhedron same = mesh::clip(cube, {{1, 0, 0}, 1.0}, 1e-12);
    EXPECT_EQ(same.faces.size(), 6u);
    EXPECT_NEAR(volume_of(mesh::triangulate(same)), 1.0, 1e-15);
}

// ---- the files, read back ----

// A binary STL reader of this test's own: header, little-endian count, 50-byte records.
struct StlTriangle {
    std::array<float, 3> normal;
    std::array<std::array<float, 3>, 3> vertex;
};
struct StlFile {
    std::string header;
    std::vector<StlTriangle> triangles;
};

float float_at(const std::string& bytes, std::size_t at) {
    std::uint32_t bits = 0;
    for (int b = 0; b < 4; ++b)
        bits |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + b])) << (8 * b);
    return std::bit_cast<float>(bits);
}

StlFile read_binary_stl(const fs::path& path) {
    const std::string bytes = cylpack::testing::read_text(path);
    StlFile stl;
    EXPECT_GE(bytes.size(), 84u);
    if (bytes.size() < 84) return stl;
    stl.header = bytes.substr(0, 80);
    std::uint32_t count = 0;
    for (int b = 0; b < 4; ++b)
        count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + b])) << (8 * b);
    EXPECT_EQ(bytes.size(), 84u + 50u * count) << "the file's size for its triangle count";
    if (bytes.size() != 84u + 50u * count) return stl;
    for (std::uint32_t t = 0; t < count; ++t) {
        const std::size_t at = 84 + 50 * std::size_t{t};
        StlTriangle tri;
        for (int c = 0; c < 3; ++c) tri.normal[c] = float_at(bytes, at + 4 * c);
        for (int v = 0; v < 3; ++v)
            for (int c = 0; c < 3; ++c)
                tri.vertex[v][c] = float_at(bytes, at + 12 + 12 * v + 4 * c);
        EXPECT_EQ(bytes[at + 48], '\0');
        EXPECT_EQ(bytes[at + 49], '\0');
        stl.triangles.push_back(tri);
    }
    return stl;
}

using FloatKey = std::array<float, 3>;

// Shells found in the file alone: triangles joined through shared edges (vertices compared bit
// for bit), each component checked for watertightness and volume.
struct StlShells {
    std::size_t count = 0;
    std::string problems;
    std::vector<double> volumes;
};

StlShells shells_of(const StlFile& stl) {
    const std::size_t n = stl.triangles.size();
    std::vector<std::size_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    const auto find = [&](std::size_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    std::map<std::pair<FloatKey, FloatKey>, std::size_t> first_with_edge;
    for (std::size_t t = 0; t < n; ++t) {
        for (int k = 0; k < 3; ++k) {
            FloatKey a = stl.triangles[t].vertex[k], b = stl.triangles[t].vertex[(k + 1) % 3];
            if (b < a) std::swap(a, b);
            const auto [it, fresh] = first_with_edge.emplace(std::pair{a, b}, t);
            if (!fresh) parent[find(t)] = find(it->second);
        }
    }
    std::map<std::size_t, std::vector<std::array<FloatKey, 3>>> components;
    for (std::size_t t = 0; t < n; ++t) {
        const auto& v = stl.triangles[t].vertex;
        components[find(t)].push_back({v[0], v[1], v[2]});
    }
    StlShells result;
    result.count = components.size();
    for (const auto& [root, triangles] : components) {
        const std::string p = edge_problems(triangles);
        if (!p.empty()) result.problems += p + "; ";
        double six = 0.0;
        for (const auto& t : triangles) {
            const auto vec = [](const FloatKey& f) { return Vec3{f[0], f[1], f[2]}; };
            six += dot(vec(t[0]), cross(vec(t[1]), vec(t[2])));
        }
        result.volumes.push_back(six / 6.0);
    }
    return result;
}

fs::path scratch_directory(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() /
                         ("cylpack_export_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// A run directory of the hand bed: config.toml with its box (the container's shape as given),
// packing.csv.
fs::path hand_run(const fs::path& dir, const std::string& container = "periodic_box") {
    Config config;
    config.container.shape = container;
    config.box.width_x = width;
    config.box.width_y = width;
    config.particles.count = 7;
    fs::create_directories(dir);
    cylpack::testing::write_text(dir / "config.toml", to_toml(config));
    std::string packing = "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n";
    const auto poses = hand_bed();
    for (std::size_t p = 0; p < poses.size(); ++p) {
        const Pose& q = poses[p];
        char row[400];
        std::snprintf(row, sizeof row,
                      "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,0,0,0,0\n", p,
                      q.position.x, q.position.y, q.position.z, q.orientation.w, q.orientation.x,
                      q.orientation.y, q.orientation.z, radius, length);
        packing += row;
    }
    cylpack::testing::write_text(dir / "packing.csv", packing);
    return dir;
}

// Truth: the STL format itself (80 + 4 + 50 n bytes, little-endian), the shells found in the file
// by this test's reader, the normals recomputed from the file's vertices, and the exact volume.
TEST(BedExport, BinaryStlReadsBackAsClosedOutwardShells) {
    const fs::path dir = scratch_directory("stl");
    const fs::path run = hand_run(dir / "hand_bed");
    mesh::BedExportSettings settings;
    settings.stl = dir / "bed.stl";
    const mesh::BedExportSummary summary = mesh::export_bed(run, settings);
    EXPECT_EQ(summary.shell_count, 15u);
    EXPECT_EQ(summary.particle_count, 7u);
    EXPECT_EQ(summary.clipped_particle_count, 6u);
    EXPECT_FALSE(fs::exists(dir / "bed.stl.tmp"));

    const StlFile stl = read_binary_stl(dir / "bed.stl");
    EXPECT_TRUE(stl.header.starts_with("cylpack ")) << stl.header;
    EXPECT_NE(stl.header.find("hand_bed"), std::string::npos) << stl.header;
    EXPECT_EQ(stl.triangles.size(), summary.triangle_count);
    for (const auto& t : stl.triangles) {
        const auto vec = [](const std::array<float, 3>& f) { return Vec3{f[0], f[1], f[2]}; };
        const Vec3 n = vec(t.normal);
        const Vec3 recomputed =
            cross(vec(t.vertex[1]) - vec(t.vertex[0]), vec(t.vertex[2]) - vec(t.vertex[0]));
        EXPECT_NEAR(norm(n), 1.0, 1e-6);
        if (norm(recomputed) > 1e-12) {
            EXPECT_GT(dot(n, normalized(recomputed)), 0.999);
        }
    }
    const StlShells shells = shells_of(stl);
    EXPECT_EQ(shells.count, 15u);
    EXPECT_EQ(shells.problems, "");
    double total = 0.0;
    for (const double v : shells.volumes) {
        EXPECT_GT(v, 0.0);
        total += v;
    }
    const double exact = hand_bed_exact_volume(1.0);
    EXPECT_NEAR(total, summary.mesh_volume, 1e-5 * exact);  // float rounding of the vertices
    EXPECT_LT(std::fabs(total / exact - 1.0), 0.01);
    fs::remove_all(dir);
}

// A closed box has no periodic images: the hand bed's particles across the faces are one shell
// each, not clipped there (only the floor clips), where the periodic box above makes 15 pieces.
TEST(BedExport, ClosedBoxMakesOneShellPerParticle) {
    const fs::path dir = scratch_directory("closed");
    for (const std::string shape : {"box", "tube"}) {
        const fs::path run = hand_run(dir / shape, shape);
        mesh::BedExportSettings settings;
        settings.stl = dir / (shape + ".stl");
        const mesh::BedExportSummary summary = mesh::export_bed(run, settings);
        EXPECT_EQ(summary.particle_count, 7u);
        EXPECT_EQ(summary.shell_count, 7u) << shape;
        EXPECT_EQ(shells_of(read_binary_stl(*settings.stl)).count, 7u) << shape;
    }
    fs::remove_all(dir);
}

// contacts.csv's pairs checked after the shrink: a stacked pair whose faces overlap by 10 um and
// a wall row (skipped). Truth: the geometry by hand, as in ShrinkSeparatesTouchingShells: at
// F = 0.9995 each face moves in by 2.5 um and 5 um of the overlap is left; at F = 0.99 a gap of
// 90 um opens.
TEST(BedExport, ContactsLeftAfterTheShrinkAreCounted) {
    const fs::path dir = scratch_directory("contacts");
    const fs::path run = dir / "stack";
    fs::create_directories(run);
    Config config;
    config.box.width_x = width;
    config.box.width_y = width;
    config.particles.count = 2;
    cylpack::testing::write_text(run / "config.toml", to_toml(config));
    // The upper one at x = W + 0.02: the check takes the minimum image.
    cylpack::testing::write_text(run / "packing.csv",
                                 "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n"
                                 "0,0.02,0.02,0.005,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n"
                                 "1,0.06,0.02,0.01499,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n");
    mesh::BedExportSettings settings;
    settings.stl = dir / "bed.stl";
    mesh::BedExportSummary summary = mesh::export_bed(run, settings);
    EXPECT_FALSE(summary.contacts_checked);
    EXPECT_NE(summary.contacts_note.find("contacts.csv: file not found"), std::string::npos)
        << summary.contacts_note;
    cylpack::testing::write_text(
        run / "contacts.csv",
        "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n"
        "0,1,particle,face-face,1e-05,0,0,1,0.02,0.02,0.01,1,0,0,0,\n"
        "0,-1,wall,face-plane,0,0,0,-1,0.02,0.02,0,1,0,0,0,floor\n");
    const auto check = [&](double shrink, std::size_t overlapping, double deepest) {
        SCOPED_TRACE(shrink);
        settings.mesh.shrink = shrink;
        summary = mesh::export_bed(run, settings);
        EXPECT_TRUE(summary.contacts_checked);
        EXPECT_EQ(summary.pair_contacts, 1u);
        EXPECT_EQ(summary.still_overlapping, overlapping);
        EXPECT_NEAR(summary.deepest_remaining_overlap, deepest, 1e-9);
    };
    check(1.0, 1, 1e-5);
    check(0.9995, 1, 1e-5 - 0.0005 * length);
    check(0.99, 0, 0.0);
    fs::remove_all(dir);
}

// Truth: OBJ's own structure: one `o` per shell, 1-based face indices into the vertices so far;
// each object closed and outward by the index-based edge count.
TEST(BedExport, ObjHasOneClosedObjectPerShell) {
    const fs::path dir = scratch_directory("obj");
    const fs::path run = hand_run(dir / "hand_bed");
    mesh::BedExportSettings settings;
    settings.obj = dir / "bed.obj";
    settings.mesh.shrink = 0.95;
    const mesh::BedExportSummary summary = mesh::export_bed(run, settings);
    std::istringstream in(cylpack::testing::read_text(dir / "bed.obj"));
    std::vector<Vec3> vertices;
    std::vector<std::vector<std::array<std::uint32_t, 3>>> objects;
    std::vector<std::string> names;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string tag;
        words >> tag;
        if (tag == "o") {
            names.emplace_back();
            words >> names.back();
            objects.emplace_back();
        } else if (tag == "v") {
            Vec3 v;
            words >> v.x >> v.y >> v.z;
            vertices.push_back(v);
        } else if (tag == "f") {
            std::array<std::uint32_t, 3> f{};
            words >> f[0] >> f[1] >> f[2];
            ASSERT_FALSE(objects.empty());
            for (auto& i : f) {
                ASSERT_GE(i, 1u);
                ASSERT_LE(i, vertices.size());
                --i;
            }
            objects.back().push_back(f);
        }
    }
    EXPECT_EQ(objects.size(), summary.shell_count);
    EXPECT_EQ(names.front(), "particle_0_image_0_0");
    double total = 0.0;
    for (const auto& triangles : objects) {
        EXPECT_EQ(edge_problems(triangles), "");
        const double v = volume_of(vertices, triangles);
        EXPECT_GT(v, 0.0);
        total += v;
    }
    EXPECT_NEAR(total, mesh::prism_volume_fraction(26) * hand_bed_exact_volume(0.95),
                1e-9 * hand_bed_exact_volume(0.95));
    fs::remove_all(dir);
}

}  // namespace
