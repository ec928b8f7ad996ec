// Plain inputs shared by the structural measures of paper section 4 (coordination, RDF,
// orientation, stacks, force network), and the periodic pair search they use.
//
// Conventions for every measure under src/analysis/ (coordination, rdf, orientation, stacks,
// forces):
//  - SI units, world frame; x and y are periodic with the box widths in PeriodicWidths, z is not,
//    unless PeriodicWidths says a direction is closed (the `box` and `tube` containers): then no
//    pair is counted across it, and positions are taken as they stand in [0, width].
//  - Particles are given as parallel spans indexed by particle id 0..N-1 (the id column of
//    packing.csv is that row's index); a contact's i and j are such ids, j = wall_id for the floor.
//  - Every measure is a pure function returning a plain struct of numbers and vectors whose field
//    names are meant to be written to JSON/CSV as they stand; nothing here touches a file.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "contact/contact_geometry.hpp"
#include "geometry/vec.hpp"
#include "io/contact_record.hpp"

namespace cylpack::analysis {

// The j of a contact with a wall, as contacts.csv writes it (io/contact_record.hpp).
inline constexpr int wall_id = static_cast<int>(io::wall_id);

// One row of contacts.csv (io/contact_record.hpp: the run reader makes them).
using ContactRecord = io::ContactRecord;

// A horizontal slab z_low <= z < z_high (m), the sampled region of section 4.2 (DESIGN.md: from
// 2 d_p to H_max - 2 d_p). Half open, so that stacked slabs count each centre once.
struct Slab {
    double z_low = 0.0;
    double z_high = 0.0;
    bool contains(double z) const { return z >= z_low && z < z_high; }
    double height() const { return z_high - z_low; }
};

// The box's widths in x and y (m), both positive, and whether each direction is periodic (the
// paper's box) or closed by walls (a closed box or a tube: no periodic images).
struct PeriodicWidths {
    double x = 0.0;
    double y = 0.0;
    bool periodic_x = true;
    bool periodic_y = true;
    double area() const { return x * y; }
    bool closed() const { return !periodic_x || !periodic_y; }
};

// d minus the nearest multiple of width: the minimum-image separation along one periodic axis.
inline double minimum_image(double d, double width) {
    return d - width * std::nearbyint(d / width);
}

// Minimum-image displacement from a to b (x, y where periodic, z never).
inline Vec3 minimum_image_displacement(Vec3 a, Vec3 b, PeriodicWidths widths) {
    return {widths.periodic_x ? minimum_image(b.x - a.x, widths.x) : b.x - a.x,
            widths.periodic_y ? minimum_image(b.y - a.y, widths.y) : b.y - a.y, b.z - a.z};
}

// Ids of the particles whose centre lies in the slab, ascending.
std::vector<int> particles_in_slab(std::span<const Vec3> positions, Slab slab);

// World axes (unit, body z) of the given orientations.
std::vector<Vec3> axes_from_orientations(std::span<const Quat> orientations);

namespace detail {

// A uniform cell grid over the given points, periodic in x/y, with cells no smaller than the
// requested size; built once and then walked by for_each_pair_within. Cells are ordered
// (ix, iy, iz) and points within a cell by index, so the walk order is deterministic.
struct CellGrid {
    int cells_x = 1, cells_y = 1, cells_z = 1;
    bool periodic_x = true, periodic_y = true;
    double size_x = 0.0, size_y = 0.0, size_z = 0.0;
    double z_origin = 0.0;
    std::vector<std::int32_t> cell_start;  // cells + 1 offsets into members
    std::vector<std::int32_t> members;     // point indices grouped by cell
    std::vector<Vec3> member_positions;    // their positions, x/y wrapped into [0, width) where
                                           // periodic, as given where closed
    std::vector<std::int32_t> cell_of;     // cell of each point (-1 for points not gridded)
    int cell_index(int ix, int iy, int iz) const { return (iz * cells_y + iy) * cells_x + ix; }
};

// Grids the points listed in `subset` (all points when subset is empty). Throws
// std::invalid_argument when a width is not positive or cutoff exceeds half a periodic width (the
// minimum image would then miss images); a closed direction takes any cutoff.
CellGrid build_cell_grid(std::span<const Vec3> positions, std::span<const int> subset,
                         PeriodicWidths widths, double cutoff);

// The distinct neighbour cells (itself included) of cell (ix, iy, iz): the 27-stencil wrapped in
// periodic x/y, clipped in z and in closed x/y, with duplicates removed where a periodic direction
// has fewer than 3 cells.
std::vector<int> neighbour_cells(const CellGrid& grid, int ix, int iy, int iz);

}  // namespace detail

// Calls visit(i, j, d) once for every unordered pair i < j of gridded points whose minimum-image
// centre distance |d| is below cutoff, with d = x_j - x_i (m); no image across a closed
// direction. Deterministic order (by cell).
template <class Visit>
void for_each_pair_within(std::span<const Vec3> positions, std::span<const int> subset,
                          PeriodicWidths widths, double cutoff, Visit&& visit) {
    const detail::CellGrid grid = detail::build_cell_grid(positions, subset, widths, cutoff);
    const double cutoff_squared = cutoff * cutoff;
    const double half_x = 0.5 * widths.x, half_y = 0.5 * widths.y;
    for (int iz = 0; iz < grid.cells_z; ++iz) {
        for (int iy = 0; iy < grid.cells_y; ++iy) {
            for (int ix = 0; ix < grid.cells_x; ++ix) {
                const int home = grid.cell_index(ix, iy, iz);
                const std::vector<int> around = detail::neighbour_cells(grid, ix, iy, iz);
                for (std::int32_t a = grid.cell_start[home]; a < grid.cell_start[home + 1]; ++a) {
                    const int i = grid.members[a];
                    const Vec3 x_i = grid.member_positions[a];
                    for (int cell : around) {
                        // Each unordered pair once: cells in ascending order, and within the
                        // home cell only the later members.
                        if (cell < home) continue;
                        const std::int32_t first = cell == home ? a + 1 : grid.cell_start[cell];
                        for (std::int32_t b = first; b < grid.cell_start[cell + 1]; ++b) {
                            // Both wrapped into [0, width): one period at most separates the
                            // minimum image from the plain difference.
                            Vec3 d = grid.member_positions[b] - x_i;
                            if (grid.periodic_x) {
                                if (d.x > half_x)
                                    d.x -= widths.x;
                                else if (d.x < -half_x)
                                    d.x += widths.x;
                            }
                            if (grid.periodic_y) {
                                if (d.y > half_y)
                                    d.y -= widths.y;
                                else if (d.y < -half_y)
                                    d.y += widths.y;
                            }
                            if (norm_squared(d) >= cutoff_squared) continue;
                            const int j = grid.members[b];
                            if (i < j)
                                visit(i, j, d);
                            else
                                visit(j, i, -d);
                        }
                    }
                }
            }
        }
    }
}

}  // namespace cylpack::analysis
