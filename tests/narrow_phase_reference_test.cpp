// Narrow phase against independent truth: FCL yes/no and a support-function depth/normal reference.
//
// 8 families x 12,500 = 100,000 pairs near contact (tests/support/pair_families.hpp). All of them
// go through FCL (yes/no, and distance where separated), the support-function reference and
// collide(): about 25 s of CPU for the whole binary, 2-3 s per family. The reference itself is
// checked against closed forms and against FCL first, so that a failure of the collide comparisons
// points at the narrow phase, not at the references.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "support/fcl_reference.hpp"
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
using testing::FclVerdict;
using testing::GeneratedPair;
using testing::PairFamily;

constexpr double pi = std::numbers::pi;
constexpr double volume_diameter = 0.01;  // d_p, m
constexpr std::size_t pairs_per_family = 12'500;
constexpr std::uint64_t family_seed = 0x5eed'c71f'2026ULL;
// Disagreements on yes/no are excused only this close to tangency (|reference signed depth|).
constexpr double tangency_band = 1e-9 * volume_diameter;
constexpr double depth_relative_tolerance = 0.02;
constexpr double normal_tolerance = 1.0 * pi / 180.0;
constexpr double small_overlap_fraction = 0.05;  // of min(R_i, L_i, R_j, L_j)

RefCylinder ref_i_of(const testing::CylinderPair& p) {
    return reference::make_ref_cylinder(p.pose_i.position, p.pose_i.orientation,
                                        p.cylinder_i.radius, p.cylinder_i.length);
}
RefCylinder ref_j_of(const testing::CylinderPair& p) {
    return reference::make_ref_cylinder(p.pose_j.position, p.pose_j.orientation,
                                        p.cylinder_j.radius, p.cylinder_j.length);
}

ReferenceContact reference_of(const testing::CylinderPair& p) {
    // Other minima within 2% of the depth count as equally right normals (depth tolerance).
    return reference::reference_contact(ref_i_of(p), ref_j_of(p),
                                        {tangency_band, depth_relative_tolerance});
}

// The pair as one row of `cylpack contact` input, to replay a failure.
std::string pose_row(const GeneratedPair& g) {
    return testing::contact_input_row(g.index, g.pair);
}

std::string vec_text(Vec3 v) {
    char text[128];
    std::snprintf(text, sizeof text, "(%.9f, %.9f, %.9f)", v.x, v.y, v.z);
    return text;
}

struct Outcome {
    GeneratedPair generated;
    testing::FclPairResult fcl;
    ReferenceContact ref;
    ContactGeometry narrow;
    ContactGeometry hinted;  // collide() with the hint left by a call one small step before
    bool hint_used = false;  // that hint was kept: it proved the separation by itself
};

struct FamilyData {
    std::vector<Outcome> outcomes;
    std::size_t fcl_unknown = 0;
    std::size_t fcl_child_deaths = 0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

FamilyData compute_family(PairFamily family) {
    FamilyData d;
    const std::string name(testing::family_name(family));
    auto start = std::chrono::steady_clock::now();
    const std::vector<GeneratedPair> generated =
        testing::generate_pairs(family, pairs_per_family, family_seed, volume_diameter);
    std::vector<testing::CylinderPair> plain;
    plain.reserve(generated.size());
    for (const auto& g : generated) plain.push_back(g.pair);
    const double generation_s = seconds_since(start);

    start = std::chrono::steady_clock::now();
    const testing::FclReport fcl = testing::fcl_evaluate(plain);
    d.fcl_unknown = fcl.unknown_count;
    d.fcl_child_deaths = fcl.child_deaths;
    const double fcl_s = seconds_since(start);

    start = std::chrono::steady_clock::now();
    d.outcomes.resize(generated.size());
    const auto n = static_cast<long>(generated.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (long k = 0; k < n; ++k) {
        const auto u = static_cast<std::size_t>(k);
        Outcome& o = d.outcomes[u];
        o.generated = generated[u];
        o.fcl = fcl.results[u];
        o.ref = reference_of(generated[u].pair);
        const auto& p = generated[u].pair;
        o.narrow = collide(p.cylinder_i, p.pose_i, p.cylinder_j, p.pose_j);
        // As the engine calls it: j one small step further out along the shift (a DEM step
        // moves a particle ~1e-6 of its size), then the pair itself with the hint that left.
        const double size = p.cylinder_i.radius + p.cylinder_i.length;
        Pose before = p.pose_j;
        before.position = before.position + (1e-5 * size) * generated[u].shift_direction;
        SeparationHint hint;
        collide(p.cylinder_i, p.pose_i, p.cylinder_j, before, hint);
        const SeparationHint left = hint;
        o.hinted = collide(p.cylinder_i, p.pose_i, p.cylinder_j, p.pose_j, hint);
        o.hint_used = (left.x != 0.0f || left.y != 0.0f || left.z != 0.0f) && left.x == hint.x &&
                      left.y == hint.y && left.z == hint.z;
    }
    std::printf(
        "[%s] %zu pairs: generated in %.1f s, FCL in %.1f s (%zu unknown, %zu child "
        "deaths), reference and collide in %.1f s (wall)\n",
        name.c_str(), generated.size(), generation_s, fcl_s, fcl.unknown_count, fcl.child_deaths,
        seconds_since(start));
    return d;
}

// Each family is computed once per process, on first use: ctest runs every test in a process of
// its own, so a test pays only for its family.
const FamilyData& family_data(PairFamily family) {
    constexpr std::size_t count = testing::all_pair_families.size();
    static std::array<std::once_flag, count> once;
    static std::array<FamilyData, count> data;
    const auto k = static_cast<std::size_t>(family);
    std::call_once(once[k], [&] { data[k] = compute_family(family); });
    return data[k];
}

// ---------------------------------------------------------------------------------------------
// The reference against closed forms.

Quat quat_to(Vec3 axis) {
    return quat_from_z_to(normalized(axis));
}

RefCylinder make(Vec3 centre, Vec3 axis, double radius, double length) {
    return reference::make_ref_cylinder(centre, quat_to(axis), radius, length);
}

// Asserts depth and normal, and that the reference minimum never exceeds f at the true normal.
void expect_reference(const RefCylinder& i, const RefCylinder& j, double depth, Vec3 normal,
                      const char* label) {
    const ReferenceContact r = reference::reference_contact(i, j);
    const double f_true = reference::clearance_along(i, j, normal);
    EXPECT_NEAR(f_true, depth, 1e-14) << label << ": closed form and f(true normal) differ";
    EXPECT_LE(r.signed_depth, f_true + 1e-15) << label;
    EXPECT_NEAR(r.signed_depth, depth, 1e-13) << label;
    EXPECT_LT(reference::angle_between(r.normal, normal), 1e-6)
        << label << " normal " << vec_text(r.normal);
    // Swapping the bodies keeps the depth and flips the normal.
    const ReferenceContact swapped = reference::reference_contact(j, i);
    EXPECT_NEAR(swapped.signed_depth, depth, 1e-13) << label << " swapped";
    EXPECT_LT(reference::angle_between(swapped.normal, -normal), 1e-6) << label << " swapped";
}

TEST(SupportReference, StackedDisksOverlapAxially) {
    const Vec3 z{0, 0, 1};
    for (double gap : {-2e-4, -1e-6, -1e-11, 3e-5}) {
        const RefCylinder i = make({0.01, -0.02, 0.003}, z, 0.01, 0.002);
        const RefCylinder j =
            make({0.01 + 0.001, -0.02 - 0.002, 0.003 + 0.0025 + gap}, z, 0.012, 0.003);
        expect_reference(i, j, -gap, z, "coaxial-ish stack");
    }
    // A tilted stack: j's axis along a general direction, offset within the faces.
    const Vec3 a = normalized(Vec3{0.3, -0.5, 0.8});
    Vec3 side = normalized(cross(a, Vec3{1, 0, 0}));
    const RefCylinder i = make({0, 0, 0}, a, 0.01, 0.001);
    const RefCylinder j = make((0.0015 - 1e-5) * a + 0.004 * side, -a, 0.008, 0.002);
    expect_reference(i, j, 1e-5, a, "tilted stack");
}

TEST(SupportReference, ParallelRodsOverlapRadially) {
    const Vec3 a = normalized(Vec3{1, 2, 3});
    const Vec3 side = normalized(cross(a, Vec3{0, 0, 1}));
    for (double gap : {-3e-4, -1e-9, 2e-4}) {
        const RefCylinder i = make({0.1, 0.2, 0.3}, a, 0.002, 0.03);
        const double distance = 0.002 + 0.003 + gap;
        const RefCylinder j =
            make(Vec3{0.1, 0.2, 0.3} + distance * side + 0.004 * a, a, 0.003, 0.02);
        expect_reference(i, j, -gap, side, "parallel rods: R_i + R_j - distance");
    }
}

TEST(SupportReference, CrossedRodsOverlapAlongCommonNormal) {
    for (double angle : {pi / 2, pi / 3, 0.2}) {
        const Vec3 a_i{1, 0, 0};
        const Vec3 a_j{std::cos(angle), std::sin(angle), 0};
        const double depth = 1e-4;
        const RefCylinder i = make({0, 0, 0}, a_i, 0.002, 0.04);
        const RefCylinder j = make({0.001, -0.002, 0.002 + 0.0015 - depth}, a_j, 0.0015, 0.05);
        expect_reference(i, j, depth, {0, 0, 1}, "crossed rods: R_i + R_j - distance");
    }
}

TEST(SupportReference, EdgeIntoFace) {
    // j tilted by beta, its lowest rim point pushed into i's top face, well inside it:
    // depth = L_i/2 + h_j(a_i) - a_i.d.
    const Vec3 z{0, 0, 1};
    for (double beta : {0.3, 0.8, 1.2}) {
        const Vec3 a_j{std::sin(beta), 0, std::cos(beta)};
        const RefCylinder i = make({0, 0, 0}, z, 0.02, 0.01);
        RefCylinder j = make({0, 0, 0}, a_j, 0.004, 0.006);
        const double depth = 2e-5;
        const double h_j = reference::support_about_centre(j, z);
        j.centre = {0.002, 0.001, 0.005 + h_j - depth};
        expect_reference(i, j, 0.005 + h_j - j.centre.z, z, "edge into face");
    }
}

TEST(SupportReference, SeparatedGivesMinusTheDistance) {
    const Vec3 z{0, 0, 1};
    const RefCylinder i = make({0, 0, 0}, z, 0.005, 0.01);
    const RefCylinder j = make({0, 0, 0.005 + 0.004 + 0.003}, z, 0.006, 0.008);
    expect_reference(i, j, -0.003, z, "coaxial gap");
    // Rim against rim of two coaxial-parallel disks, offset diagonally: the nearest points are the
    // two rims; distance = |(rho - R_i - R_j, gap_z)|.
    const RefCylinder k = make({0.005 + 0.006 + 0.003, 0, 0.005 + 0.004 + 0.004}, z, 0.006, 0.008);
    const Vec3 n = normalized(Vec3{0.003, 0, 0.004});
    expect_reference(i, k, -0.005, n, "rim to rim gap");
}

TEST(SupportReference, InvariantUnderRigidMotion) {
    const RefCylinder i = make({0, 0, 0}, normalized(Vec3{0.2, 0.1, 1}), 0.004, 0.001);
    const RefCylinder j = make({0.003, 0.002, 0.003}, normalized(Vec3{1, -0.4, 0.3}), 0.002, 0.02);
    const ReferenceContact base = reference::reference_contact(i, j);
    const Quat turn = normalized(Quat{0.3, -0.5, 0.7, 0.1});
    const Vec3 shift{1.5, -2.0, 0.7};
    const auto move = [&](const RefCylinder& c) {
        return RefCylinder{rotate(turn, c.centre) + shift, rotate(turn, c.axis), c.radius,
                           c.length};
    };
    const ReferenceContact moved = reference::reference_contact(move(i), move(j));
    EXPECT_NEAR(moved.signed_depth, base.signed_depth, 1e-13);
    EXPECT_LT(reference::angle_between(moved.normal, rotate(turn, base.normal)), 1e-6);
}

TEST(SupportReference, TouchingDistanceMatchesClosedForms) {
    const Vec3 z{0, 0, 1};
    const RefCylinder i = make({0, 0, 0}, z, 0.005, 0.01);
    const RefCylinder j = make({0, 0, 0}, z, 0.006, 0.008);
    EXPECT_NEAR(reference::reference_touching_distance(i, j, z).distance, 0.009, 1e-14);
    EXPECT_NEAR(reference::reference_touching_distance(i, j, {1, 0, 0}).distance, 0.011, 1e-14);
    // Diagonal approach of parallel cylinders: whichever of the axial and radial limits binds.
    const Vec3 u = normalized(Vec3{1, 0, 1});
    EXPECT_NEAR(reference::reference_touching_distance(i, j, u).distance,
                std::min(0.009, 0.011) * std::numbers::sqrt2, 1e-14);
}

TEST(FclReference, AbortInChildMarksOnlyThatPairUnknown) {
    std::vector<testing::CylinderPair> pairs;
    for (std::size_t k = 0; k < 40; ++k)
        pairs.push_back(testing::generate_pair(PairFamily::generic, k, 7, volume_diameter).pair);
    testing::FclOptions options;
    options.batch_size = 16;
    options.simulate_abort_at = 21;
    const testing::FclReport report = testing::fcl_evaluate(pairs, options);
    EXPECT_EQ(report.child_deaths, 1u);
    EXPECT_EQ(report.unknown_count, 1u);
    ASSERT_EQ(report.results.size(), pairs.size());
    EXPECT_EQ(report.results[21].verdict, FclVerdict::unknown);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (k == 21) continue;
        const auto direct = testing::fcl_evaluate_in_process(pairs[k], options);
        EXPECT_EQ(report.results[k].verdict, direct.verdict) << k;
        EXPECT_EQ(report.results[k].distance, direct.distance) << k;
    }
}

// ---------------------------------------------------------------------------------------------
// Per family: generator sanity, reference vs FCL, collide vs both.

// Each check runs on the outcomes of one family and reports through EXPECTs; the checks are
// grouped into three tests per family (see below) so that ctest, which runs each test in its own
// process, computes every family only three times.
using Outcomes = std::vector<Outcome>;

void check_placement_is_tangent(const Outcomes& outcomes, const std::string& name) {
    SCOPED_TRACE("PlacementIsTangent");
    // Two different minimisations (the touching distance along a ray, and the depth) must agree
    // that the unshifted pose is exactly tangent.
    double worst = 0.0;
    std::size_t worst_index = 0;
    const std::size_t checked = 400;
    for (std::size_t k = 0; k < checked; ++k) {
        GeneratedPair g = outcomes[k].generated;
        g.pair.pose_j.position = g.tangent_position_j;
        const double depth = reference_of(g.pair).signed_depth;
        if (std::fabs(depth) > worst) worst = std::fabs(depth), worst_index = k;
    }
    std::printf("[%s] placement: worst |signed depth| at tangency %.3g d_p (pair %zu)\n",
                name.c_str(), worst / volume_diameter, worst_index);
    EXPECT_LE(worst, 0.1 * tangency_band) << pose_row(outcomes[worst_index].generated);
}

void check_overlaps_about_half(const Outcomes& outcomes, const std::string& name) {
    SCOPED_TRACE("OverlapsAboutHalf");
    std::size_t touching = 0;
    for (const Outcome& o : outcomes) touching += o.ref.touching();
    const double fraction = static_cast<double>(touching) / static_cast<double>(outcomes.size());
    std::printf("[%s] %zu pairs, %.1f%% overlapping per the reference\n", name.c_str(),
                outcomes.size(), 100.0 * fraction);
    EXPECT_GT(fraction, 0.35);
    EXPECT_LT(fraction, 0.65);
}

void check_fcl_answered_every_pair(const FamilyData& data, const std::string& name) {
    SCOPED_TRACE("FclAnsweredEveryPair");
    const Outcomes& outcomes = data.outcomes;
    std::size_t unknown = 0;
    for (const Outcome& o : outcomes) unknown += o.fcl.verdict == FclVerdict::unknown;
    std::printf("[%s] FCL unknown (child died): %zu; whole run: %zu unknown, %zu child deaths\n",
                name.c_str(), unknown, data.fcl_unknown, data.fcl_child_deaths);
    EXPECT_EQ(unknown, 0u);
}

void check_reference_agrees_with_fcl(const Outcomes& outcomes, const std::string& name) {
    SCOPED_TRACE("ReferenceAgreesWithFcl");
    std::size_t compared = 0, in_band = 0, ref_only = 0, fcl_only = 0;
    double worst_excess = 0.0;
    const Outcome* worst = nullptr;
    for (const Outcome& o : outcomes) {
        if (o.fcl.verdict == FclVerdict::unknown) continue;
        ++compared;
        const bool fcl_touching = o.fcl.verdict == FclVerdict::touching;
        if (fcl_touching == o.ref.touching()) continue;
        const double from_tangency = std::fabs(o.ref.signed_depth);
        if (from_tangency <= tangency_band) {
            ++in_band;
            continue;
        }
        (o.ref.touching() ? ref_only : fcl_only) += 1;
        if (from_tangency > worst_excess) worst_excess = from_tangency, worst = &o;
    }
    std::printf(
        "[%s] reference vs FCL: %zu compared, %zu disagree within the tangency band, "
        "%zu reference-only contacts, %zu FCL-only contacts\n",
        name.c_str(), compared, in_band, ref_only, fcl_only);
    EXPECT_EQ(ref_only + fcl_only, 0u)
        << "worst: reference signed depth " << worst_excess / volume_diameter << " d_p, pair "
        << (worst ? pose_row(worst->generated) : std::string());
}

void check_reference_distance_agrees_with_fcl(const Outcomes& outcomes, const std::string& name) {
    SCOPED_TRACE("ReferenceDistanceAgreesWithFcl");
    // FCL's libccd GJK distance is the length of a point of the Minkowski difference, so it bounds
    // the true distance from above; it stops when an iteration gains less than its tolerance,
    // which on curved bodies (parallel rims especially) can be far above the truth. So the test is
    // one-sided: the reference distance may not exceed FCL's. The spread is printed.
    double worst_above = 0.0, worst_below = 0.0;
    const Outcome* worst_case = nullptr;
    std::size_t compared = 0, within = 0;
    for (const Outcome& o : outcomes) {
        if (o.fcl.verdict != FclVerdict::separated || o.fcl.distance < 0.0) continue;
        if (o.ref.signed_depth >= -tangency_band) continue;
        ++compared;
        const double difference = -o.ref.signed_depth - o.fcl.distance;  // > 0: reference larger
        within += std::fabs(difference) <= 1e-6 * volume_diameter;
        if (difference > worst_above) worst_above = difference, worst_case = &o;
        worst_below = std::min(worst_below, difference);
    }
    std::printf(
        "[%s] distance vs FCL: %zu compared, %zu within 1e-6 d_p; reference at most "
        "%.3g d_p above and %.3g d_p below FCL\n",
        name.c_str(), compared, within, worst_above / volume_diameter,
        -worst_below / volume_diameter);
    EXPECT_GT(compared, 0u);
    EXPECT_LE(worst_above, tangency_band)
        << (worst_case ? pose_row(worst_case->generated) : std::string());
}

void check_collide_agrees_with_fcl(const Outcomes& outcomes, const std::string& name) {
    SCOPED_TRACE("CollideAgreesWithFcl");
    std::size_t compared = 0, in_band = 0, missed = 0, spurious = 0;
    std::vector<const Outcome*> failures;
    for (const Outcome& o : outcomes) {
        if (o.fcl.verdict == FclVerdict::unknown) continue;
        ++compared;
        const bool fcl_touching = o.fcl.verdict == FclVerdict::touching;
        if (fcl_touching == o.narrow.touching) continue;
        if (std::fabs(o.ref.signed_depth) <= tangency_band) {
            ++in_band;
            continue;
        }
        (fcl_touching ? missed : spurious) += 1;
        failures.push_back(&o);
    }
    std::printf(
        "[%s] collide vs FCL: %zu compared, %zu disagree within the tangency band, "
        "%zu missed overlaps, %zu spurious contacts\n",
        name.c_str(), compared, in_band, missed, spurious);
    // Worst first: the disagreements farthest from tangency.
    std::sort(failures.begin(), failures.end(), [](const Outcome* a, const Outcome* b) {
        return std::fabs(a->ref.signed_depth) > std::fabs(b->ref.signed_depth);
    });
    for (std::size_t k = 0; k < std::min<std::size_t>(5, failures.size()); ++k) {
        const Outcome& o = *failures[k];
        std::printf("  [%s] %s: reference signed depth %.4g d_p, FCL %s, collide %s\n    %s\n",
                    name.c_str(), o.narrow.touching ? "spurious" : "missed",
                    o.ref.signed_depth / volume_diameter,
                    o.fcl.verdict == FclVerdict::touching ? "touching" : "separated",
                    o.narrow.touching ? "touching" : "separated", pose_row(o.generated).c_str());
    }
    EXPECT_EQ(missed, 0u);
    EXPECT_EQ(spurious, 0u);
}

struct DepthCase {
    const Outcome* outcome = nullptr;
    double depth_error = 0.0;   // |collide - reference| / allowed
    double normal_error = 0.0;  // rad, to the nearest acceptable reference normal
};

void check_collide_depth_and_normal_match_reference(const Outcomes& outcomes,
                                                    const std::string& name) {
    SCOPED_TRACE("CollideDepthAndNormalMatchReference");
    std::size_t eligible = 0, compared = 0, depth_failures = 0, normal_failures = 0, ambiguous = 0,
                via_alternative = 0, flat = 0;
    std::vector<DepthCase> cases;
    for (const Outcome& o : outcomes) {
        const double limit = small_overlap_fraction * testing::smallest_feature(o.generated.pair);
        if (o.fcl.verdict != FclVerdict::touching || !o.ref.touching() ||
            o.ref.signed_depth >= limit)
            continue;
        ++eligible;
        if (!o.narrow.touching) continue;  // counted by CollideAgreesWithFcl
        ++compared;
        DepthCase c{&o};
        const double allowed = depth_relative_tolerance * o.ref.signed_depth + tangency_band;
        c.depth_error = std::fabs(o.narrow.overlap - o.ref.signed_depth) / allowed;
        // The normal is checked where the overlap is clear of tangency, against the reference
        // normal or any other equally deep local minimum.
        if (o.ref.signed_depth > tangency_band) {
            c.normal_error = reference::angle_between(o.narrow.normal, o.ref.normal);
            const bool off_best = c.normal_error > normal_tolerance;
            for (const Vec3& alt : o.ref.alternative_normals)
                c.normal_error =
                    std::min(c.normal_error, reference::angle_between(o.narrow.normal, alt));
            ambiguous += !o.ref.alternative_normals.empty();
            via_alternative += off_best && c.normal_error <= normal_tolerance;
            // Where f is nearly flat around its minimum (rims touching with nearly parallel
            // tangents: the Minkowski sum has a tiny radius of curvature there), a normal
            // along which j clears i with at most 0.1% more push than the depth is as right
            // as the reference's; such cases are counted, not failed.
            if (c.normal_error > normal_tolerance) {
                const double f = reference::clearance_along(ref_i_of(o.generated.pair),
                                                            ref_j_of(o.generated.pair),
                                                            normalized(o.narrow.normal));
                if (f - o.ref.signed_depth <= 1e-3 * o.ref.signed_depth + 1e-3 * tangency_band) {
                    ++flat;
                    c.normal_error = 0.0;
                }
            }
        }
        depth_failures += c.depth_error > 1.0;
        normal_failures += c.normal_error > normal_tolerance;
        cases.push_back(c);
    }
    std::printf(
        "[%s] depth/normal: %zu eligible (both touching, depth < 5%% of the smallest "
        "feature), %zu compared, %zu with several equally deep minima (%zu collide normals "
        "matched another one), %zu normals > 1 deg off but in a flat minimum, %zu depth "
        "failures, %zu normal failures\n",
        name.c_str(), eligible, compared, ambiguous, via_alternative, flat, depth_failures,
        normal_failures);
    const auto print_worst = [&](const char* what, auto key) {
        std::sort(cases.begin(), cases.end(),
                  [&](const DepthCase& a, const DepthCase& b) { return key(a) > key(b); });
        for (std::size_t k = 0; k < std::min<std::size_t>(3, cases.size()); ++k) {
            const Outcome& o = *cases[k].outcome;
            std::printf(
                "  [%s] worst %s: depth collide %.6g vs reference %.6g d_p (%.3g of "
                "allowed), normal %.3g deg off, scenario %s\n    collide n %s, "
                "reference n %s\n    %s\n",
                name.c_str(), what, o.narrow.overlap / volume_diameter,
                o.ref.signed_depth / volume_diameter, cases[k].depth_error,
                cases[k].normal_error * 180.0 / pi,
                std::string(scenario_name(o.narrow.scenario)).c_str(),
                vec_text(o.narrow.normal).c_str(), vec_text(o.ref.normal).c_str(),
                pose_row(o.generated).c_str());
        }
    };
    print_worst("depth", [](const DepthCase& c) { return c.depth_error; });
    print_worst("normal", [](const DepthCase& c) { return c.normal_error; });
    EXPECT_GT(compared, 0u) << "no pair where collide reports a small overlap";
    EXPECT_EQ(depth_failures, 0u);
    EXPECT_EQ(normal_failures, 0u);
}

void check_reference_is_minimal_at_collide_normals(const Outcomes& outcomes,
                                                   const std::string& name) {
    SCOPED_TRACE("ReferenceIsMinimalAtCollideNormals");
    // f at any direction bounds the true depth from above, so a collide normal along which f is
    // below the reference's minimum would prove the reference missed the minimum.
    std::size_t probed = 0, beaten = 0;
    const Outcome* worst = nullptr;
    double worst_gap = 0.0;
    for (const Outcome& o : outcomes) {
        if (!o.narrow.touching || norm(o.narrow.normal) < 0.5) continue;
        ++probed;
        const double f = reference::clearance_along(
            ref_i_of(o.generated.pair), ref_j_of(o.generated.pair), normalized(o.narrow.normal));
        const double gap = o.ref.signed_depth - f;
        // The reference's own precision: ~1e-14 m, and ~1e-8 relative where the minimum sits
        // within 1e-4 rad of a cone point; both far below the 2% depth tolerance.
        if (gap > 1e-3 * tangency_band + 1e-6 * std::fabs(o.ref.signed_depth)) {
            ++beaten;
            if (gap > worst_gap) worst_gap = gap, worst = &o;
        }
    }
    std::printf(
        "[%s] reference minimality: %zu collide normals probed, %zu below the "
        "reference minimum\n",
        name.c_str(), probed, beaten);
    EXPECT_EQ(beaten, 0u) << "by " << worst_gap / volume_diameter
                          << " d_p: " << (worst ? pose_row(worst->generated) : std::string());
}

class NarrowPhaseFamily : public ::testing::TestWithParam<PairFamily> {
  protected:
    const FamilyData& data() const { return family_data(GetParam()); }
    std::string name() const { return std::string(testing::family_name(GetParam())); }
};

// The generator and the two independent references (FCL, support functions) agree with each
// other: this must pass whatever state collide() is in.
TEST_P(NarrowPhaseFamily, ReferencesAgree) {
    check_placement_is_tangent(data().outcomes, name());
    check_overlaps_about_half(data().outcomes, name());
    check_fcl_answered_every_pair(data(), name());
    check_reference_agrees_with_fcl(data().outcomes, name());
    check_reference_distance_agrees_with_fcl(data().outcomes, name());
}

// collide() yes/no against FCL, outside the tangency band.
TEST_P(NarrowPhaseFamily, CollideAgreesWithFcl) {
    check_collide_agrees_with_fcl(data().outcomes, name());
}

// collide() depth and normal against the support-function reference, for small overlaps; and the
// reference may never lie above f at collide's normal (a check of the reference).
TEST_P(NarrowPhaseFamily, CollideDepthAndNormalMatchReference) {
    check_collide_depth_and_normal_match_reference(data().outcomes, name());
    check_reference_is_minimal_at_collide_normals(data().outcomes, name());
}

// The separation hint of the engine's temporal coherence only short-cuts a proof of separation:
// with it, collide() gives the same bits as without, and it does short-cut some pairs.
TEST_P(NarrowPhaseFamily, SeparationHintNeverChangesTheResult) {
    std::size_t differing = 0, used = 0;
    for (const Outcome& o : data().outcomes) {
        used += o.hint_used ? 1 : 0;
        const ContactGeometry& a = o.narrow;
        const ContactGeometry& b = o.hinted;
        const bool same = a.touching == b.touching && a.scenario == b.scenario &&
                          std::memcmp(&a.overlap, &b.overlap, sizeof a.overlap) == 0 &&
                          std::memcmp(&a.normal, &b.normal, sizeof a.normal) == 0 &&
                          std::memcmp(&a.point, &b.point, sizeof a.point) == 0;
        if (!same && differing++ < 5)
            ADD_FAILURE() << name() << " pair " << o.generated.index << ": touching " << a.touching
                          << " vs " << b.touching << ", overlap " << a.overlap << " vs "
                          << b.overlap;
    }
    EXPECT_EQ(differing, 0u) << name();
    EXPECT_GT(used, 0u) << name();
    std::printf("[%s] separation hint proved %zu of %zu pairs separated by itself\n",
                name().c_str(), used, data().outcomes.size());
}

INSTANTIATE_TEST_SUITE_P(Families, NarrowPhaseFamily,
                         ::testing::ValuesIn(testing::all_pair_families),
                         [](const ::testing::TestParamInfo<PairFamily>& param_info) {
                             return std::string(testing::family_name(param_info.param));
                         });

}  // namespace
}  // namespace cylpack
