// The translation of a Config into the engine's settings (simulation_config.hpp).
#include "io/simulation_config.hpp"

#include <cmath>
#include <cstdio>

#include "model/gravity.hpp"

namespace cylpack {
namespace {

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

// The deepest impact the run should expect, beside the step it chose: with the soft Table 2
// material a fall from the top of the box goes deep, and run.overlap_limit must allow it.
std::string impact_overlap_note(const TimeStepEstimate& e, const Cylinder& shape,
                                double overlap_limit) {
    const double relative = e.wall_impact_overlap / smallest_dimension(shape);
    return format(
        "; an undamped Hertz impact on the floor at %.3g m/s overlaps %.3e m = %.2f of "
        "the smallest particle dimension (run.overlap_limit = %.2f%s)",
        e.impact_velocity, e.wall_impact_overlap, relative, overlap_limit,
        relative > overlap_limit ? ": expect the run to stop; insert lower or raise it" : "");
}

}  // namespace

Material material_of(const Config& config) {
    Material material;
    material.youngs_modulus = config.material.youngs_modulus;
    material.poisson_ratio = config.material.poisson_ratio;
    material.density = config.particles.density;
    material.sliding_friction = config.material.sliding_friction;
    material.rolling_friction = config.material.rolling_friction;
    material.normal_damping = config.material.normal_damping;
    material.tangential_damping = config.material.tangential_damping;
    return material;
}

TimeStepChoice choose_time_step(const Config& config) {
    TimeStepChoice choice;
    const Cylinder shape = particle_shape(config.particles);
    // The fastest impact: a fall from the top of the box onto the floor, plus insertion speed.
    const double impact_speed =
        std::sqrt(2.0 * standard_gravity * config.box.height) + config.insertion.initial_speed;
    choice.estimate = estimate_time_step(shape, material_of(config), impact_speed);
    const TimeStepEstimate& e = choice.estimate;
    if (config.run.time_step == 0.0) {
        choice.time_step = e.recommended_time_step;
        const bool rayleigh_binds =
            rayleigh_fraction * e.rayleigh_time <= hertz_fraction * e.hertz_contact_time;
        choice.reason = format(
            "automatic: %.3e s = %.2g x %s (Rayleigh time %.3e s for feature %.3e m; Hertz contact "
            "time %.3e s at impact speed %.3g m/s = sqrt(2 g box.height) + "
            "insertion.initial_speed)",
            choice.time_step, rayleigh_binds ? rayleigh_fraction : hertz_fraction,
            rayleigh_binds ? "Rayleigh time" : "Hertz contact time", e.rayleigh_time,
            e.feature_size, e.hertz_contact_time, e.impact_velocity);
        choice.reason += impact_overlap_note(e, shape, config.run.overlap_limit);
        return choice;
    }
    const TimeStepJudgement judgement = judge_time_step(config.run.time_step, e);
    if (judgement.verdict == TimeStepVerdict::unstable) {
        throw SetupError(std::string("run.time_step refused: ") + judgement.reason);
    }
    choice.time_step = config.run.time_step;
    choice.warning = judgement.verdict == TimeStepVerdict::inaccurate;
    choice.reason = std::string("run.time_step: ") + judgement.reason +
                    impact_overlap_note(e, shape, config.run.overlap_limit);
    return choice;
}

SimulationSettings simulation_settings(const Config& config, const TimeStepChoice& time_step) {
    SimulationSettings settings;
    settings.material = material_of(config);
    settings.box.low = {0.0, 0.0, 0.0};
    settings.box.high = {config.box.width_x, config.box.width_y, config.box.height};
    settings.time_step = time_step.time_step;
    settings.threads = static_cast<int>(config.run.threads);
    settings.max_time = config.run.max_time;
    settings.max_steps = config.run.max_steps;
    settings.kinetic_energy_threshold = config.settling.kinetic_energy_threshold;
    settings.hold_time = config.settling.hold_time;
    settings.local_damping = config.settling.local_damping;
    settings.damping_onset = config.settling.damping_onset;
    settings.max_relative_overlap = config.run.overlap_limit;
    settings.equivalent_diameter = config.particles.equivalent_diameter;
    settings.flat_smoothing = config.material.flat_smoothing;
    settings.container =
        container_shape_from_name(config.container.shape).value_or(ContainerShape::periodic_box);
    settings.tube_diameter = config.container.tube_diameter(config.box);
    return settings;
}

InsertionSettings insertion_settings(const Config& config) {
    InsertionSettings insertion;
    insertion.count = config.particles.count;
    insertion.shape = particle_shape(config.particles);
    insertion.width_x = config.box.width_x;
    insertion.width_y = config.box.width_y;
    insertion.height = config.box.height;
    insertion.fill_bottom = config.insertion.fill_bottom;
    insertion.seed = config.run.seed;
    insertion.initial_speed = config.insertion.initial_speed;
    return insertion;
}

}  // namespace cylpack
