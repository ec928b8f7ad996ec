// Tests of the settle-time estimate of the progress line (engine/settle_estimate.hpp) on
// synthetic kinetic-energy histories whose crossing of the threshold is known in closed form.
#include "engine/settle_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using cylpack::EnergySample;
using cylpack::estimate_settle_time;
using cylpack::SettleCriterion;

// energy(t) sampled every dt from t0 to t1.
template <class Energy>
std::vector<EnergySample> history(Energy energy, double t0, double t1, double dt) {
    std::vector<EnergySample> samples;
    for (int k = 0; t0 + k * dt <= t1 + 1e-12; ++k)
        samples.push_back({t0 + k * dt, energy(t0 + k * dt)});
    return samples;
}

// E = E0 exp(-t / tau) crosses the threshold at t* = tau ln(E0 / threshold); the run then settles
// hold_time later. The estimate must hit it to round-off, from any point of the decay.
TEST(SettleEstimate, ExponentialDecayHitsTheAnalyticCrossing) {
    const SettleCriterion criterion{1e-5, 0.1};
    for (const double tau : {0.05, 0.235, 1.0}) {
        const double e0 = 3e-3;
        const double crossing = tau * std::log(e0 / criterion.threshold);
        const double fit_span = 0.25 * crossing;
        for (const double now : {0.3 * crossing, 0.9 * crossing}) {
            const auto samples =
                history([&](double t) { return e0 * std::exp(-t / tau); }, 0.0, now, 1e-4);
            const auto estimate = estimate_settle_time(samples, criterion, fit_span);
            ASSERT_TRUE(estimate.known) << tau << " " << now;
            EXPECT_NEAR(estimate.settle_time, crossing + criterion.hold_time, 1e-9 * crossing)
                << tau << " " << now;
            EXPECT_NEAR(estimate.decay_time, tau, 1e-9 * tau);
        }
    }
}

// A bed breathing in its lowest mode (docs/settling.md): E = E0 exp(-t / tau) cos^2(omega t),
// whose peaks, not its mean, must fall below the threshold. The envelope's crossing is
// tau ln(E0 / threshold); the peaks found in bins of the history lie within a bin of the
// envelope, so the estimate is within a period of it, and after the crossing of the mean,
// tau ln(E0 / (2 threshold)), which a fit of ln E itself would come near.
TEST(SettleEstimate, OscillatingDecayFollowsItsEnvelope) {
    const SettleCriterion criterion{1e-5, 0.1};
    const double tau = 0.235, e0 = 3e-3, period = 0.072;
    const double omega = 2.0 * std::numbers::pi / period;
    const double envelope_crossing = tau * std::log(e0 / criterion.threshold);
    const auto samples = history(
        [&](double t) { return e0 * std::exp(-t / tau) * std::pow(std::cos(omega * t), 2); }, 0.0,
        0.6, 1e-4);
    const auto estimate = estimate_settle_time(samples, criterion, 0.3);
    ASSERT_TRUE(estimate.known);
    EXPECT_NEAR(estimate.settle_time, envelope_crossing + criterion.hold_time, period);
    EXPECT_GT(estimate.settle_time, tau * std::log(e0 / (2.0 * criterion.threshold)) +
                                        criterion.hold_time + 0.5 * tau * std::log(2.0));
    EXPECT_NEAR(estimate.decay_time, tau, 0.1 * tau);
}

// Below the threshold since t_b: settled at t_b + hold_time, whatever came before.
TEST(SettleEstimate, BelowTheThresholdSettlesAfterTheHold) {
    const SettleCriterion criterion{1e-5, 0.1};
    const auto samples = history([](double t) { return t < 0.5 ? 1e-3 : 1e-6; }, 0.0, 0.55, 1e-3);
    const auto estimate = estimate_settle_time(samples, criterion, 0.3);
    ASSERT_TRUE(estimate.known);
    EXPECT_NEAR(estimate.settle_time, 0.5 + criterion.hold_time, 1.01e-3);  // one sample
}

// A rising or flat energy (particles still falling) and a too short history give no estimate.
TEST(SettleEstimate, NoEstimateWithoutDecay) {
    const SettleCriterion criterion{1e-5, 0.1};
    EXPECT_FALSE(
        estimate_settle_time(history([](double t) { return 1e-3 * (1.0 + t); }, 0.0, 1.0, 1e-3),
                             criterion, 0.3)
            .known);
    EXPECT_FALSE(
        estimate_settle_time(history([](double) { return 1e-3; }, 0.0, 1.0, 1e-3), criterion, 0.3)
            .known);
    EXPECT_FALSE(estimate_settle_time(
                     history([](double t) { return std::exp(-t); }, 0.0, 0.1, 1e-3), criterion, 0.3)
                     .known);
    EXPECT_FALSE(estimate_settle_time({}, criterion, 0.3).known);
}

// Past the envelope's crossing but with the last sample still above the threshold: no earlier
// than now plus the hold.
TEST(SettleEstimate, NeverBeforeNowPlusTheHold) {
    const SettleCriterion criterion{1e-5, 0.1};
    // Decays fast to far below, then one last sample above the threshold.
    auto samples = history([](double t) { return 1e-2 * std::exp(-t / 0.02); }, 0.0, 0.4, 1e-3);
    samples.back().energy = 2e-5;
    const auto estimate = estimate_settle_time(samples, criterion, 0.3);
    ASSERT_TRUE(estimate.known);
    EXPECT_GE(estimate.settle_time, 0.4 + criterion.hold_time - 1e-12);
}

// The rate over the last span: a run at 100 steps/s for 100 s, then 10 steps/s for 100 s, is at
// 10 steps/s over its last minute (its mean since the start: 55).
TEST(RecentStepRate, FollowsTheLastSpanNotTheMean) {
    std::vector<cylpack::RateSample> samples;
    std::int64_t steps = 0;
    for (int second = 0; second <= 200; ++second) {
        samples.push_back({static_cast<double>(second), steps});
        steps += second < 100 ? 100 : 10;
    }
    EXPECT_DOUBLE_EQ(cylpack::recent_step_rate(samples, 60.0), 10.0);
    // A history shorter than the span: the rate since its first point.
    const std::vector<cylpack::RateSample> short_history{{0.0, 0}, {10.0, 500}, {20.0, 1500}};
    EXPECT_DOUBLE_EQ(cylpack::recent_step_rate(short_history, 60.0), 75.0);
    samples.resize(1);  // one point: no time has passed
    EXPECT_EQ(cylpack::recent_step_rate(samples, 60.0), 0.0);
}

}  // namespace
