// collide() at deep overlaps, to half the smallest dimension, against the support reference.
//
// Why deep: narrow_phase_reference_test checks depth and normal only below 5 % of
// min(R_i, L_i, R_j, L_j), but a DEM pour goes much deeper. With the soft Table 2 material a 2 m
// drop (6.3 m/s) reaches a Hertz overlap of about 0.2 d_p at L/D = 1, thin disks are pressed up
// to half their thickness, and the engine only stops a run as a runaway at
// max_relative_overlap = 0.75 of the smallest dimension (src/engine/simulation.hpp). Between the
// shallow contacts and that limit the minimiser of f(n) = h_i(n) + h_j(n) - n.(x_j - x_i) moves
// between feature classes and other local minima come close, which is where a narrow phase that
// is exact near tangency could pick the wrong one.
//
// The independent truth is tests/support/support_reference: the depth as the global minimum over
// the unit sphere of f, which is the support function of the Minkowski difference of the bodies;
// the distance from an inner point to the boundary of a convex set is the least value of its
// support function, at every depth, so nothing in it assumes a shallow contact. That is checked
// here first at deep overlaps: against closed forms, and by a dense sphere grid with a local
// search of its own, which would expose any basin the reference misses.
//
// Pairs: the families of tests/support/pair_families (generic, parallel, nearly parallel,
// perpendicular, stacked disks, edge on edge, disk straddling an edge, crossing rods;
// equal-volume cylinders, d_p = 10 mm, D = d_p (L/D)^(-1/3), L/D log-uniform in 0.1 ... 6), each
// placed exactly tangent by the generator and then pushed in along its placement direction so
// that f at the tangent normal becomes 5 % ... 50 % of the smallest dimension. The reference's
// minimiser is classed as face-face, face-band, face-edge, parallel bands, skewed bands, band-edge
// or edge-edge, and a coverage test asserts that each class, and each range of L/D, is reached at
// depth. Closed forms at depth check collide() as well as the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <mutex>
#include <numbers>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "support/pair_families.hpp"
#include "support/support_reference.hpp"

namespace cylpack::testing {
// Lets gtest print the family by name instead of "1-byte object <05>".
void PrintTo(PairFamily family, std::ostream* out) {
    *out << family_name(family);
}
}  // namespace cylpack::testing

namespace cylpack {
namespace {

using reference::RefCylinder;
using reference::ReferenceContact;
using testing::CylinderPair;
using testing::GeneratedPair;
using testing::PairFamily;

constexpr double pi = std::numbers::pi;
constexpr double volume_diameter = 0.01;  // d_p, m
constexpr std::uint64_t family_seed = 0xdee9'0ced'2026ULL;
constexpr std::size_t pairs_per_family = 500;
constexpr double shallowest_push = 0.05;  // of the smallest dimension: below, the shallow tests
constexpr double deepest_push = 0.50;

// Tolerances, from what the reference guarantees (support_reference.hpp): its minimum is precise
// to ~1e-14 m, and to ~1e-8 relative where the minimiser lies within 1e-4 rad of a cone point.
// collide() claims the exact minimum too, so the allowed difference is that precision with a
// margin of ten to a hundred: 1e-7 of the depth plus 1e-12 m. (Physically this is nothing: a
// Hertz force changes by 1.5e-7 of itself; but a narrow phase that settles on a wrong local
// minimum or a wrong stratum is off by far more, which is what this test is for.)
constexpr double depth_relative_tolerance = 1e-7;
constexpr double depth_absolute_tolerance = 1e-12;  // m
// At a cone point or a ridge the reference's normal is exact (seeded, or golden section to
// 1e-12 rad); at a well-conditioned smooth minimum its Newton polish leaves ~1e-8 rad. Where f is
// nearly flat along a valley (rims with nearly parallel tangents) no normal is determined to
// better than sqrt(depth tolerance / curvature); there a collide normal along which the
// reference's own f equals the reference depth within the depth tolerance is an equally right
// minimum-translation direction, and passes.
constexpr double normal_tolerance = 1e-5;  // rad

double depth_tolerance(double depth) {
    return depth_relative_tolerance * std::fabs(depth) + depth_absolute_tolerance;
}

RefCylinder ref_i_of(const CylinderPair& p) {
    return reference::make_ref_cylinder(p.pose_i.position, p.pose_i.orientation,
                                        p.cylinder_i.radius, p.cylinder_i.length);
}
RefCylinder ref_j_of(const CylinderPair& p) {
    return reference::make_ref_cylinder(p.pose_j.position, p.pose_j.orientation,
                                        p.cylinder_j.radius, p.cylinder_j.length);
}

ReferenceContact reference_of(const CylinderPair& p) {
    // Other local minima within the depth tolerance count as equally right normals.
    return reference::reference_contact(ref_i_of(p), ref_j_of(p),
                                        {depth_absolute_tolerance, depth_relative_tolerance});
}

double clearance(const CylinderPair& p, Vec3 n) {
    return reference::clearance_along(ref_i_of(p), ref_j_of(p), normalized(n));
}

std::string vec_text(Vec3 v) {
    char text[160];
    std::snprintf(text, sizeof text, "(%.12f, %.12f, %.12f)", v.x, v.y, v.z);
    return text;
}

CylinderPair swapped(const CylinderPair& p) {
    return {p.cylinder_j, p.pose_j, p.cylinder_i, p.pose_i};
}

// ---------------------------------------------------------------------------------------------
// Deep pairs.

// Pair `index` of a family, pushed from its exact tangency along the generator's placement
// direction u. f at the tangent normal n_t then grows by push (n_t.u); the push is chosen so that
// it reaches the drawn target, at most 4 times the target where n_t.u is small (a grazing
// approach would otherwise drive j through i). Since the depth is the minimum of f, it never
// exceeds the target: every pair lies within deepest_push of the smallest dimension.
GeneratedPair deep_pair(PairFamily family, std::size_t index) {
    GeneratedPair g = testing::generate_pair(family, index, family_seed, volume_diameter);
    // seed_seq keeps 32 bits of each value: the seed goes in as its two halves.
    const std::uint64_t words[] = {family_seed & 0xffff'ffffU, family_seed >> 32,
                                   static_cast<std::uint64_t>(family), index};
    std::seed_seq seed(std::begin(words), std::end(words));
    std::mt19937_64 rng(seed);
    const double feature = testing::smallest_feature(g.pair);
    const double target =
        std::uniform_real_distribution<double>(shallowest_push, deepest_push)(rng) * feature;
    const double along = std::max(dot(g.tangent_normal, g.shift_direction), 0.25);
    g.shift = target / along;
    g.pair.pose_j.position = g.tangent_position_j - g.shift * g.shift_direction;
    return g;
}

// Feature classes of the reference's minimiser (for coverage only; collide's own label is
// relaxed by the overlap, reported_scenario, and is not compared).
enum class Stratum : std::uint8_t {
    face_face,
    face_band,
    face_edge,
    parallel_bands,
    skewed_bands,
    band_edge,
    edge_edge,
};
constexpr std::array<const char*, 7> stratum_names{"face-face",      "face-band",    "face-edge",
                                                   "parallel bands", "skewed bands", "band-edge",
                                                   "edge-edge"};

Stratum stratum_of(Vec3 n, Vec3 axis_i, Vec3 axis_j) {
    // 1e-7 rad: the reference's kink minima are exact to rounding, its smooth minima can sit
    // 1e-5 rad beside a cone point and are then edges.
    const auto feature = [&](Vec3 a) {
        if (norm(cross(n, a)) < 1e-7) return 0;     // face
        if (std::fabs(dot(n, a)) < 1e-7) return 1;  // band
        return 2;                                   // edge
    };
    const int fi = feature(axis_i), fj = feature(axis_j);
    const int lo = std::min(fi, fj), hi = std::max(fi, fj);
    if (lo == 0)
        return hi == 0 ? Stratum::face_face : hi == 1 ? Stratum::face_band : Stratum::face_edge;
    if (lo == 1 && hi == 1)
        return norm(cross(axis_i, axis_j)) < 1e-7 ? Stratum::parallel_bands : Stratum::skewed_bands;
    return lo == 1 ? Stratum::band_edge : Stratum::edge_edge;
}

struct Outcome {
    GeneratedPair generated;
    ReferenceContact ref;
    ContactGeometry narrow;   // collide(i, j)
    ContactGeometry reverse;  // collide(j, i): the same depth, the normal flipped
    double feature = 0.0;     // min(R_i, L_i, R_j, L_j), m
    Stratum stratum = Stratum::edge_edge;
};

std::vector<Outcome> compute_family(PairFamily family) {
    std::vector<Outcome> outcomes(pairs_per_family);
    for (std::size_t k = 0; k < pairs_per_family; ++k) {
        Outcome& o = outcomes[k];
        o.generated = deep_pair(family, k);
        const CylinderPair& p = o.generated.pair;
        o.ref = reference_of(p);
        o.narrow = collide(p.cylinder_i, p.pose_i, p.cylinder_j, p.pose_j);
        o.reverse = collide(p.cylinder_j, p.pose_j, p.cylinder_i, p.pose_i);
        o.feature = testing::smallest_feature(p);
        o.stratum = stratum_of(o.ref.normal, ref_i_of(p).axis, ref_j_of(p).axis);
    }
    return outcomes;
}

// Each family is computed once per process, on first use (ctest runs each test in a process of
// its own, so a test pays only for the families it reads).
const std::vector<Outcome>& family_outcomes(PairFamily family) {
    constexpr std::size_t count = testing::all_pair_families.size();
    static std::array<std::once_flag, count> once;
    static std::array<std::vector<Outcome>, count> data;
    const auto k = static_cast<std::size_t>(family);
    std::call_once(once[k], [&] { data[k] = compute_family(family); });
    return data[k];
}

// ---------------------------------------------------------------------------------------------
// The reference, and collide(), at deep overlaps against closed forms. Each holds for any depth
// in its range, so the depths go from shallow to beyond the runaway limit.

struct Body {
    Cylinder cylinder;
    Pose pose;
};

Body make(Vec3 centre, Vec3 axis, double radius, double length) {
    return {{radius, length}, {centre, quat_from_z_to(normalized(axis))}};
}

// The reference to its stated precision (as narrow_phase_reference_test's closed forms), collide()
// in both orders to this file's tolerances.
void expect_exact(const Body& i, const Body& j, double depth, Vec3 normal,
                  const std::string& label) {
    const CylinderPair pair{i.cylinder, i.pose, j.cylinder, j.pose};
    const ReferenceContact r = reference::reference_contact(ref_i_of(pair), ref_j_of(pair));
    EXPECT_NEAR(clearance(pair, normal), depth, 1e-14) << label;
    EXPECT_NEAR(r.signed_depth, depth, 1e-13) << label;
    EXPECT_LT(reference::angle_between(r.normal, normal), 1e-6)
        << label << " reference normal " << vec_text(r.normal);
    const ContactGeometry forward = collide(i.cylinder, i.pose, j.cylinder, j.pose);
    const ContactGeometry backward = collide(j.cylinder, j.pose, i.cylinder, i.pose);
    EXPECT_NEAR(forward.overlap, depth, depth_tolerance(depth)) << label;
    EXPECT_NEAR(backward.overlap, depth, depth_tolerance(depth)) << label << " swapped";
    EXPECT_LT(reference::angle_between(forward.normal, normal), normal_tolerance)
        << label << " collide normal " << vec_text(forward.normal);
    EXPECT_LT(reference::angle_between(backward.normal, -normal), normal_tolerance)
        << label << " swapped collide normal " << vec_text(backward.normal);
}

TEST(DeepOverlapClosedForm, ParallelCylindersAtAnyDepth) {
    // For parallel axes h_i + h_j is the support function of one cylinder of radius R_i + R_j and
    // length L_i + L_j, so the Minkowski difference is that cylinder centred at d and the depth is
    // the distance from its inside point 0 to its boundary: the lesser of the axial margin
    // (L_i + L_j)/2 - |d.a| (normal along the axis: face-face) and the radial margin
    // R_i + R_j - |d across a| (normal across it: parallel bands).
    const Vec3 a = normalized(Vec3{0.3, -0.5, 0.8});
    const Vec3 side = normalized(cross(a, Vec3{1.0, 0.0, 0.0}));
    for (double ratio : {0.1, 0.5, 1.0, 3.0, 6.0}) {
        const Cylinder c = equal_volume_cylinder(volume_diameter, ratio);
        const double smallest = std::min(c.radius, c.length);
        const Vec3 x_i{0.01, -0.02, 0.003};
        const Body i = make(x_i, a, c.radius, c.length);
        for (double fraction : {0.05, 0.2, 0.5, 0.75}) {
            const double depth = fraction * smallest;
            // Face on face, j offset sideways by half a radius (the radial margin stays larger).
            const Body stacked =
                make(x_i + (c.length - depth) * a + 0.5 * c.radius * side, a, c.radius, c.length);
            expect_exact(i, stacked, depth, a,
                         "stacked, L/D " + std::to_string(ratio) + ", " + std::to_string(fraction));
            // Band on band, j offset along the axis by a tenth of its length (the axial margin,
            // 0.9 L, stays larger).
            const Body side_by_side = make(
                x_i + (2.0 * c.radius - depth) * side + 0.1 * c.length * a, -a, c.radius, c.length);
            expect_exact(
                i, side_by_side, depth, side,
                "side by side, L/D " + std::to_string(ratio) + ", " + std::to_string(fraction));
        }
    }
}

TEST(DeepOverlapClosedForm, CrossingRodsAtAnyDepth) {
    // Axes at angle gamma, centres offset by D along the common normal c = a_i x a_j / |...|.
    // Any unit n is cos(alpha) c + sin(alpha) u with u in the plane of the axes, and with
    // sqrt(1 - x^2) >= 1 - |x|:  f(n) - f(c) >= |sin alpha| [(L_i/2 - R_i)|u.a_i| +
    // (L_j/2 - R_j)|u.a_j|] + D (1 - cos alpha) >= 0 when L >= 2 R. So for L/D >= 1 the depth is
    // R_i + R_j - D along c at every depth (skewed bands).
    for (double ratio_i : {1.0, 2.5, 6.0})
        for (double ratio_j : {1.0, 4.0})
            for (double gamma : {pi / 2, pi / 5, 0.05}) {
                const Cylinder ci = equal_volume_cylinder(volume_diameter, ratio_i);
                const Cylinder cj = equal_volume_cylinder(volume_diameter, ratio_j);
                const Vec3 a_i = normalized(Vec3{1.0, 0.2, -0.3});
                const Vec3 across = normalized(cross(a_i, Vec3{0.0, 0.0, 1.0}));
                const Vec3 a_j = std::cos(gamma) * a_i + std::sin(gamma) * across;
                const Vec3 c = normalized(cross(a_i, a_j));
                const double smallest = std::min({ci.radius, ci.length, cj.radius, cj.length});
                for (double fraction : {0.05, 0.3, 0.5, 0.75}) {
                    const double depth = fraction * smallest;
                    const Vec3 x_i{-0.004, 0.002, 0.03};
                    const Body i = make(x_i, a_i, ci.radius, ci.length);
                    const Body j =
                        make(x_i + (ci.radius + cj.radius - depth) * c, a_j, cj.radius, cj.length);
                    expect_exact(i, j, depth, c,
                                 "crossing " + std::to_string(ratio_i) + "/" +
                                     std::to_string(ratio_j) + " at " + std::to_string(gamma) +
                                     ", " + std::to_string(fraction));
                }
            }
}

TEST(DeepOverlapClosedForm, RodPressedIntoFaceAtAnyDepth) {
    // A rod j lying across the face of i (axes perpendicular), its centre on i's axis at D. With
    // n = cos(alpha) a_i + sin(alpha) u (u across a_i) and R_j sqrt(1 - (n.a_j)^2) >= R_j |cos|:
    // f(n) >= (L_i/2 + R_j - D) cos(alpha) + R_i sin(alpha) on [0, pi/2] (concave, so at least
    // its lesser end value), and more on [pi/2, pi]. So where delta = L_i/2 + R_j - D <= R_i the
    // depth is delta along a_i (face-band), however deep.
    for (double ratio_i : {0.1, 0.4, 1.0, 3.0})
        for (double ratio_j : {1.0, 6.0}) {
            const Cylinder ci = equal_volume_cylinder(volume_diameter, ratio_i);
            const Cylinder cj = equal_volume_cylinder(volume_diameter, ratio_j);
            const Vec3 a_i = normalized(Vec3{-0.2, 0.9, 0.4});
            const Vec3 a_j = normalized(cross(a_i, Vec3{1.0, 0.0, 0.0}));
            const double smallest = std::min({ci.radius, ci.length, cj.radius, cj.length});
            for (double fraction : {0.05, 0.25, 0.5, 0.75}) {
                const double depth = fraction * smallest;
                ASSERT_LE(depth, ci.radius);
                const Vec3 x_i{0.02, 0.01, -0.01};
                const Body i = make(x_i, a_i, ci.radius, ci.length);
                const Body j = make(x_i + (0.5 * ci.length + cj.radius - depth) * a_i, a_j,
                                    cj.radius, cj.length);
                expect_exact(i, j, depth, a_i,
                             "rod on face " + std::to_string(ratio_i) + "/" +
                                 std::to_string(ratio_j) + ", " + std::to_string(fraction));
            }
        }
}

// ---------------------------------------------------------------------------------------------
// The reference's minimum is global at deep overlaps: a search of this file's own (a dense
// Fibonacci grid, then Nelder-Mead from its best distinct points) looks for any direction where
// f is lower. Every value it finds is a value of f, so it can only expose a minimum the reference
// missed, never fail a right one.

struct Direction {
    double value = HUGE_VAL;
    Vec3 n;
};

// Nelder-Mead simplex in the gnomonic chart n = normalize(centre + x e1 + y e2): it needs no
// derivatives, so the kinks of f (cone points, ridges) do not stop it from descending.
template <class F>
Direction nelder_mead(const F& f, Vec3 centre, double size) {
    const Vec3 e1 = normalized(
        reject(std::fabs(centre.x) < 0.6 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0}, centre));
    const Vec3 e2 = cross(centre, e1);
    struct Vertex {
        double x, y, value;
    };
    const auto at = [&](double x, double y) {
        return Vertex{x, y, f(normalized(centre + x * e1 + y * e2))};
    };
    std::array<Vertex, 3> v{at(0.0, 0.0), at(size, 0.0), at(0.0, size)};
    for (int iteration = 0; iteration < 600; ++iteration) {
        std::sort(v.begin(), v.end(),
                  [](const Vertex& a, const Vertex& b) { return a.value < b.value; });
        const double extent = std::max({std::fabs(v[1].x - v[0].x), std::fabs(v[1].y - v[0].y),
                                        std::fabs(v[2].x - v[0].x), std::fabs(v[2].y - v[0].y)});
        if (extent < 1e-12) break;
        const double mx = 0.5 * (v[0].x + v[1].x), my = 0.5 * (v[0].y + v[1].y);
        const Vertex reflected = at(2.0 * mx - v[2].x, 2.0 * my - v[2].y);
        if (reflected.value < v[0].value) {
            const Vertex expanded = at(3.0 * mx - 2.0 * v[2].x, 3.0 * my - 2.0 * v[2].y);
            v[2] = expanded.value < reflected.value ? expanded : reflected;
        } else if (reflected.value < v[1].value) {
            v[2] = reflected;
        } else {
            const Vertex contracted = at(0.5 * (mx + v[2].x), 0.5 * (my + v[2].y));
            if (contracted.value < v[2].value) {
                v[2] = contracted;
            } else {
                for (int k = 1; k < 3; ++k)
                    v[k] = at(0.5 * (v[0].x + v[k].x), 0.5 * (v[0].y + v[k].y));
            }
        }
    }
    const Vertex& best = *std::min_element(
        v.begin(), v.end(), [](const Vertex& a, const Vertex& b) { return a.value < b.value; });
    return {best.value, normalized(centre + best.x * e1 + best.y * e2)};
}

constexpr int dense_grid_size = 40'000;  // spacing sqrt(4 pi / N) ~ 0.018 rad
constexpr int dense_seeds = 8;

const std::vector<Vec3>& dense_grid() {
    static const std::vector<Vec3> grid = [] {
        std::vector<Vec3> points;
        const double golden_angle = pi * (3.0 - std::sqrt(5.0));
        for (int k = 0; k < dense_grid_size; ++k) {
            const double z = 1.0 - (2.0 * k + 1.0) / dense_grid_size;
            const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
            points.push_back({r * std::cos(golden_angle * k), r * std::sin(golden_angle * k), z});
        }
        return points;
    }();
    return grid;
}

Direction independent_minimum(const CylinderPair& p) {
    const RefCylinder i = ref_i_of(p), j = ref_j_of(p);
    const auto f = [&](Vec3 n) { return reference::clearance_along(i, j, n); };
    const double spacing = std::sqrt(4.0 * pi / dense_grid_size);
    std::vector<Direction> grid;
    grid.reserve(dense_grid().size() + 4);
    for (const Vec3& n : dense_grid()) grid.push_back({f(n), n});
    // The cone points too: a minimum there is a kink that no grid point need come near.
    for (Vec3 n : {i.axis, -i.axis, j.axis, -j.axis}) grid.push_back({f(n), n});
    std::sort(grid.begin(), grid.end(),
              [](const Direction& a, const Direction& b) { return a.value < b.value; });
    std::vector<Direction> seeds;
    for (const Direction& d : grid) {
        if (seeds.size() == dense_seeds) break;
        bool distinct = true;
        for (const Direction& s : seeds)
            distinct = distinct && reference::angle_between(s.n, d.n) > 3.0 * spacing;
        if (distinct) seeds.push_back(d);
    }
    Direction best = grid.front();
    for (const Direction& s : seeds) {
        // Twice: a simplex collapsed against a ridge restarts small around where it stopped.
        Direction d = nelder_mead(f, s.n, spacing);
        d = nelder_mead(f, d.n, 0.1 * spacing);
        if (d.value < best.value) best = d;
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Per family.

class DeepOverlapFamily : public ::testing::TestWithParam<PairFamily> {
  protected:
    const std::vector<Outcome>& outcomes() const { return family_outcomes(GetParam()); }
    std::string name() const { return std::string(testing::family_name(GetParam())); }
};

TEST_P(DeepOverlapFamily, ReferenceMinimumIsGlobal) {
    constexpr std::size_t probed = 32;
    std::size_t beaten = 0;
    double worst_gap = 0.0;
    for (std::size_t k = 0; k < probed; ++k) {
        const Outcome& o = outcomes()[k];
        const Direction d = independent_minimum(o.generated.pair);
        const double gap = o.ref.signed_depth - d.value;  // > 0: the reference missed a minimum
        worst_gap = std::max(worst_gap, gap / o.ref.signed_depth);
        if (gap > depth_tolerance(o.ref.signed_depth)) {
            ++beaten;
            ADD_FAILURE() << name() << " pair " << k << ": f = " << d.value << " m along "
                          << vec_text(d.n) << ", below the reference minimum " << o.ref.signed_depth
                          << " m at " << vec_text(o.ref.normal) << "\n  "
                          << testing::contact_input_row(k, o.generated.pair);
        }
    }
    std::printf(
        "[%s] reference vs dense grid and simplex: %zu pairs, %zu beaten, reference at "
        "most %.3g of the depth above\n",
        name().c_str(), probed, beaten, worst_gap);
}

struct Comparison {
    std::size_t compared = 0, ambiguous = 0, via_alternative = 0, flat = 0;
    std::size_t depth_failures = 0, normal_failures = 0, reference_beaten = 0;
    std::size_t reported = 0;   // failures written out in full: the first few
    double worst_depth = 0.0;   // |collide - reference| / tolerance
    double worst_normal = 0.0;  // rad, to the nearest acceptable normal, flat minima excluded
};

// One order of the pair: collide's overlap and normal (oriented from the first body to the
// second) against the reference's depth and normal for that order.
void compare(const Outcome& o, const ContactGeometry& narrow, const CylinderPair& pair,
             double normal_sign, const std::string& label, Comparison& c) {
    ++c.compared;
    const double depth = o.ref.signed_depth;
    const double allowed = depth_tolerance(depth);
    const double depth_error = std::fabs(narrow.overlap - depth);
    c.worst_depth = std::max(c.worst_depth, depth_error / allowed);
    // Reference minimality: f along collide's normal bounds the depth from above, so a value
    // below the reference's minimum would prove the reference wrong, not collide.
    const double f_at_normal = clearance(pair, narrow.normal);
    if (f_at_normal < depth - allowed) ++c.reference_beaten;

    double normal_error = reference::angle_between(narrow.normal, normal_sign * o.ref.normal);
    const bool off_best = normal_error > normal_tolerance;
    for (const Vec3& alternative : o.ref.alternative_normals)
        normal_error = std::min(normal_error,
                                reference::angle_between(narrow.normal, normal_sign * alternative));
    c.ambiguous += !o.ref.alternative_normals.empty();
    c.via_alternative += off_best && normal_error <= normal_tolerance;
    if (normal_error > normal_tolerance && f_at_normal - depth <= allowed) {
        ++c.flat;
        normal_error = 0.0;
    }
    c.worst_normal = std::max(c.worst_normal, normal_error);

    const bool depth_wrong = !narrow.touching || depth_error > allowed;
    const bool normal_wrong = normal_error > normal_tolerance;
    c.depth_failures += depth_wrong;
    c.normal_failures += normal_wrong;
    if ((depth_wrong || normal_wrong) && c.reported++ < 5)
        ADD_FAILURE() << label << ": depth collide " << narrow.overlap << " m vs reference "
                      << depth << " m (" << (narrow.overlap - depth) / depth << " relative, "
                      << depth / o.feature << " of the smallest dimension, reference stratum "
                      << stratum_names[static_cast<std::size_t>(o.stratum)] << "), normal "
                      << normal_error * 180.0 / pi << " deg off; collide n "
                      << vec_text(narrow.normal) << " scenario " << scenario_name(narrow.scenario)
                      << ", reference n " << vec_text(normal_sign * o.ref.normal) << " with "
                      << o.ref.alternative_normals.size()
                      << " alternatives; f_ref(collide n) - depth = " << f_at_normal - depth
                      << " m\n  " << testing::contact_input_row(o.generated.index, pair);
}

// collide() depth and normal, in both orders of the pair, against the reference.
TEST_P(DeepOverlapFamily, CollideDepthAndNormalMatchReference) {
    Comparison c;
    std::size_t deep = 0;
    for (const Outcome& o : outcomes()) {
        ASSERT_TRUE(o.ref.touching())
            << name() << " pair " << o.generated.index << " not overlapping; "
            << testing::contact_input_row(o.generated.index, o.generated.pair);
        deep += o.ref.signed_depth > 0.25 * o.feature;
        const std::string label = name() + " pair " + std::to_string(o.generated.index);
        compare(o, o.narrow, o.generated.pair, 1.0, label + " (i, j)", c);
        compare(o, o.reverse, swapped(o.generated.pair), -1.0, label + " (j, i)", c);
    }
    std::printf(
        "[%s] %zu pairs, %zu deeper than 25%% of the smallest dimension; %zu comparisons "
        "(both orders): worst depth error %.3g of the tolerance, worst normal %.3g rad; "
        "%zu with several equally deep minima (%zu matched another), %zu in a flat "
        "minimum; %zu depth and %zu normal failures\n",
        name().c_str(), outcomes().size(), deep, c.compared, c.worst_depth, c.worst_normal,
        c.ambiguous, c.via_alternative, c.flat, c.depth_failures, c.normal_failures);
    EXPECT_EQ(c.depth_failures, 0u);
    EXPECT_EQ(c.normal_failures, 0u);
    EXPECT_EQ(c.reference_beaten, 0u) << "collide found f below the reference's minimum";
    // The pairs are deep, not shallow ones in disguise: the push is uniform in 5 ... 50 %, so
    // about half the depths should exceed a quarter of the smallest dimension.
    EXPECT_GT(deep, outcomes().size() / 3);
}

INSTANTIATE_TEST_SUITE_P(Families, DeepOverlapFamily,
                         ::testing::ValuesIn(testing::all_pair_families),
                         [](const ::testing::TestParamInfo<PairFamily>& param_info) {
                             return std::string(testing::family_name(param_info.param));
                         });

// Every feature class and every range of L/D is reached at depth, so the comparisons above cover
// what the issue asks for; a generator change that lost one fails here.
TEST(DeepOverlapCoverage, EveryStratumAndAspectRatioIsReachedDeep) {
    std::array<std::size_t, stratum_names.size()> per_stratum{};
    constexpr std::array<double, 5> ratio_edges{0.1, 0.3, 1.0, 3.0, 6.0 + 1e-9};
    std::array<std::size_t, ratio_edges.size() - 1> per_ratio{};
    double smallest_ratio = HUGE_VAL, largest_ratio = 0.0;
    for (PairFamily family : testing::all_pair_families)
        for (const Outcome& o : family_outcomes(family)) {
            if (o.ref.signed_depth < 0.2 * o.feature) continue;
            ++per_stratum[static_cast<std::size_t>(o.stratum)];
            const CylinderPair& p = o.generated.pair;
            for (const Cylinder& cylinder : {p.cylinder_i, p.cylinder_j}) {
                const double ratio = cylinder.length / (2.0 * cylinder.radius);
                smallest_ratio = std::min(smallest_ratio, ratio);
                largest_ratio = std::max(largest_ratio, ratio);
                for (std::size_t b = 0; b + 1 < ratio_edges.size(); ++b)
                    per_ratio[b] += ratio >= ratio_edges[b] && ratio < ratio_edges[b + 1];
            }
        }
    std::printf("deeper than 20%% of the smallest dimension, by the reference's stratum:");
    for (std::size_t s = 0; s < per_stratum.size(); ++s)
        std::printf(" %s %zu;", stratum_names[s], per_stratum[s]);
    std::printf(
        "\n  cylinders by L/D: 0.1-0.3 %zu, 0.3-1 %zu, 1-3 %zu, 3-6 %zu (L/D %.3f ... %.3f)\n",
        per_ratio[0], per_ratio[1], per_ratio[2], per_ratio[3], smallest_ratio, largest_ratio);
    for (std::size_t s = 0; s < per_stratum.size(); ++s)
        EXPECT_GE(per_stratum[s], 20u) << stratum_names[s];
    for (std::size_t b = 0; b < per_ratio.size(); ++b)
        EXPECT_GE(per_ratio[b], 100u) << "L/D from " << ratio_edges[b];
    EXPECT_LT(smallest_ratio, 0.12);
    EXPECT_GT(largest_ratio, 5.0);
}

// ---------------------------------------------------------------------------------------------
// A known disagreement, kept apart from the sampled families. Two stacked disks (L/D 0.24 and 0.12)
// whose axes are 5.8 mrad apart, pressed 44 % of the thinner one's length together: collide()
// reports the face normal of i with 1.0531585 mm, but f is 4.1e-9 m (3.9e-6 of the depth) lower 2.2
// mrad from it, at a smooth rim-against-rim minimum (rim -a_i of i against rim +a_j of j, whose
// circles are nearly coaxial). Any value of f bounds the depth from above, so the reference's lower
// value is a proof that collide's depth is not the minimum, whether or not the reference's own
// search is global. It turned up once in a scan of 20,000 stacked-disk pairs pushed 0 ... 75 %
// deep; scans of 160,000 pairs of all families at 5 ... 50 % and 120,000 (stacked disks, nearly
// parallel, edge on edge) at 5 ... 75 % found no other. Around this pose it persists over a patch a
// few micrometres wide.
TEST(DeepOverlapKnownLimitation, NearlyCoaxialStackedDisksRimMinimumIsBounded) {
    const CylinderPair pair{
        {0.0080282323440344638, 0.0038788246148139657},
        {{-0.043360160659905528, 0.039498344516525632, 0.016639684370462548},
         {-0.95783476853227123, -0.20684917039246653, 0.13500274859227049, 0.14676591828899083}},
        {0.01024770048940528, 0.0023806040119641559},
        {{-0.041225857490177417, 0.038558267666032743, 0.014601705247443844},
         {-0.95794102341935572, -0.20836658079950407, 0.13265836713485393, 0.14606204601235576}}};
    Outcome o;
    o.generated.pair = pair;
    o.ref = reference_of(pair);
    o.feature = testing::smallest_feature(pair);
    o.stratum = stratum_of(o.ref.normal, ref_i_of(pair).axis, ref_j_of(pair).axis);
    ASSERT_TRUE(o.ref.touching());
    // The reference's minimum is itself a value of f, and the independent search agrees with it.
    EXPECT_NEAR(clearance(pair, o.ref.normal), o.ref.signed_depth,
                depth_tolerance(o.ref.signed_depth));
    EXPECT_NEAR(independent_minimum(pair).value, o.ref.signed_depth,
                depth_tolerance(o.ref.signed_depth));
    // A known limitation, not yet fixed: three rim-rim critical points within 0.5 rad with slopes
    // ~1e-12 exhaust search_rim_branch's halving budget (rim_halving_budget = 96; 4000 resolves
    // them), and collide stops 4.1e-9 m (3.9e-6 of the depth) above the minimum, its normal
    // 0.127 degrees off. What holds here is the bound: never below the minimum, and within 1e-5 of
    // it. The exact tolerance of the main test applies again once the rim search resolves it.
    for (const bool swap : {false, true}) {
        const ContactGeometry g =
            swap ? collide(pair.cylinder_j, pair.pose_j, pair.cylinder_i, pair.pose_i)
                 : collide(pair.cylinder_i, pair.pose_i, pair.cylinder_j, pair.pose_j);
        ASSERT_TRUE(g.touching);
        EXPECT_GE(g.overlap, o.ref.signed_depth - depth_tolerance(o.ref.signed_depth)) << swap;
        EXPECT_LT(g.overlap - o.ref.signed_depth, 1e-5 * o.ref.signed_depth) << swap;
    }
}

}  // namespace
}  // namespace cylpack
