// A pour for the engine tests: the settings of a config on a thread count, and a simulation with
// its particles inserted.
#pragma once

#include "engine/simulation.hpp"
#include "io/config.hpp"

namespace cylpack::testing {

// The settings of a pour of this config on this many threads (the automatic step unless one is
// given).
SimulationSettings pour_settings(const Config& config, int threads, double time_step = 0.0);

// A simulation of those settings with the config's particles inserted.
Simulation make_pour(const Config& config, int threads, double time_step = 0.0);

}  // namespace cylpack::testing
