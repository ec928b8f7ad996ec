// An estimate of the simulated time at which a pour will settle, from the history of its windowed
// kinetic energy; for the progress line, never for a decision of the run.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace cylpack {

// One point of the history: simulated time (s) and the windowed mean kinetic energy per particle
// over m g d_p (Simulation::windowed_relative_kinetic_energy()), which the criterion compares.
struct EnergySample {
    double time = 0.0;
    double energy = 0.0;
};

// The settle criterion (Simulation::settled_now()): the windowed energy below threshold for
// hold_time seconds.
struct SettleCriterion {
    double threshold = 1e-5;
    double hold_time = 0.1;
};

struct SettleEstimate {
    bool known = false;  // false: too little history, or the energy is not decaying
    double settle_time = std::numeric_limits<double>::quiet_NaN();  // simulated s
    // The e-folding time of the energy's envelope (s) fitted over the history; NaN where the
    // energy is already below the threshold.
    double decay_time = std::numeric_limits<double>::quiet_NaN();
};

// The fit's history is split into this many equal spans of time, one envelope point each.
inline constexpr std::size_t settle_fit_bins = 6;

// The estimate from samples in increasing time, the last being now. When the energy is below the
// threshold since the start of the present spell, the run settles hold_time after that start.
// Otherwise the samples of the last fit_span seconds are split into settle_fit_bins equal spans
// of time; the largest energy in each (the envelope of an oscillating bed, whose criterion needs
// the peaks below the threshold, docs/settling.md) is fitted by least squares as
// ln E = a + b t, and where b < 0 the run settles at the crossing t* = (ln threshold - a) / b
// (no earlier than now) plus hold_time. For E = E0 exp(-t / tau) that is exactly
// tau ln(E0 / threshold) + hold_time.
inline SettleEstimate estimate_settle_time(std::span<const EnergySample> samples,
                                           const SettleCriterion& criterion, double fit_span) {
    SettleEstimate estimate;
    if (samples.empty() || !(criterion.threshold > 0.0) || !(fit_span > 0.0)) return estimate;
    const double now = samples.back().time;
    if (samples.back().energy < criterion.threshold) {
        std::size_t first_below = samples.size() - 1;
        while (first_below > 0 && samples[first_below - 1].energy < criterion.threshold)
            --first_below;
        estimate.known = true;
        estimate.settle_time = std::max(now, samples[first_below].time + criterion.hold_time);
        return estimate;
    }
    // The envelope: the peak of each bin of the last fit_span seconds.
    const double start = now - fit_span;
    if (samples.front().time > start + 0.5 * fit_span) return estimate;  // too short a history
    const double bin_width = fit_span / static_cast<double>(settle_fit_bins);
    std::vector<EnergySample> peaks(settle_fit_bins, EnergySample{0.0, -1.0});
    for (const EnergySample& s : samples) {
        if (s.time < start || !(s.energy > 0.0)) continue;
        const auto bin =
            std::min(settle_fit_bins - 1, static_cast<std::size_t>((s.time - start) / bin_width));
        if (s.energy > peaks[bin].energy) peaks[bin] = s;
    }
    double n = 0.0, sum_t = 0.0, sum_y = 0.0, sum_tt = 0.0, sum_ty = 0.0;
    for (const EnergySample& p : peaks) {
        if (p.energy <= 0.0) continue;
        // Times relative to now, so that the sums do not lose digits late in a run.
        const double t = p.time - now, y = std::log(p.energy);
        n += 1.0;
        sum_t += t;
        sum_y += y;
        sum_tt += t * t;
        sum_ty += t * y;
    }
    if (n < 3.0) return estimate;
    const double denominator = n * sum_tt - sum_t * sum_t;
    if (!(denominator > 0.0)) return estimate;
    const double slope = (n * sum_ty - sum_t * sum_y) / denominator;
    const double intercept = (sum_y - slope * sum_t) / n;
    if (!(slope < 0.0)) return estimate;
    const double crossing = (std::log(criterion.threshold) - intercept) / slope;  // from now
    estimate.known = true;
    estimate.decay_time = -1.0 / slope;
    estimate.settle_time = now + std::max(0.0, crossing) + criterion.hold_time;
    return estimate;
}

// One point of a run's progress in wall time: seconds since the start and steps done.
struct RateSample {
    double wall = 0.0;
    std::int64_t steps = 0;
};

// Steps per wall second over the last span seconds of samples (increasing wall time, the last
// being now): from the latest sample at least span before now, or the first, to now. The rate
// of a pour changes as its bed forms (more contacts a step) and as its machine gets busier, so
// that the mean since the start misjudges what is left; 0 when no wall time has passed.
inline double recent_step_rate(std::span<const RateSample> samples, double span) {
    if (samples.size() < 2) return 0.0;
    const RateSample& now = samples.back();
    std::size_t from = 0;
    for (std::size_t k = 0; k + 1 < samples.size(); ++k)
        if (samples[k].wall <= now.wall - span) from = k;
    const double wall = now.wall - samples[from].wall;
    return wall > 0.0 ? static_cast<double>(now.steps - samples[from].steps) / wall : 0.0;
}

}  // namespace cylpack
