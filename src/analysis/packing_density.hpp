// Packing density and porosity of a bed in a horizontal slab, its density profile along z, and the
// porosity-sphericity point of the paper's section 4.2 (Fig. 4).
//
// The bed stands on the floor z = 0 in a box periodic in x and y of widths W_x, W_y. Every
// particle counts with the exact volume of its part between the slab's planes
// (analysis/slab_volume.hpp), and no lateral cut is made: whatever part of a particle sticks out
// of one side of the periodic cell is the part of its image that enters from the other side, so
// the solid volume inside the cell between two heights is the sum of the particles' whole slab
// volumes, wherever their centres lie and whether or not positions were wrapped.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "geometry/cylinder.hpp"

namespace cylpack {

// Lengths in m. Unset values take the paper's choices (section 4.1, DESIGN.md "Analysis").
struct PackingDensityOptions {
    // d_p; 0 = the mean over the particles of the paper's d_p = (4 V / pi)^(1/3) (DESIGN.md).
    double equivalent_diameter = 0.0;
    std::optional<double> slab_bottom;  // default 2 d_p
    std::optional<double> slab_top;     // default H_max - 2 d_p
    // m^2; default the box's W_x W_y. A tube's pi D_t^2 / 4: a closed container holds every
    // particle whole, so the solid volume between two heights is again the sum of slab volumes.
    std::optional<double> cross_section_area;
};

struct PackingDensity {
    double equivalent_diameter = 0.0;   // d_p used, m
    double bed_top = 0.0;               // highest point of any particle, m
    double max_height = 0.0;            // H_max = bed_top - d_p, m
    double slab_bottom = 0.0;           // m
    double slab_top = 0.0;              // m
    double box_area = 0.0;              // W_x W_y (or the container's cross-section), m^2
    double solid_volume = 0.0;          // sum of the particles' volumes inside the slab, m^3
    double packing_density = 0.0;       // solid_volume / (box_area (slab_top - slab_bottom))
    double porosity = 0.0;              // 1 - packing_density
    std::size_t particles_in_slab = 0;  // particles with some volume inside the slab
};

// Packing density of the particles (shapes[k] at poses[k]; the spans of equal length) in the slab.
// Throws std::invalid_argument for mismatched or empty spans, box widths not positive, or a slab
// of no height (a bed lower than about 5 d_p has none by the default bounds).
PackingDensity packing_density(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                               double box_width_x, double box_width_y,
                               const PackingDensityOptions& options = {});

struct DensityProfileOptions {
    double equivalent_diameter = 0.0;          // d_p; 0 = as in PackingDensityOptions
    double bin_width = 0.0;                    // m; 0 = d_p / 4
    std::optional<double> bottom;              // default 0 (the floor)
    std::optional<double> top;                 // default the highest point of any particle
    std::optional<double> cross_section_area;  // m^2; default W_x W_y (PackingDensityOptions)
};

// One bin of the profile: its mid-height (m) and the solid fraction inside it.
struct DensityBin {
    double z_centre = 0.0;
    double density = 0.0;
};

// Solid fraction in equal bins from bottom upwards; the last bin may reach above top (its density
// counts the empty part above the bed, as it is). Each bin by the same exact integration.
std::vector<DensityBin> density_profile(std::span<const Cylinder> shapes,
                                        std::span<const Pose> poses, double box_width_x,
                                        double box_width_y,
                                        const DensityProfileOptions& options = {});

// The porosity-sphericity point of Fig. 4b: Wadell sphericity of the particle shape (cylinder.hpp)
// and the porosity of the slab.
struct PorositySphericityPoint {
    double sphericity = 0.0;
    double porosity = 0.0;
};
PorositySphericityPoint porosity_sphericity_point(const Cylinder& shape,
                                                  const PackingDensity& packing);

}  // namespace cylpack
