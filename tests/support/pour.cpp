#include "support/pour.hpp"

#include "io/simulation_config.hpp"

namespace cylpack::testing {

SimulationSettings pour_settings(const Config& config, int threads, double time_step) {
    TimeStepChoice choice = choose_time_step(config);
    if (time_step > 0.0) choice.time_step = time_step;
    SimulationSettings settings = simulation_settings(config, choice);
    settings.threads = threads;
    return settings;
}

Simulation make_pour(const Config& config, int threads, double time_step) {
    Simulation simulation(pour_settings(config, threads, time_step));
    simulation.insert_particles(insertion_settings(config));
    return simulation;
}

}  // namespace cylpack::testing
