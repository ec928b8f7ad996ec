// The translation of a run's Config (io/config.hpp) into what the engine takes: the material,
// the time step and why, the SimulationSettings and the InsertionSettings. It lives in io, above
// the engine, so that the engine knows nothing of the config file (ARCHITECTURE.md, layers).
#pragma once

#include <string>

#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "model/hertz_mindlin.hpp"
#include "model/time_step.hpp"

namespace cylpack {

// The one material of particles and floor (config material.* and particles.density).
Material material_of(const Config& config);

// The time step a run uses and why.
struct TimeStepChoice {
    double time_step = 0.0;  // s
    std::string reason;
    bool warning = false;  // a user step above the recommended one (accepted)
    TimeStepEstimate estimate;
};

// Impact speed sqrt(2 g H) + insertion speed for a fall from the top of the box; the estimate
// at that speed; run.time_step judged against it. Throws SetupError for an unstable user step.
TimeStepChoice choose_time_step(const Config& config);

// Settings from a config (time step from choose_time_step).
SimulationSettings simulation_settings(const Config& config, const TimeStepChoice& time_step);

// What Simulation::insert_particles places: particles.count of the config's shape in the box's
// fill region, seeded by run.seed, at speeds up to insertion.initial_speed.
InsertionSettings insertion_settings(const Config& config);

}  // namespace cylpack
