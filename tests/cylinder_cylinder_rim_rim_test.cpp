// The rim-rim search's normal-cone test (contact/cylinder_cylinder/rim_rim.hpp,
// rim_crossing_possible): by hand, and against dense sampling of a rim circle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder/rim_rim.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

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

}  // namespace
}  // namespace cylpack
