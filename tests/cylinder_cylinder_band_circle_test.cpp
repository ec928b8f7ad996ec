// The band circles (contact/cylinder_cylinder/band_circle.hpp): the closed-form minimum against
// dense sampling of f on the same great circle, the sampled search and the proven lower bound.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contact/cylinder_cylinder/band_circle.hpp"
#include "support/cylinder_pair_checks.hpp"

namespace cylpack {
namespace {

constexpr double pi = std::numbers::pi;

using testing::directional;
using testing::make_pose;

// The closed-form band-circle minimum (detail::solve_band_circle) against dense sampling of f on
// the same great circle and against the sampled search it replaced: never above either (it is
// the minimum), an f value at a normal on the circle, and not below the proven lower bound.
// (Dense sampling can stay well above it: next to the other body's face normal, with its axis
// nearly in the plane, f has a valley narrower than any fixed spacing.)
TEST(CylinderCylinderDetail, ClosedFormBandCircleMinimumMatchesDenseSampling) {
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto random_unit = [&] { return normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)}); };
    int solved = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Cylinder ci{0.2 + uniform(rng), 0.1 + 2.0 * uniform(rng)};
        const Cylinder cj{0.2 + uniform(rng), 0.1 + 2.0 * uniform(rng)};
        Vec3 a_i = random_unit(), a_j = random_unit();
        if (trial % 4 == 1) a_j = a_i;                                    // parallel
        if (trial % 4 == 2) a_j = normalized(cross(a_i, random_unit()));  // perpendicular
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
            lowest = std::fmin(
                lowest, directional(ci, make_pose({0, 0, 0}, a_i), cj, make_pose(offset, a_j), n));
        }
        EXPECT_LE(best.value, lowest + 1e-12 * size) << trial;
        EXPECT_NEAR(
            best.value,
            directional(ci, make_pose({0, 0, 0}, a_i), cj, make_pose(offset, a_j), best.normal),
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

}  // namespace
}  // namespace cylpack
