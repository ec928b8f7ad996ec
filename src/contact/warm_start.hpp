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

}  // namespace cylpack
