// Broad phase: the periodic box, and a cell grid with a Verlet skin that lists candidate pairs.
//
// How the engine uses it (positions in m, world frame; radii are interaction radii, i.e. the
// bounding_radius of each cylinder, so that the list does not depend on orientation):
//
//   NeighborGrid grid;
//   grid.build(box, positions, radii, skin);                   // once, before the first step
//   every step, after the drift:
//     if (grid.needs_rebuild(positions)) grid.build(box, positions, radii, skin);
//     for (const CandidatePair& p : grid.pairs()) {
//         const Vec3 x_j = positions[p.j] + image_shift(box, p);  // image of j next to i
//         ... narrow phase on (x_i, x_j) ...
//     }
//
// needs_rebuild must be asked every step: it measures each displacement by the minimum image,
// which is the true displacement only while no particle has moved half a box width since the
// build. The caller rebuilds itself when the radii, the skin or the box change.
//
// Contract of the pair list: every (i, j), i < j, whose centre distance in the minimum image is
// below r_i + r_j + skin, exactly once, sorted by (i, j), identical for any thread count. The
// shift refers to the positions as passed in, so they may be wrapped into the box or not.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/vec.hpp"

namespace cylpack {

namespace detail {

// d minus the nearest multiple of width, in [-width/2, width/2): the exact tie d = +width/2 goes
// to -width/2 so that both members of a pair agree on one image.
CYLPACK_HD double minimum_image_1d(double d, double width) {
    const double half = 0.5 * width;
    if (d >= -half && d < half) return d;  // the common case, exact
    double r = d - width * std::floor(d / width + 0.5);
    // d / width rounds, so r can land one ulp outside the half-open interval.
    if (r >= half) r -= width;
    if (r < -half) r += width;
    return r;
}

// x - periods * width in [low, high), and periods, an integer-valued double. Rounding of x - k w
// can land on high, or below low, by one ulp; those cases are moved to the other end (and
// clamped to low when even that rounds out), so the result always lies in [low, high).
CYLPACK_HD double wrap_1d(double x, double low, double high, double& periods) {
    const double width = high - low;
    periods = 0.0;
    if (x >= low && x < high) return x;
    periods = std::floor((x - low) / width);
    double r = x - periods * width;
    if (r >= high) {
        r -= width;
        periods += 1.0;
    }
    if (r < low) {
        r += width;
        periods -= 1.0;
        if (r >= high) r = low;
    }
    return r;
}

// A particle as the grid stores it, in cell order: position wrapped into the box in x/y (m),
// interaction radius (m) and index in the caller's arrays.
struct GridEntry {
    double x, y, z, radius;
    std::int32_t index;
};

}  // namespace detail

// The simulation box (m, world frame). x and y are periodic when flagged, with period
// high - low; z is never periodic (a bottom wall below, open above), so low.z and high.z only
// describe the container and play no part in the neighbour search.
struct PeriodicBox {
    Vec3 low;
    Vec3 high;
    bool periodic_x = true;
    bool periodic_y = true;

    CYLPACK_HD Vec3 size() const { return high - low; }

    // The separation d = x_j - x_i replaced by its nearest periodic image, each periodic
    // component in [-width/2, width/2).
    CYLPACK_HD Vec3 minimum_image(Vec3 d) const {
        if (periodic_x) d.x = detail::minimum_image_1d(d.x, high.x - low.x);
        if (periodic_y) d.y = detail::minimum_image_1d(d.y, high.y - low.y);
        return d;
    }

    // The position x moved by whole periods into [low, high) in each periodic direction.
    CYLPACK_HD Vec3 wrap(Vec3 x) const {
        double periods = 0.0;
        if (periodic_x) x.x = detail::wrap_1d(x.x, low.x, high.x, periods);
        if (periodic_y) x.y = detail::wrap_1d(x.y, low.y, high.y, periods);
        return x;
    }
};

// A candidate pair, i < j (indices into the position array), and the periodic image of j that
// lies next to i: x_j + (image_x width_x, image_y width_y, 0). 16 bytes, so the list stays small
// and can be copied to a device as is.
struct CandidatePair {
    std::int32_t i = 0;
    std::int32_t j = 0;
    std::int32_t image_x = 0;
    std::int32_t image_y = 0;

    friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
};

// Order of the list: by i, then j. At most one image of j is near i (build refuses boxes where
// two could be), so (i, j) alone is a key, as the contact-history merge needs.
CYLPACK_HD bool pair_less(const CandidatePair& a, const CandidatePair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
}

// The vector (m) to add to x_j to get the image of j that the pair refers to.
CYLPACK_HD Vec3 image_shift(const PeriodicBox& box, const CandidatePair& pair) {
    return {pair.image_x * (box.high.x - box.low.x), pair.image_y * (box.high.y - box.low.y), 0.0};
}

// True when some particle has moved more than skin / 2 (m) since positions_at_build, each
// displacement taken as the minimum image so that wrapping a particle back into the box does
// not count as a move. A different particle count (an insertion) also needs a rebuild.
bool needs_rebuild(const PeriodicBox& box, std::span<const Vec3> positions_now,
                   std::span<const Vec3> positions_at_build, double skin);

// A cell list rebuilt from scratch by build(); its buffers are kept between builds so that a
// rebuild does not allocate once the sizes have settled.
//
// Cells. The cell edge is at least the largest cut-off 2 r_max + skin, so a pair within its
// cut-off lies in the same or an adjacent cell and the 27-cell stencil finds it. In x and y a
// periodic direction is split into n = floor(width / cut-off) equal cells. z (and a non-periodic
// x or y) spans only the particles' own min..max, not the container, so that an emptied top
// costs nothing; a bed at the bottom with particles still falling from 2 m (d_p = 10 mm, L/D = 1,
// cut-off 15 mm) gives about 130 layers of 13 x 13 cells, and an empty cell costs 8 bytes. The grid
// is a dense array, counting-sorted in O(N + cells); if the cell count would pass max(4 N, 4096) (a
// stray particle far above the bed) the longest direction is coarsened until it fits, which keeps
// the list exact and memory O(N).
//
// Few cells. With 1 or 2 cells across a periodic direction the stencil's left and right
// neighbours are the same cell; each neighbour cell is then visited once and the image is
// taken per pair by the minimum image, which is exact as long as width >= 2 x cut-off (no two
// images of j can both be within cut-off of i). build() refuses narrower periodic boxes with
// std::invalid_argument rather than list the same pair twice.
//
// Determinism. Particles go into cells by a stable counting sort. Pairs are generated per
// particle i, walking the particles in cell order (so that neighbouring i share cached cells) in
// chunks (OpenMP, one buffer per chunk), each i's pairs sorted by j; the runs are then placed in
// order of i. The list is therefore the sorted set itself, the same for any thread count and
// schedule.
class NeighborGrid {
  public:
    // Lists all pairs closer than r_i + r_j + skin. positions and interaction_radii have one
    // entry per particle; skin >= 0 (m). Throws std::invalid_argument for mismatched sizes,
    // non-finite or negative values, an empty periodic width, or a periodic width below twice
    // the largest cut-off. threads: the OpenMP team for the parallel parts (0: OpenMP's
    // default, all cores); the list is the same for any count.
    void build(const PeriodicBox& box, std::span<const Vec3> positions,
               std::span<const double> interaction_radii, double skin, int threads = 0);

    // Sorted by (i, j); see the contract at the top of this file.
    const std::vector<CandidatePair>& pairs() const { return pairs_; }

    // needs_rebuild(box, positions_now, positions at the last build, skin); true before the
    // first build.
    bool needs_rebuild(std::span<const Vec3> positions_now) const;

    // What the last build used.
    const PeriodicBox& box() const { return box_; }
    double skin() const { return skin_; }
    const std::vector<Vec3>& positions_at_build() const { return positions_at_build_; }
    // Cells along x, y, z in the last build.
    std::array<int, 3> cell_counts() const { return cell_counts_; }

  private:
    PeriodicBox box_{};
    double skin_ = 0.0;
    bool built_ = false;
    std::array<int, 3> cell_counts_{1, 1, 1};
    std::vector<Vec3> positions_at_build_;
    std::vector<Vec3> wrapped_;            // per particle, in input order
    std::vector<std::int32_t> periods_x_;  // wrapped = position - periods * width
    std::vector<std::int32_t> periods_y_;
    std::vector<std::uint32_t> cell_of_;      // per particle
    std::vector<std::uint32_t> cell_start_;   // per cell, + 1 end marker
    std::vector<std::uint32_t> cell_fill_;    // counting-sort cursors
    std::vector<detail::GridEntry> entries_;  // particles sorted by cell, by index within
    std::vector<std::uint32_t> slot_of_;      // per particle: its place in entries_
    std::vector<std::uint32_t> pair_begin_;   // per slot: its run in the chunk buffer
    std::vector<std::uint32_t> pair_count_;
    std::vector<std::size_t> pair_offset_;  // per particle: its run in pairs_
    // One buffer per chunk of particles, each on its own cache line so that threads appending
    // to neighbouring chunks do not share one.
    struct alignas(64) ChunkBuffer {
        std::vector<CandidatePair> pairs;
    };
    std::vector<ChunkBuffer> chunk_pairs_;
    std::vector<CandidatePair> pairs_;
};

}  // namespace cylpack
