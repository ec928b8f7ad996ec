// The one interface of every container wall: a Wall value and collide_wall(), which the engine
// calls for each particle and wall without knowing the cases; each case lives in its own header
// (plane_wall.hpp: the floor and the side walls of a closed box; tube_wall.hpp: the inside of a
// vertical tube).
//
// A wall contact follows the conventions of contact/contact_geometry.hpp with the particle as
// body i: the normal points from the particle into the wall, and the wall is at rest. One wall
// may touch a particle at several places at once (features, numbered from 0 in a fixed order),
// each a contact with its own tangential history; a flat wall has one, the tube up to two per rim.
// A contact may carry a saddle (tube_wall.hpp): a point whose elastic force, undamped and
// frictionless, is subtracted from the contact's, so that the wall's energy stays continuous
// where two contacts merge.
#pragma once

#include <cstdint>

#include "walls/plane_wall.hpp"
#include "walls/tube_wall.hpp"

namespace cylpack {

enum class WallShape : std::uint8_t { plane, tube };

// Plain data, so that a list of walls can be copied to a device as it is.
struct Wall {
    WallShape shape = WallShape::plane;
    Plane plane{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};  // WallShape::plane: unit normal into the box
    Tube tube;                                      // WallShape::tube
};

// The most contacts one wall makes with one particle.
inline constexpr int max_wall_features = 4;

struct WallContacts {
    int count = 0;
    ContactGeometry contact[max_wall_features];
    ContactGeometry saddle[max_wall_features];     // of contact[k]; touching where it acts
    std::uint8_t feature[max_wall_features] = {};  // of contact[k], in increasing order
};

// Whether a particle with this centre (m, world) and bounding radius (m) can touch the wall at
// all: false only where collide_wall would find nothing, so it is a pre-check and no more.
CYLPACK_HD bool wall_may_touch(const Wall& wall, Vec3 centre, double bounding_radius) {
    switch (wall.shape) {
        case WallShape::plane:
            return plane_wall_may_touch(wall.plane, centre, bounding_radius);
        case WallShape::tube:
            return tube_wall_may_touch(wall.tube, centre, bounding_radius);
    }
    return true;
}

// The contacts of a cylinder with the wall, touching ones only, by increasing feature;
// kappa = material.flat_smoothing (0: the exact contact) for a plane; the tube's exact contact is
// energy-consistent as it is (tube_wall.hpp): features 2 rim + k for the k-th deepest maximum of
// each rim.
CYLPACK_HD WallContacts collide_wall(const Cylinder& cylinder, const Pose& pose, const Wall& wall,
                                     double kappa) {
    WallContacts result;
    switch (wall.shape) {
        case WallShape::plane: {
            const ContactGeometry g = collide_plane_wall(cylinder, pose, wall.plane, kappa);
            if (g.touching) {
                result.contact[0] = g;
                result.feature[0] = 0;
                result.count = 1;
            }
            break;
        }
        case WallShape::tube:
            for (int rim = 0; rim < 2; ++rim) {
                const TubeRimContacts hits = collide_tube_rim(cylinder, pose, wall.tube, rim);
                for (int k = 0; k < hits.count; ++k) {
                    result.contact[result.count] = hits.contact[k];
                    if (k == 1) result.saddle[result.count] = hits.saddle;
                    result.feature[result.count] = static_cast<std::uint8_t>(2 * rim + k);
                    ++result.count;
                }
            }
            break;
    }
    return result;
}

}  // namespace cylpack
