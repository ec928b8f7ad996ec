// Radial distribution function of particle centres, periodic in x/y, slab-corrected in z.
#include "analysis/rdf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cylpack::analysis {

namespace {

// Integral of r' min(c, r') dr' from 0 to r, for c >= 0: the hat-box area 2 pi r h of a sphere
// clipped by a plane at height c above (or below) its centre, integrated over r up to a factor
// 2 pi. r^3/3 inside the plane, then c^3/3 + c (r^2 - c^2)/2.
double clipped_moment(double r, double c) {
    if (r <= c) return r * r * r / 3.0;
    return c * c * c / 3.0 + 0.5 * c * (r * r - c * c);
}

// Volume (m^3) of the shell r_low <= |x| < r_high about a centre that lies above_distance below
// the top plane and below_distance above the bottom plane (both >= 0).
double clipped_shell_volume(double r_low, double r_high, double above_distance,
                            double below_distance) {
    return 2.0 * std::numbers::pi *
           (clipped_moment(r_high, above_distance) - clipped_moment(r_low, above_distance) +
            clipped_moment(r_high, below_distance) - clipped_moment(r_low, below_distance));
}

}  // namespace

RdfOptions paper_rdf_options(double equivalent_diameter, double diameter, double length,
                             double r_max_in_units) {
    RdfOptions o;
    o.length_unit = std::min(diameter, length);
    o.bin_width = 0.02 * equivalent_diameter;  // section 4.4: Delta r = 0.02 d_p
    o.r_min = 0.0;
    o.r_max = r_max_in_units * o.length_unit;
    return o;
}

RadialDistribution radial_distribution(std::span<const Vec3> positions, PeriodicWidths widths,
                                       Slab slab, const RdfOptions& options) {
    if (!(options.bin_width > 0.0) || !(options.length_unit > 0.0) || options.r_min < 0.0 ||
        !(options.r_max > options.r_min) || !(slab.height() > 0.0)) {
        throw std::invalid_argument(
            "RDF needs bin_width > 0, length_unit > 0, 0 <= r_min < r_max "
            "and a slab of positive height");
    }
    const int bins = std::max(
        1, static_cast<int>(std::ceil((options.r_max - options.r_min) / options.bin_width - 1e-9)));
    const double r_max = options.r_min + bins * options.bin_width;

    RadialDistribution result;
    result.length_unit = options.length_unit;
    result.bin_width = options.bin_width / options.length_unit;
    const std::vector<int> in_slab = particles_in_slab(positions, slab);
    const double area =
        options.cross_section_area > 0.0 ? options.cross_section_area : widths.area();
    result.density = static_cast<double>(in_slab.size()) / (area * slab.height());

    const bool clip = options.correction == ShellCorrection::clip_to_slab;
    std::vector<char> is_reference(positions.size(), 0);
    for (int k : in_slab) {
        const double z = positions[k].z;
        if (clip || (z >= slab.z_low + r_max && z < slab.z_high - r_max)) {
            is_reference[k] = 1;
            ++result.reference_count;
        }
    }

    std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
    const double r_min_squared = options.r_min * options.r_min;
    auto add = [&](double r) {
        const auto b = static_cast<int>((r - options.r_min) / options.bin_width);
        if (b >= 0 && b < bins) counts[b] += 1.0;
    };
    // Neighbours only in the slab when clipping (the region the clipped shell volume measures),
    // anywhere otherwise (an empty subset grids every particle).
    const std::span<const int> neighbours =
        clip ? std::span<const int>(in_slab) : std::span<const int>();
    if (result.reference_count > 0) {
        for_each_pair_within(positions, neighbours, widths, r_max, [&](int i, int j, Vec3 d) {
            const double r_squared = norm_squared(d);
            if (r_squared < r_min_squared) return;
            const double r = std::sqrt(r_squared);
            if (is_reference[i]) add(r);
            if (is_reference[j]) add(r);
        });
    }

    // Expected pair counts for an ideal gas of the slab's density: rho times the summed shell
    // volumes of the references.
    std::vector<double> ideal(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t k = 0; k < positions.size(); ++k) {
        if (!is_reference[k]) continue;
        const double above = slab.z_high - positions[k].z;
        const double below = positions[k].z - slab.z_low;
        for (int b = 0; b < bins; ++b) {
            const double r_low = options.r_min + b * options.bin_width;
            const double r_high = r_low + options.bin_width;
            ideal[b] += clip ? clipped_shell_volume(r_low, r_high, above, below)
                             : 4.0 / 3.0 * std::numbers::pi *
                                   (r_high * r_high * r_high - r_low * r_low * r_low);
        }
    }

    for (int b = 0; b < bins; ++b) {
        const double r_low = options.r_min + b * options.bin_width;
        const double r_high = r_low + options.bin_width;
        const double expected = result.density * ideal[b];
        const double g = expected > 0.0 ? counts[b] / expected : 0.0;
        result.r_low.push_back(r_low / options.length_unit);
        result.r_high.push_back(r_high / options.length_unit);
        result.r_centre.push_back(0.5 * (r_low + r_high) / options.length_unit);
        result.g.push_back(g);
        result.pair_count.push_back(counts[b]);
        result.neighbour_count.push_back(result.density * g * 4.0 / 3.0 * std::numbers::pi *
                                         (r_high * r_high * r_high - r_low * r_low * r_low));
    }
    return result;
}

}  // namespace cylpack::analysis
