// Local non-viscous damping (model/local_damping.hpp): the component rule by hand, and the
// amplitude loss of a linear oscillator against its closed form.
#include "model/local_damping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace cylpack {
namespace {

TEST(LocalDamping, EachComponentLosesAlphaOfItsMagnitudeAgainstItsVelocity) {
    // Hand values: f - alpha |f| sign(v).
    EXPECT_DOUBLE_EQ(locally_damped(2.0, 1.0, 0.25), 1.5);    // pushing along the motion
    EXPECT_DOUBLE_EQ(locally_damped(-2.0, 1.0, 0.25), -2.5);  // braking it
    EXPECT_DOUBLE_EQ(locally_damped(2.0, -3.0, 0.25), 2.5);
    EXPECT_DOUBLE_EQ(locally_damped(-2.0, -3.0, 0.25), -1.5);
    EXPECT_DOUBLE_EQ(locally_damped(-2.0, 0.0, 0.25), -2.0);  // at rest: untouched
    EXPECT_DOUBLE_EQ(locally_damped(0.0, 5.0, 0.25), 0.0);    // balanced: untouched
    const Vec3 f = locally_damped(Vec3{1.0, -4.0, 8.0}, Vec3{-1.0, -1.0, 0.0}, 0.5);
    EXPECT_DOUBLE_EQ(f.x, 1.5);
    EXPECT_DOUBLE_EQ(f.y, -2.0);
    EXPECT_DOUBLE_EQ(f.z, 8.0);
}

// m x'' = locally_damped(-k x, x'), from rest at x = A. Energy balance of one half swing:
// towards x = 0 the force is -k x (1 - alpha) (the potential released is (1 - alpha) k A^2 / 2),
// away from it -k x (1 + alpha) (the kinetic energy is stored as (1 + alpha) k A'^2 / 2), so
// A' / A = sqrt((1 - alpha) / (1 + alpha)) at every half swing, and the half period is
// (pi / 2) sqrt(m / k) (1 / sqrt(1 - alpha) + 1 / sqrt(1 + alpha)). Integrated here with
// velocity Verlet, the sign taken from the half-step velocity as the engine does, at 20,000
// steps per period; the turning points are found as sign changes of the velocity.
TEST(LocalDamping, LinearOscillatorLosesTheClosedFormAmplitudePerHalfSwing) {
    const double m = 0.002, k = 50.0, amplitude = 1e-3;
    const double omega = std::sqrt(k / m);
    const double dt = 2.0 * std::numbers::pi / omega / 20000.0;
    for (const double alpha : {0.1, 0.3, 0.7}) {
        double x = amplitude, v = 0.0;
        double f = locally_damped(-k * x, v, alpha);
        std::vector<double> turning{std::abs(x)}, turning_time{0.0};
        double last_v = 0.0;
        for (int step = 1; step <= 200000 && turning.size() < 5; ++step) {
            const double v_half = v + 0.5 * dt * f / m;
            x += dt * v_half;
            f = locally_damped(-k * x, v_half, alpha);
            v = v_half + 0.5 * dt * f / m;
            if (step > 1 && ((last_v < 0.0 && v >= 0.0) || (last_v > 0.0 && v <= 0.0))) {
                turning.push_back(std::abs(x));
                turning_time.push_back(step * dt);
            }
            last_v = v;
        }
        ASSERT_EQ(turning.size(), 5u) << "alpha " << alpha;
        const double ratio = std::sqrt((1.0 - alpha) / (1.0 + alpha));
        const double half_period = 0.5 * std::numbers::pi / omega *
                                   (1.0 / std::sqrt(1.0 - alpha) + 1.0 / std::sqrt(1.0 + alpha));
        for (std::size_t n = 1; n < turning.size(); ++n) {
            EXPECT_NEAR(turning[n] / turning[n - 1], ratio, 2e-3)
                << "alpha " << alpha << " n " << n;
            EXPECT_NEAR(turning_time[n] - turning_time[n - 1], half_period, 2e-3 * half_period)
                << "alpha " << alpha << " n " << n;
        }
    }
}

}  // namespace
}  // namespace cylpack
