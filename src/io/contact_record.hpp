// One row of contacts.csv as the run reader gives it (io/run_reader.hpp) to the analysis
// (analysis/structure.hpp), and the id that stands for a wall there and in the VTK frames.
#pragma once

#include <cstdint>
#include <string>

#include "contact/contact_geometry.hpp"
#include "geometry/vec.hpp"

namespace cylpack::io {

// The j of a contact with a wall in contacts.csv (its older form wrote `wall`) and the id_j of
// one in the VTK contact frames (ContactFrameView).
inline constexpr std::int64_t wall_id = -1;

// One row of contacts.csv. normal is unit from i to j (into the wall for j = wall_id),
// normal_force the magnitude of the normal force (N), tangential_force the tangential force on i
// (N, world), point the contact point (world, m).
struct ContactRecord {
    int i = 0;
    int j = 0;
    Scenario scenario = Scenario::none;
    double overlap = 0.0;
    Vec3 normal;
    Vec3 point;
    double normal_force = 0.0;
    Vec3 tangential_force;
    // For j = wall_id, the wall's name as contacts.csv's `wall` column gives it (floor, x0, x1,
    // y0, y1, tube, mesh:<k>); empty for a particle, and for the older form without the column.
    std::string wall;
};

}  // namespace cylpack::io
