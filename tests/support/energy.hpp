// The total energy of a simulation, the independent balance that the energy tests check the
// engine against, and the thrown cylinder those tests bounce off walls.
#pragma once

#include <memory>
#include <string>

#include "engine/simulation.hpp"
#include "io/config.hpp"

namespace cylpack::testing {

// Kinetic (translation, and rotation with the full inertia) + gravity + the Hertz energy
// (8/15) E* sqrt(R*) D^(5/2) of every contact's depth D (the force factor makes c F(D) the
// gradient of U(D), so U is that of D whatever c is), less a wall contact's saddle term
// (walls/tube_wall.hpp; zero for a plane). J.
double total_energy(const Simulation& s);

// One L/D = 1 cylinder in `shape` ("box" or "tube"), 30 mm wide and 0.1 m high, undamped,
// frictionless, energy-consistent contact, the given step (0: the automatic one), never settling.
Config thrown_cylinder_config(const std::string& shape, double time_step);

// That cylinder at the centre, 50 mm up, in a random orientation with a random spin, thrown
// sideways at 1 m/s in a direction of the seed; its forces computed.
std::unique_ptr<Simulation> thrown_cylinder(const Config& config, int seed);

}  // namespace cylpack::testing
