// Porosity of a bed against the distance to the container's side wall: the radial profile eps(r)
// of a tube, and the profile against the distance to the nearest side wall of a closed box.
//
// Method. The porosity at one distance is one minus the solid fraction of the surface of points at
// that distance from the wall (a cylinder r = const about the tube's axis, or the rectangle
// inset by delta from the box's sides) between two heights z0 < z1. The part of a vertical line
// (x, y) inside a cylinder is one interval, in closed form (vertical_chord: the slab |t| <= L/2
// and the quadratic |d - (d.a) a|^2 <= R^2 in z), so the surface's solid fraction is
//     phi = (1 / (P (z1 - z0))) sum over particles of integral along the contour of
//           |chord(s) clipped to [z0, z1]| ds,
// P the contour's length. The integral along the contour is taken per particle over the part of
// the contour that the particle's bounding circle meets: the chord length is continuous and
// piecewise smooth, with square-root ends where the contour leaves the particle's shadow, so the
// intervals where it is positive are found (samples, then bisection of their ends) and each is
// integrated after t = s + (e - s)(1 - cos theta) / 2, which makes those ends smooth, by
// contour_panels panels of 4-point Gauss-Legendre (tests/wall_porosity_test.cpp checks against
// closed forms and that doubling the panels moves no bin by 1e-4). A bin [r_a, r_b)
// averages phi over its volume: Gauss-Legendre in r with weight P(r), radial_points points.
// Particles may overlap slightly (a soft-contact bed); their overlap counts twice, as the
// packing density's slab volumes do.
#pragma once

#include <span>
#include <vector>

#include "geometry/cylinder.hpp"

namespace cylpack::analysis {

// Heights z0 < z1 (m) of the band a profile is taken over.
struct HeightBand {
    double z_low = 0.0;
    double z_high = 0.0;
};

// The part [z_a, z_b] of the vertical line through (x, y) inside the cylinder, clipped to the
// band; its length (m), 0 when it misses.
double vertical_chord_in_band(const Cylinder& shape, const Pose& pose, double x, double y,
                              HeightBand band);

struct ProfileOptions {
    double bin_width = 0.0;   // m; must be positive
    int contour_panels = 32;  // Gauss-Legendre panels (4 points each) per support interval
    int radial_points = 4;    // Gauss-Legendre points in r per bin
};

// One bin: its inner and outer distance from the wall's reference (the axis for a tube, the wall
// for a box), its centre, and the porosity (1 - solid fraction) of its volume in the band.
struct PorosityBin {
    double low = 0.0;
    double high = 0.0;
    double centre = 0.0;
    double porosity = 1.0;
};

// Solid fraction of the cylinder r = radius about the vertical axis (axis_x, axis_y) in the band.
double tube_shell_solid_fraction(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                                 double axis_x, double axis_y, double radius, HeightBand band,
                                 int contour_panels = 32);

// eps(r) in bins from the axis to tube_radius (the last bin ends at tube_radius; it may be
// narrower). Throws std::invalid_argument for mismatched spans, a band of no height, or a bin
// width or tube radius not positive.
std::vector<PorosityBin> radial_porosity_profile(std::span<const Cylinder> shapes,
                                                 std::span<const Pose> poses, double axis_x,
                                                 double axis_y, double tube_radius, HeightBand band,
                                                 const ProfileOptions& options);

// Solid fraction of the rectangle inset by distance from the sides of the box [0, W_x] x [0, W_y]
// in the band (distance < min(W_x, W_y) / 2).
double box_contour_solid_fraction(std::span<const Cylinder> shapes, std::span<const Pose> poses,
                                  double width_x, double width_y, double distance, HeightBand band,
                                  int contour_panels = 32);

// The porosity against the distance to the nearest side wall, from the walls to the centre
// (min(W_x, W_y) / 2; the last bin may be narrower). Throws as radial_porosity_profile.
std::vector<PorosityBin> wall_distance_porosity_profile(std::span<const Cylinder> shapes,
                                                        std::span<const Pose> poses, double width_x,
                                                        double width_y, HeightBand band,
                                                        const ProfileOptions& options);

}  // namespace cylpack::analysis
