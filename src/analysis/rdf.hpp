// Radial distribution function g(r) of particle centres (paper section 4.4, Fig. 8).
#pragma once

#include <span>
#include <vector>

#include "analysis/structure.hpp"

namespace cylpack::analysis {

// How g(r) accounts for shells that reach out of the sampled slab in z (x/y are periodic, or
// closed by the walls of RdfOptions::footprint).
enum class ShellCorrection {
    // Reference particles are all centres in the slab; neighbours are counted only in the slab,
    // and each reference's shell volume is the part of the shell inside the slab, exact by
    // Archimedes' hat-box theorem (a sphere of radius r between two planes has area 2 pi r h).
    // Uses every reference particle; the default.
    clip_to_slab,
    // Reference particles are the centres at least r_max inside the slab (z_low + r_max <= z <
    // z_high - r_max); neighbours are counted anywhere; shells are whole spheres. Exact counts for
    // lattices, fewer references.
    interior_references,
};

// r_min, r_max and bin_width in m; length_unit the unit of the reported r (the paper's
// min(D, L)). The paper's curve: bin_width = 0.02 d_p, r_min = 0 (section 4.4); the "local"
// RDF of Fig. 8c is the same with [r_min, r_max] narrowed and a finer bin.
struct RdfOptions {
    double length_unit = 1.0;
    double bin_width = 0.0;
    double r_min = 0.0;
    double r_max = 0.0;
    ShellCorrection correction = ShellCorrection::clip_to_slab;
    // m^2 of the container's cross-section for the mean density; 0 = the box's W_x W_y.
    double cross_section_area = 0.0;
    // The side walls of a closed container, which cut the shells as the slab's planes do (see
    // ContainerFootprint); none for the periodic box.
    struct ContainerFootprint {
        enum class Kind { none, box, tube };
        Kind kind = Kind::none;
        double width_x = 0.0, width_y = 0.0;              // box: [0, W_x] x [0, W_y], m
        double axis_x = 0.0, axis_y = 0.0, radius = 0.0;  // tube: its axis and inner radius, m
    } footprint;
};

// The fraction of the sphere of radius r about `centre` (m) that lies within the footprint's
// side walls, over the part of the sphere between the heights z_low and z_high (1 where that part
// is empty). Archimedes: the sphere's area is uniform in z, so this is the mean over z in
// [max(z_low, c_z - r), min(z_high, c_z + r)] of the fraction of the horizontal circle of radius
// sqrt(r^2 - (z - c_z)^2) inside the footprint, in closed form for a disk (tube) and a rectangle
// (box: the union of the arcs beyond its four sides), integrated over z after z - c_z =
// r cos(theta), which keeps the circle's radius smooth at the poles, by 16-point Gauss-Legendre
// on each piece between the radii where the circle starts to cross a wall (or a corner, or leaves
// the tube), where the fraction has square-root kinks.
double footprint_sphere_fraction(const RdfOptions::ContainerFootprint& footprint, Vec3 centre,
                                 double r, double z_low, double z_high);

// The paper's options: bin 0.02 d_p, r in units of min(D, L), out to r_max_in_units of it.
RdfOptions paper_rdf_options(double equivalent_diameter, double diameter, double length,
                             double r_max_in_units);

// Bins [r_low, r_high) in units of length_unit; g the RDF; pair_count the number of (reference,
// neighbour) pairs in the bin; neighbour_count the mean number of neighbours per reference in the
// bin were the shell whole (rho g 4/3 pi (r_high^3 - r_low^3)): its sum over a peak is the number
// of particles in that coordination shell. density is N_slab / (A H_slab) (1/m^3), the paper's
// rho_0 = 6 eps_s / (pi d_p^3) with eps_s counted by centres.
struct RadialDistribution {
    double length_unit = 1.0;  // m
    double bin_width = 0.0;    // in units of length_unit
    double density = 0.0;      // 1/m^3
    int reference_count = 0;
    std::vector<double> r_low, r_high, r_centre;
    std::vector<double> g;
    std::vector<double> pair_count;
    std::vector<double> neighbour_count;
};

// g(r) = N(r) / (rho V_shell(r)) summed over reference particles (section 4.4), periodic in x/y.
// With a footprint (a closed box or tube), each reference's shell volume in a bin is its
// slab-clipped volume times footprint_sphere_fraction at the bin's middle radius, so that an ideal
// gas filling the container gives g = 1 at every r (tests/closed_container_test.cpp).
// Throws std::invalid_argument for bad options or r_max above half the smaller box width.
RadialDistribution radial_distribution(std::span<const Vec3> positions, PeriodicWidths widths,
                                       Slab slab, const RdfOptions& options);

}  // namespace cylpack::analysis
