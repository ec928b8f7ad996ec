// Slab selection, axes from quaternions and the periodic cell grid shared by the measures.
#include "analysis/structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cylpack::analysis {

std::vector<int> particles_in_slab(std::span<const Vec3> positions, Slab slab) {
    std::vector<int> ids;
    for (std::size_t k = 0; k < positions.size(); ++k) {
        if (slab.contains(positions[k].z)) ids.push_back(static_cast<int>(k));
    }
    return ids;
}

std::vector<Vec3> axes_from_orientations(std::span<const Quat> orientations) {
    std::vector<Vec3> axes;
    axes.reserve(orientations.size());
    for (const Quat& q : orientations) axes.push_back(normalized(body_z(q)));
    return axes;
}

namespace detail {

namespace {

// x wrapped into [0, width).
double wrap(double x, double width) {
    double r = x - width * std::floor(x / width);
    if (r >= width) r = 0.0;  // x / width can round so that r lands on width
    return r;
}

int clamp_cell(double coordinate, double size, int count) {
    const int k = static_cast<int>(std::floor(coordinate / size));
    return std::clamp(k, 0, count - 1);
}

}  // namespace

CellGrid build_cell_grid(std::span<const Vec3> positions, std::span<const int> subset,
                         PeriodicWidths widths, double cutoff) {
    if (!(widths.x > 0.0) || !(widths.y > 0.0)) {
        throw std::invalid_argument("periodic widths must be positive");
    }
    const double periodic_limit =
        0.5 * std::min(widths.periodic_x ? widths.x : std::numeric_limits<double>::infinity(),
                       widths.periodic_y ? widths.y : std::numeric_limits<double>::infinity());
    if (!(cutoff > 0.0) || cutoff > periodic_limit) {
        throw std::invalid_argument(
            "pair cutoff " + std::to_string(cutoff) +
            " m must be positive and at most half the smallest periodic box width");
    }
    std::vector<int> all;
    if (subset.empty()) {
        all.resize(positions.size());
        for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
        subset = all;
    }

    CellGrid grid;
    grid.periodic_x = widths.periodic_x;
    grid.periodic_y = widths.periodic_y;
    // A closed direction is not wrapped: a centre a rounding outside [0, width] lands in the
    // edge cell (clamp_cell), and its displacement stays the plain difference.
    const auto place_x = [&](double x) { return widths.periodic_x ? wrap(x, widths.x) : x; };
    const auto place_y = [&](double y) { return widths.periodic_y ? wrap(y, widths.y) : y; };
    double z_min = 0.0, z_max = 0.0;
    if (!subset.empty()) {
        z_min = z_max = positions[subset.front()].z;
        for (int k : subset) {
            z_min = std::min(z_min, positions[k].z);
            z_max = std::max(z_max, positions[k].z);
        }
    }
    // Cells at least `cutoff` wide, so that the 27 neighbours hold every partner; coarsened when
    // a small cutoff in a tall, sparse bed would make far more cells than points.
    double cell = cutoff;
    const double max_cells = std::max(64.0, 4.0 * static_cast<double>(subset.size()));
    for (;;) {
        grid.cells_x = std::max(1, static_cast<int>(std::floor(widths.x / cell)));
        grid.cells_y = std::max(1, static_cast<int>(std::floor(widths.y / cell)));
        grid.cells_z = std::max(1, static_cast<int>(std::floor((z_max - z_min) / cell)));
        const double total = static_cast<double>(grid.cells_x) * grid.cells_y * grid.cells_z;
        if (total <= max_cells) break;
        cell *= 1.25;
    }
    grid.size_x = widths.x / grid.cells_x;
    grid.size_y = widths.y / grid.cells_y;
    grid.size_z = std::max((z_max - z_min) / grid.cells_z, cell);
    grid.z_origin = z_min;

    const int cell_count = grid.cells_x * grid.cells_y * grid.cells_z;
    grid.cell_of.assign(positions.size(), -1);
    std::vector<std::int32_t> counts(static_cast<std::size_t>(cell_count) + 1, 0);
    for (int k : subset) {
        const Vec3& p = positions[k];
        const int ix = clamp_cell(place_x(p.x), grid.size_x, grid.cells_x);
        const int iy = clamp_cell(place_y(p.y), grid.size_y, grid.cells_y);
        const int iz = clamp_cell(p.z - z_min, grid.size_z, grid.cells_z);
        const int c = grid.cell_index(ix, iy, iz);
        grid.cell_of[k] = c;
        ++counts[c + 1];
    }
    for (int c = 0; c < cell_count; ++c) counts[c + 1] += counts[c];
    grid.cell_start = counts;
    grid.members.assign(subset.size(), 0);
    std::vector<std::int32_t> fill(counts.begin(), counts.end() - 1);
    std::vector<int> ordered(subset.begin(), subset.end());
    std::sort(ordered.begin(), ordered.end());
    grid.member_positions.resize(subset.size());
    for (int k : ordered) {
        const std::int32_t slot = fill[grid.cell_of[k]]++;
        grid.members[slot] = k;
        const Vec3& p = positions[k];
        grid.member_positions[slot] = {place_x(p.x), place_y(p.y), p.z};
    }
    return grid;
}

std::vector<int> neighbour_cells(const CellGrid& grid, int ix, int iy, int iz) {
    std::vector<int> cells;
    cells.reserve(27);
    for (int dz = -1; dz <= 1; ++dz) {
        const int jz = iz + dz;
        if (jz < 0 || jz >= grid.cells_z) continue;
        for (int dy = -1; dy <= 1; ++dy) {
            if (!grid.periodic_y && (iy + dy < 0 || iy + dy >= grid.cells_y)) continue;
            const int jy = (iy + dy + grid.cells_y) % grid.cells_y;
            for (int dx = -1; dx <= 1; ++dx) {
                if (!grid.periodic_x && (ix + dx < 0 || ix + dx >= grid.cells_x)) continue;
                const int jx = (ix + dx + grid.cells_x) % grid.cells_x;
                cells.push_back(grid.cell_index(jx, jy, jz));
            }
        }
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    return cells;
}

}  // namespace detail

}  // namespace cylpack::analysis
