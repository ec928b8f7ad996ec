// The orientation of the particles' axes against the distance of their centres from the side wall
// of a tube or closed box (issue 27: packed beds order at the wall).
#pragma once

#include <span>
#include <vector>

#include "analysis/structure.hpp"

namespace cylpack::analysis {

// The side wall a distance is measured from: a tube (its axis and inner radius) or the four sides
// of the box [0, W_x] x [0, W_y]. Lengths in m.
struct SideWalls {
    bool tube = false;
    double axis_x = 0.0, axis_y = 0.0, radius = 0.0;  // tube
    double width_x = 0.0, width_y = 0.0;              // box
};

// Distance (m) of the point (x, y) from the nearest side wall, and that wall's inward unit normal
// (horizontal): for a tube R_t - s towards the axis, s the distance from the axis (the normal of a
// point on the axis is taken along +x); for a box the nearest side (the first of x0, x1, y0, y1
// at a tie).
double distance_to_side_wall(const SideWalls& walls, double x, double y, Vec3& inward_normal);

// One bin of centres [low, high) from the wall: the particles in it, the mean |theta_z| (the
// axis's angle to the horizontal, degrees, as the orientation measures), and the mean |a . n|,
// the cosine of the axis against the wall's normal (0 = the axis lies parallel to the wall
// surface, 1 = it points at the wall; 1/2 for random axes in 3D).
struct WallOrientationBin {
    double low = 0.0, high = 0.0, centre = 0.0;
    int count = 0;
    double mean_absolute_theta_z_deg = 0.0;
    double mean_absolute_cos_wall_normal = 0.0;
};

// The bins of width bin_width from the wall inwards, over the particles whose centre lies in the
// slab, up to the largest distance any such centre has (empty bins have count 0 and means 0).
// Throws std::invalid_argument for mismatched spans or a bin width not positive.
std::vector<WallOrientationBin> wall_orientation_profile(std::span<const Vec3> positions,
                                                         std::span<const Vec3> axes,
                                                         const SideWalls& walls, Slab slab,
                                                         double bin_width);

}  // namespace cylpack::analysis
