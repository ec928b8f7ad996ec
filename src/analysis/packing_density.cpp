// Packing density, porosity and density profile of a bed from exact slab volumes (section 4.2).
#include "analysis/packing_density.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/slab_volume.hpp"

namespace cylpack {
namespace {

constexpr Vec3 vertical{0.0, 0.0, 1.0};

void check_input(std::span<const Cylinder> shapes, std::span<const Pose> poses, double box_width_x,
                 double box_width_y) {
    if (shapes.size() != poses.size())
        throw std::invalid_argument("packing density: " + std::to_string(shapes.size()) +
                                    " shapes for " + std::to_string(poses.size()) + " poses");
    if (shapes.empty()) throw std::invalid_argument("packing density: no particles");
    if (!(box_width_x > 0.0 && box_width_y > 0.0))
        throw std::invalid_argument("packing density: box widths must be positive");
}

double mean_equivalent_diameter(std::span<const Cylinder> shapes) {
    double sum = 0.0;
    for (const Cylinder& shape : shapes) sum += volume_equivalent_diameter(shape);
    return sum / static_cast<double>(shapes.size());
}

// Highest point of any particle: centre plus the support extent along +z.
double bed_top_of(std::span<const Cylinder> shapes, std::span<const Pose> poses) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        top = std::max(top, poses[k].position.z +
                                support_extent(shapes[k], normalized(axis(poses[k])), vertical));
    }
    return top;
}

}  // namespace

PackingDensity packing_density(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                               double box_width_x, double box_width_y,
                               const PackingDensityOptions& options) {
    check_input(shapes, poses, box_width_x, box_width_y);
    PackingDensity result;
    result.equivalent_diameter = options.equivalent_diameter > 0.0
                                     ? options.equivalent_diameter
                                     : mean_equivalent_diameter(shapes);
    const double d_p = result.equivalent_diameter;
    result.bed_top = bed_top_of(shapes, poses);
    // H_max is the top of the bed reduced by d_p (section 4.1), and the slab keeps 2 d_p clear of
    // the floor and of H_max to leave out the wall layer and the rough top.
    result.max_height = result.bed_top - d_p;
    result.slab_bottom = options.slab_bottom.value_or(2.0 * d_p);
    result.slab_top = options.slab_top.value_or(result.max_height - 2.0 * d_p);
    if (!(result.slab_top > result.slab_bottom)) {
        throw std::invalid_argument(
            "packing density: the slab from z = " + std::to_string(result.slab_bottom) +
            " m to z = " + std::to_string(result.slab_top) + " m has no height (bed top " +
            std::to_string(result.bed_top) + " m, d_p " + std::to_string(d_p) + " m)");
    }
    result.box_area = options.cross_section_area.value_or(box_width_x * box_width_y);

    for (std::size_t k = 0; k < shapes.size(); ++k) {
        const double inside =
            volume_between_heights(shapes[k], poses[k], result.slab_bottom, result.slab_top);
        if (inside > 0.0) ++result.particles_in_slab;
        result.solid_volume += inside;
    }
    result.packing_density =
        result.solid_volume / (result.box_area * (result.slab_top - result.slab_bottom));
    result.porosity = 1.0 - result.packing_density;
    return result;
}

std::vector<DensityBin> density_profile(std::span<const Cylinder> shapes,
                                        std::span<const Pose> poses, double box_width_x,
                                        double box_width_y, const DensityProfileOptions& options) {
    check_input(shapes, poses, box_width_x, box_width_y);
    const double d_p = options.equivalent_diameter > 0.0 ? options.equivalent_diameter
                                                         : mean_equivalent_diameter(shapes);
    const double width = options.bin_width > 0.0 ? options.bin_width : 0.25 * d_p;
    const double bottom = options.bottom.value_or(0.0);
    const double top = options.top.value_or(bed_top_of(shapes, poses));
    if (!(top > bottom)) throw std::invalid_argument("density profile: top must lie above bottom");
    const auto bins = static_cast<std::size_t>(std::ceil((top - bottom) / width));

    // Per particle, only the bins it reaches: V_below at their boundaries, then differences.
    std::vector<double> solid(bins, 0.0);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        const Vec3 particle_axis = normalized(axis(poses[k]));
        const Vec3 centre = poses[k].position;
        const double extent = support_extent(shapes[k], particle_axis, vertical);
        const double first = std::floor((centre.z - extent - bottom) / width);
        const double last = std::floor((centre.z + extent - bottom) / width);
        if (last < 0.0 || first >= static_cast<double>(bins)) continue;
        const auto begin = static_cast<std::size_t>(std::max(0.0, first));
        const auto end = static_cast<std::size_t>(std::min(static_cast<double>(bins) - 1.0, last));
        double below = volume_below_height(shapes[k], centre, particle_axis,
                                           bottom + static_cast<double>(begin) * width);
        for (std::size_t bin = begin; bin <= end; ++bin) {
            const double next = volume_below_height(shapes[k], centre, particle_axis,
                                                    bottom + static_cast<double>(bin + 1) * width);
            solid[bin] += std::max(0.0, next - below);
            below = next;
        }
    }
    std::vector<DensityBin> profile(bins);
    const double bin_volume =
        options.cross_section_area.value_or(box_width_x * box_width_y) * width;
    for (std::size_t bin = 0; bin < bins; ++bin) {
        profile[bin].z_centre = bottom + (static_cast<double>(bin) + 0.5) * width;
        profile[bin].density = solid[bin] / bin_volume;
    }
    return profile;
}

PorositySphericityPoint porosity_sphericity_point(const Cylinder& shape,
                                                  const PackingDensity& packing) {
    return {sphericity(shape), packing.porosity};
}

}  // namespace cylpack
