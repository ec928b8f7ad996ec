// Brute-force overlap of two cylinders from points of their surfaces (reference for tests).
//
// It shares no code with src/contact, src/analysis or support_reference: only the Vec3/Quat value
// types of src/geometry/vec.hpp. Each surface of a cylinder (the band and the two faces) is cut
// into patches in its own coordinates (angle and height on the band, radius and angle on a face),
// and a patch is cut in two until it is settled one way or the other:
//  - its centre lies in the other cylinder: the two overlap (a point of one is in the other);
//  - no point of it can lie in the other cylinder: the centre is further from the other than any
//    point of the patch is from the centre, or the whole patch lies beyond one of the other's
//    face planes, or outside its radius (bounds from the patch's extent along and across the
//    other's axis, exact for parallel axes, where distance alone would need fine patches).
// Two convex bodies that overlap have a point of one surface inside the other (or one lies
// wholly inside the other, and then its surface does): so when every patch of both surfaces is
// cleared, the two are apart. A patch that shrinks below `resolution` (m, the greatest distance
// from its centre to its points) unsettled is left undecided, and so is the pair: that happens
// only to pairs within about `resolution` of touching, and to pairs whose search outgrows the
// patch budget.
#pragma once

#include <cstddef>

#include "geometry/vec.hpp"

namespace cylpack::reference {

// A cylinder as this reference sees it (world frame, m): centre, unit axis, radius, length.
struct SampledCylinder {
    Vec3 centre;
    Vec3 axis;
    double radius = 0.0;
    double length = 0.0;
};

// Its own construction from a pose: the axis is the third column of q's rotation matrix.
SampledCylinder sampled_cylinder(Vec3 centre, Quat orientation, double radius, double length);

enum class SampledVerdict { apart, overlapping, undecided };

struct SampledOverlap {
    SampledVerdict verdict = SampledVerdict::undecided;
    std::size_t patches = 0;  // patches looked at, both surfaces together
};

// patch_budget: the most patches either surface's search may take, halved (each search starts
// small and grows eightfold while neither settles, so a pair that one surface settles at its
// coarsest patches costs little).

SampledOverlap sampled_overlap(const SampledCylinder& a, const SampledCylinder& b,
                               double resolution, std::size_t patch_budget = 1'000'000);

}  // namespace cylpack::reference
