// WarmStart: what a touching pair's energy-consistent contact keeps for its next step, so that
// warm_smoothed_contact (contact/smoothed_contact.hpp) can solve it from there instead of by the
// global search. The engine stores it with the contact, and checkpoints carry it.
#pragma once

#include <cmath>

#include "geometry/smoothed_cylinder.hpp"

namespace cylpack {

// What a pair's contact leaves for the warm start of its next step (warm_smoothed_contact).
struct WarmStart {
    // Below this (m) no local minimum of the exact overlap f lies outside the basin the contact's
    // minimum is in: the level of the last full search (collide found no other minimum below
    // it), less the motion of the pair since; -infinity where collide found one.
    double level = -HUGE_VAL;
    SupportZone zone_i = SupportZone::rim, zone_j = SupportZone::rim;  // of the contact's minimum
};

// How far any support extent of one body, and n . x of its centre, can move between two poses
// (m): |displacement| + bounding radius * |change of its unit axis|. A cylinder's shape depends on
// its axis alone, and the smallest rotation taking a to a' moves each point x by at most
// |a' - a| |x|. The motion warm_smoothed_contact takes is the sum of the pair's two bodies'.
CYLPACK_HD double support_motion_bound(double bounding_radius, Vec3 displacement, Vec3 axis_before,
                                       Vec3 axis_after) {
    return norm(displacement) + bounding_radius * norm(axis_after - axis_before);
}

}  // namespace cylpack
