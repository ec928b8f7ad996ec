// A packed bed as closed triangle shells, one per particle and periodic piece, for CFD meshing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/neighbor_grid.hpp"
#include "geometry/cylinder.hpp"
#include "mesh/convex_polyhedron.hpp"

namespace cylpack::mesh {

// The volume of a prism on the regular K-gon inscribed in a circle, over the cylinder's:
// (K / 2 pi) sin(2 pi / K) (the polygon's area, K/2 R^2 sin(2 pi/K), over pi R^2).
double prism_volume_fraction(int segments);

// The fewest segments K whose inscribed prism is short of the cylinder's volume by at most
// volume_tolerance (a fraction): 26 for 1 % (0.970 %; 25 gives 1.049 %).
int default_segments(double volume_tolerance = 0.01);

// The shell of a cylinder: the prism on the regular K-gon inscribed in each end face, the vertices
// on the rims at body angles 2 pi k / K. Every vertex lies on the cylinder's surface and the prism
// inside the cylinder, so shells of cylinders that do not overlap do not overlap either (the reason
// for inscribing the polygon rather than widening it to the circle's area, which would make the
// volume exact but push the rims out by 0.49 % of R at K = 26, as much as a shrink of 0.995 moves
// them in). Faces: the two end polygons and K band rectangles.
ConvexPolyhedron cylinder_prism(const Cylinder& cylinder, const Pose& pose, int segments);

struct BedMeshSettings {
    double shrink = 1.0;  // each cylinder scaled about its centre by this, 0 < shrink <= 1
    int segments = 0;     // K; 0 = default_segments()
};

// One closed piece of one particle: the particle's id (its index in the packing), the periodic
// image it comes from (the shell's centre is the wrapped centre plus image_x width_x and
// image_y width_y), whether a box face or the floor cut it, and its triangles, world frame, m.
struct BedShell {
    std::int64_t particle_id = 0;
    int image_x = 0;
    int image_y = 0;
    bool clipped = false;
    TriangleShell shell;
};

struct BedMesh {
    std::vector<BedShell> shells;  // by particle id, then image_x, then image_y
    int segments = 0;
    double shrink = 1.0;

    std::size_t triangle_count() const;
    double volume() const;  // sum of the shells' signed volumes, m^3
};

// The segments the settings give (the default for 0); throws std::invalid_argument naming the
// value for a shrink outside (0, 1] or segments outside 3 to 10000.
int check_settings(const BedMeshSettings& settings);

// The bed inside the box: each particle's centre wrapped into the box in its periodic directions,
// and every periodic image of it whose cylinder reaches into the box, each clipped at the box's
// periodic faces (x = low.x, high.x where periodic_x; y likewise) and at the floor z = low.z, and
// capped there, so that the shells' union is the bed within the box and each shell is closed.
// Pieces thinner than the clip tolerance (1e-6 of the largest coordinate of the shell, well above
// a float STL's rounding) are left out. Shells overlap where the particles do: no union is made.
// Throws std::invalid_argument as check_settings does, and for poses and shapes of different
// counts.
BedMesh bed_mesh(std::span<const Pose> poses, std::span<const Cylinder> shapes,
                 const PeriodicBox& box, const BedMeshSettings& settings);

}  // namespace cylpack::mesh
