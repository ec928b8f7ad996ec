// The flat wall of a container (the floor, a side wall of a closed box): a plane whose normal
// points into the container, the particles' side.
#pragma once

#include "contact/cylinder_plane.hpp"
#include "contact/smoothed_contact.hpp"

namespace cylpack {

// Whether a particle whose centre is at `centre` (m, world) with bounding radius r (m) can touch
// the plane: a centre farther from it than r cannot, and collide() would say so. The margin lies
// far above the rounding of collide's support extent. The plane's normal must be a unit vector.
CYLPACK_HD bool plane_wall_may_touch(const Plane& plane, Vec3 centre, double bounding_radius) {
    return dot(centre - plane.point, plane.normal) <= (1.0 + 1e-9) * bounding_radius;
}

// The contact of a cylinder with the solid behind the plane, normal from the particle into the
// wall: the energy-consistent contact of smoothed_contact.hpp for kappa > 0
// (material.flat_smoothing), the exact minimum of cylinder_plane.hpp for kappa = 0.
CYLPACK_HD ContactGeometry collide_plane_wall(const Cylinder& cylinder, const Pose& pose,
                                              const Plane& plane, double kappa) {
    return kappa > 0.0 ? smoothed_collide(cylinder, pose, plane, kappa)
                       : collide(cylinder, pose, plane);
}

}  // namespace cylpack
