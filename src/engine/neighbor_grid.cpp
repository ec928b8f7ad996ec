// Cell-grid broad phase: counting sort into cells, 27-cell stencil, Verlet-skin rebuild test.
#include "engine/neighbor_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cylpack {
namespace {

// Chunk of consecutive particles in cell order whose pairs one OpenMP task writes to its own
// buffer; large enough to amortise the scheduling, small enough (40 chunks at N = 10,000) to
// balance 2-16 threads where the density varies from the bed to the falling particles.
constexpr std::size_t chunk_size = 256;

// Below this many particles the O(N) passes (wrap, binning) run serially: at ~3 ns a particle
// they cost less than waking the OpenMP team.
constexpr std::size_t serial_below = std::size_t{1} << 16;

// The cell edge is the cut-off times this: the binning floor((x - origin) / edge) of two points
// closer than the cut-off then differs by at most 1 even after rounding.
constexpr double cell_margin = 1.0 + 1e-9;

// Periodic wrap counts are stored as int32; positions this many periods out are surely a bug.
constexpr double max_periods = 1e9;

[[noreturn]] void refuse(const std::string& message) {
    throw std::invalid_argument("NeighborGrid: " + message);
}

std::string describe(double value) {
    std::ostringstream out;
    out.precision(17);
    out << value;
    return out.str();
}

// One cell of a particle's stencil along one direction: its index, and the whole periods to add
// to a neighbour's coordinate there (-1, 0, +1) when that is the same for the whole cell.
struct StencilCell {
    int cell;
    std::int32_t shift;
};

// Distinct cells next to cell c (itself included) along one direction of n cells. With n >= 3
// in a periodic direction the stencil crosses the boundary with a known shift. With n = 1 or 2
// the cells are listed once each and the shift (0 here) is found per pair by nearest_image.
int stencil(int c, int n, bool periodic, std::array<StencilCell, 3>& out) {
    if (periodic && n < 3) {
        for (int k = 0; k < n; ++k) out[k] = {k, 0};
        return n;
    }
    int count = 0;
    for (int d = -1; d <= 1; ++d) {
        const int neighbour = c + d;
        if (neighbour >= 0 && neighbour < n) {
            out[count++] = {neighbour, 0};
        } else if (periodic) {
            out[count++] = neighbour < 0 ? StencilCell{n - 1, -1} : StencilCell{0, 1};
        }
    }
    return count;
}

// Separation b - a of two coordinates already wrapped into one period, moved to the nearest
// image; shift is the number of widths added (-1, 0 or +1). Both lie in [low, high), so
// |b - a| < width and one comparison each way suffices. Branch-free, as which side a neighbour
// lies on is unpredictable. d + shift w rounds exactly as d - w, d or d + w would.
inline double nearest_image(double a, double b, double width, double half, std::int32_t& shift) {
    const double d = b - a;
    shift = static_cast<std::int32_t>(d < -half) - static_cast<std::int32_t>(d >= half);
    return d + shift * width;
}

// What the pair search reads and writes; plain pointers so that the kernel below could move to
// a device.
struct SearchInput {
    const detail::GridEntry* entries;
    const std::uint32_t* cell_start;
    const std::uint32_t* cell_of;
    const std::int32_t* periods_x;
    const std::int32_t* periods_y;
    int cells_x, cells_y, cells_z;
    bool periodic_x, periodic_y;
    double width_x, width_y;
    double skin;
    std::uint32_t* pair_begin;  // per entry: where its pairs start in its chunk's buffer
    std::uint32_t* pair_count;  // per entry: how many
};

// Appends to out the pairs (i, j > i) of the particles in entries first..last-1, i.e. in cell
// order, so that consecutive particles share their stencil cells in cache; each particle's
// pairs sorted by j, and their place noted in pair_begin / pair_count for the merge into i
// order. nearest_x / nearest_y: find the image per pair (a periodic direction of 1 or 2 cells)
// rather than per stencil cell; template arguments so that the inner loop has no branch on them.
template <bool nearest_x, bool nearest_y>
void find_pairs(const SearchInput& in, std::size_t first, std::size_t last,
                std::vector<CandidatePair>& out) {
    const int nx = in.cells_x, ny = in.cells_y, nz = in.cells_z;
    const double half_x = 0.5 * in.width_x, half_y = 0.5 * in.width_y;
    const auto row_length = static_cast<std::uint32_t>(nx);
    const auto layer_size = static_cast<std::uint32_t>(nx * ny);
    std::array<StencilCell, 3> sx{}, sy{}, sz{};
    int count_x = 0, count_y = 0, count_z = 0;
    std::uint32_t stencil_of = std::numeric_limits<std::uint32_t>::max();
    for (std::size_t slot = first; slot < last; ++slot) {
        const detail::GridEntry particle = in.entries[slot];
        const std::int32_t index_i = particle.index;
        const double reach_i = particle.radius + in.skin;
        const std::uint32_t cell = in.cell_of[index_i];
        if (cell != stencil_of) {
            stencil_of = cell;
            count_x = stencil(static_cast<int>(cell % row_length), nx, in.periodic_x, sx);
            count_y = stencil(static_cast<int>(cell / row_length % static_cast<std::uint32_t>(ny)),
                              ny, in.periodic_y, sy);
            count_z = stencil(static_cast<int>(cell / layer_size), nz, false, sz);
        }
        const std::size_t start = out.size();
        for (int a = 0; a < count_z; ++a) {
            for (int b = 0; b < count_y; ++b) {
                const int row = (sz[a].cell * ny + sy[b].cell) * nx;
                const double offset_y = sy[b].shift * in.width_y;
                for (int c = 0; c < count_x; ++c) {
                    const double offset_x = sx[c].shift * in.width_x;
                    const auto neighbour = static_cast<std::size_t>(row + sx[c].cell);
                    const std::uint32_t begin = in.cell_start[neighbour];
                    // A cell lists its particles by ascending index, so the j > i are a suffix:
                    // scanning it from the end halves the distance tests at no extra branch.
                    for (std::uint32_t k = in.cell_start[neighbour + 1]; k > begin;) {
                        const detail::GridEntry& e = in.entries[--k];
                        if (e.index <= index_i) break;
                        std::int32_t shift_x = sx[c].shift, shift_y = sy[b].shift;
                        // Written (x_j - x_i) + shift width, the rounding of the tests'
                        // brute force, so both decide a pair at the cut-off alike.
                        double dx, dy;
                        if constexpr (nearest_x) {
                            dx = nearest_image(particle.x, e.x, in.width_x, half_x, shift_x);
                        } else {
                            dx = (e.x - particle.x) + offset_x;
                        }
                        if constexpr (nearest_y) {
                            dy = nearest_image(particle.y, e.y, in.width_y, half_y, shift_y);
                        } else {
                            dy = (e.y - particle.y) + offset_y;
                        }
                        const double dz = e.z - particle.z;
                        const double cutoff = reach_i + e.radius;
                        if (dx * dx + dy * dy + dz * dz < cutoff * cutoff) {
                            // wrapped = position - periods * width, so the caller's x_j needs
                            // shift - periods_j + periods_i widths.
                            out.push_back(
                                {index_i, e.index,
                                 shift_x - in.periods_x[e.index] + in.periods_x[index_i],
                                 shift_y - in.periods_y[e.index] + in.periods_y[index_i]});
                        }
                    }
                }
            }
        }
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(start), out.end(),
                  [](const CandidatePair& p, const CandidatePair& q) { return p.j < q.j; });
        in.pair_begin[slot] = static_cast<std::uint32_t>(start);
        in.pair_count[slot] = static_cast<std::uint32_t>(out.size() - start);
    }
}

int cell_index(double coordinate, double origin, double inverse_edge, int count) {
    const int c = static_cast<int>((coordinate - origin) * inverse_edge);
    return std::clamp(c, 0, count - 1);
}

}  // namespace

bool needs_rebuild(const PeriodicBox& box, std::span<const Vec3> positions_now,
                   std::span<const Vec3> positions_at_build, double skin) {
    if (positions_now.size() != positions_at_build.size()) return true;
    const double limit = 0.5 * skin;
    const double limit_squared = limit * limit;
    // Serial with an early exit: about 3 ns a particle, far below one step's force work.
    for (std::size_t p = 0; p < positions_now.size(); ++p) {
        const Vec3 moved = box.minimum_image(positions_now[p] - positions_at_build[p]);
        if (norm_squared(moved) > limit_squared) return true;
    }
    return false;
}

bool NeighborGrid::needs_rebuild(std::span<const Vec3> positions_now) const {
    if (!built_) return true;
    return cylpack::needs_rebuild(box_, positions_now, positions_at_build_, skin_);
}

void NeighborGrid::build(const PeriodicBox& box, std::span<const Vec3> positions,
                         std::span<const double> interaction_radii, double skin, int threads) {
    const std::size_t count = positions.size();
    const int team = threads > 0 ? threads : omp_get_max_threads();
    if (interaction_radii.size() != count) {
        refuse(std::to_string(count) + " positions but " +
               std::to_string(interaction_radii.size()) + " interaction radii");
    }
    if (count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        refuse("more particles than an int32 index can hold");
    }
    if (!(std::isfinite(skin) && skin >= 0.0))
        refuse("skin must be finite and >= 0, got " + describe(skin));
    const std::array<bool, 2> periodic{box.periodic_x, box.periodic_y};
    const std::array<double, 2> low{box.low.x, box.low.y};
    const std::array<double, 2> high{box.high.x, box.high.y};
    for (int axis = 0; axis < 2; ++axis) {
        if (periodic[axis] &&
            !(std::isfinite(low[axis]) && std::isfinite(high[axis]) && high[axis] > low[axis])) {
            refuse(std::string("periodic direction ") + (axis == 0 ? "x" : "y") +
                   " needs finite low < high, got [" + describe(low[axis]) + ", " +
                   describe(high[axis]) + ")");
        }
    }

    double max_radius = 0.0;
    for (std::size_t p = 0; p < count; ++p) {
        const double r = interaction_radii[p];
        if (!(std::isfinite(r) && r >= 0.0)) {
            refuse("interaction radius of particle " + std::to_string(p) +
                   " must be finite and >= 0, got " + describe(r));
        }
        const Vec3 x = positions[p];
        if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))) {
            refuse("position of particle " + std::to_string(p) + " is not finite");
        }
        max_radius = std::max(max_radius, r);
    }
    const double max_cutoff = 2.0 * max_radius + skin;
    if (count > 0) {
        for (int axis = 0; axis < 2; ++axis) {
            const double width = high[axis] - low[axis];
            if (periodic[axis] && width < 2.0 * max_cutoff) {
                refuse(std::string("periodic width in ") + (axis == 0 ? "x" : "y") + " (" +
                       describe(width) + " m) is below twice the largest cut-off 2 r_max + skin (" +
                       describe(max_cutoff) +
                       " m): a particle could touch two images of another (or its own image)");
            }
        }
    }

    // Until this build completes the grid counts as never built, so that a refusal below
    // cannot leave a stale list that needs_rebuild would accept.
    built_ = false;
    box_ = box;
    skin_ = skin;
    positions_at_build_.assign(positions.begin(), positions.end());
    pairs_.clear();
    cell_counts_ = {1, 1, 1};
    if (count < 2 || max_cutoff <= 0.0) {  // no pair can be closer than a zero cut-off
        built_ = true;
        return;
    }

    // Wrap into the box in x/y, remembering the whole periods removed, so that the image can be
    // reported relative to the caller's (possibly unwrapped) positions.
    wrapped_.resize(count);
    periods_x_.resize(count);
    periods_y_.resize(count);
    const auto signed_count = static_cast<std::ptrdiff_t>(count);
    bool far_out = false;
#pragma omp parallel for schedule(static) num_threads(team) \
    reduction(||                                            \
              : far_out) if (count > serial_below)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        Vec3 x = positions[p];
        double periods_x = 0.0, periods_y = 0.0;
        if (box.periodic_x) x.x = detail::wrap_1d(x.x, box.low.x, box.high.x, periods_x);
        if (box.periodic_y) x.y = detail::wrap_1d(x.y, box.low.y, box.high.y, periods_y);
        // Converted only when in range: the cast of a larger double is undefined.
        const bool in_range =
            std::fabs(periods_x) <= max_periods && std::fabs(periods_y) <= max_periods;
        far_out = far_out || !in_range;
        wrapped_[p] = x;
        periods_x_[p] = in_range ? static_cast<std::int32_t>(periods_x) : 0;
        periods_y_[p] = in_range ? static_cast<std::int32_t>(periods_y) : 0;
    }
    if (far_out) refuse("a position lies more than 1e9 box widths outside the periodic box");

    // Grid origin and extent: the box in periodic directions, the particles' own span otherwise.
    std::array<double, 3> origin{box.low.x, box.low.y, 0.0};
    std::array<double, 3> extent{high[0] - low[0], high[1] - low[1], 0.0};
    const std::array<bool, 3> is_periodic{box.periodic_x, box.periodic_y, false};
    {
        Vec3 lowest = wrapped_[0], highest = wrapped_[0];
        for (const Vec3& x : wrapped_) {
            lowest = {std::min(lowest.x, x.x), std::min(lowest.y, x.y), std::min(lowest.z, x.z)};
            highest = {std::max(highest.x, x.x), std::max(highest.y, x.y),
                       std::max(highest.z, x.z)};
        }
        const std::array<double, 3> lo{lowest.x, lowest.y, lowest.z};
        const std::array<double, 3> hi{highest.x, highest.y, highest.z};
        for (int axis = 0; axis < 3; ++axis) {
            if (!is_periodic[axis]) {
                origin[axis] = lo[axis];
                extent[axis] = hi[axis] - lo[axis];
            }
        }
    }
    const double edge_min = max_cutoff * cell_margin;
    std::array<std::int64_t, 3> cells{};
    for (int axis = 0; axis < 3; ++axis) {
        // Capped before the conversion so that a huge extent cannot overflow it; the cap on the
        // total below then brings it down.
        const double n = std::floor(std::min(extent[axis] / edge_min, 1e9));
        cells[axis] = std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
    }
    // Also kept within uint32 cell indices.
    const std::int64_t cell_limit =
        std::min<std::int64_t>(std::max<std::int64_t>(4096, 4 * static_cast<std::int64_t>(count)),
                               std::numeric_limits<std::int32_t>::max());
    while (cells[0] * cells[1] * cells[2] > cell_limit) {
        int longest = 2;  // ties coarsen z first: it is the direction with the empty cells
        if (cells[1] > cells[longest]) longest = 1;
        if (cells[0] > cells[longest]) longest = 0;
        cells[longest] = std::max<std::int64_t>(1, cells[longest] / 2);
    }
    std::array<double, 3> inverse_edge{};
    for (int axis = 0; axis < 3; ++axis) {
        cell_counts_[axis] = static_cast<int>(cells[axis]);
        // One cell over a zero extent (all particles in one plane) takes every particle.
        inverse_edge[axis] =
            extent[axis] > 0.0 ? static_cast<double>(cells[axis]) / extent[axis] : 0.0;
    }
    const int nx = cell_counts_[0], ny = cell_counts_[1], nz = cell_counts_[2];
    const auto cell_total = static_cast<std::size_t>(cells[0] * cells[1] * cells[2]);

    // Counting sort, stable in the particle index so that each cell lists particles in order.
    cell_of_.resize(count);
#pragma omp parallel for schedule(static) num_threads(team) if (count > serial_below)
    for (std::ptrdiff_t p = 0; p < signed_count; ++p) {
        const Vec3 x = wrapped_[p];
        const int cx = cell_index(x.x, origin[0], inverse_edge[0], nx);
        const int cy = cell_index(x.y, origin[1], inverse_edge[1], ny);
        const int cz = cell_index(x.z, origin[2], inverse_edge[2], nz);
        cell_of_[p] = static_cast<std::uint32_t>((cz * ny + cy) * nx + cx);
    }
    cell_start_.assign(cell_total + 1, 0);
    for (std::size_t p = 0; p < count; ++p) ++cell_start_[cell_of_[p] + 1];
    for (std::size_t c = 0; c < cell_total; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    entries_.resize(count);
    slot_of_.resize(count);
    for (std::size_t p = 0; p < count; ++p) {
        const Vec3 x = wrapped_[p];
        const std::uint32_t slot = cell_fill_[cell_of_[p]]++;
        entries_[slot] = {x.x, x.y, x.z, interaction_radii[p], static_cast<std::int32_t>(p)};
        slot_of_[p] = slot;
    }

    // Pair search, per particle i over the distinct cells of its stencil, keeping j > i.
    pair_begin_.resize(count);
    pair_count_.resize(count);
    const SearchInput input{.entries = entries_.data(),
                            .cell_start = cell_start_.data(),
                            .cell_of = cell_of_.data(),
                            .periods_x = periods_x_.data(),
                            .periods_y = periods_y_.data(),
                            .cells_x = nx,
                            .cells_y = ny,
                            .cells_z = nz,
                            .periodic_x = box.periodic_x,
                            .periodic_y = box.periodic_y,
                            .width_x = high[0] - low[0],
                            .width_y = high[1] - low[1],
                            .skin = skin,
                            .pair_begin = pair_begin_.data(),
                            .pair_count = pair_count_.data()};
    const bool nearest_x = box.periodic_x && nx < 3, nearest_y = box.periodic_y && ny < 3;
    auto* const search = nearest_x
                             ? (nearest_y ? &find_pairs<true, true> : &find_pairs<true, false>)
                             : (nearest_y ? &find_pairs<false, true> : &find_pairs<false, false>);
    const std::size_t chunk_count = (count + chunk_size - 1) / chunk_size;
    if (chunk_pairs_.size() < chunk_count) chunk_pairs_.resize(chunk_count);
    const auto signed_chunks = static_cast<std::ptrdiff_t>(chunk_count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(team) if (chunk_count > 1)
    for (std::ptrdiff_t chunk = 0; chunk < signed_chunks; ++chunk) {
        std::vector<CandidatePair>& out = chunk_pairs_[chunk].pairs;
        out.clear();
        const std::size_t first = static_cast<std::size_t>(chunk) * chunk_size;
        search(input, first, std::min(count, first + chunk_size), out);
    }

    // Merge into i order: particle i's pairs are one sorted run in the buffer of the chunk that
    // holds its slot, so placing the runs by i gives the list sorted by (i, j).
    pair_offset_.resize(count + 1);
    pair_offset_[0] = 0;
    for (std::size_t i = 0; i < count; ++i) {
        pair_offset_[i + 1] = pair_offset_[i] + pair_count_[slot_of_[i]];
    }
    pairs_.resize(pair_offset_[count]);
#pragma omp parallel for schedule(static) num_threads(team) if (count > serial_below)
    for (std::ptrdiff_t i = 0; i < signed_count; ++i) {
        const std::uint32_t slot = slot_of_[i];
        const CandidatePair* run = chunk_pairs_[slot / chunk_size].pairs.data() + pair_begin_[slot];
        std::copy(run, run + pair_count_[slot],
                  pairs_.begin() + static_cast<std::ptrdiff_t>(pair_offset_[i]));
    }
    built_ = true;
}

}  // namespace cylpack
