// Strata (a) and (b) of the narrow phase, each a few directions in closed form: the face normals,
// the band-band crossing, and the offset across each axis. They come first, as the cheapest
// candidates and the fast rejection of most separated pairs whose bounding spheres overlap.
#pragma once

#include "contact/cylinder_cylinder/directional_overlap.hpp"

namespace cylpack::detail {

// (a) The face normals n = +-a_i and n = +-a_j.
CYLPACK_HD void consider_face_normals(const PairFrame& pair, BestDirection& best) {
    consider(pair, pair.axis_i, best);
    consider(pair, pair.axis_j, best);
}

// (b) The band-band crossing n = +-a_i x a_j / |a_i x a_j| where the axes are not parallel, and n
// along the part of d across each axis (exact for parallel axes).
CYLPACK_HD void consider_band_crossings(const PairFrame& pair, BestDirection& best) {
    const Vec3 crossing = cross(pair.axis_i, pair.axis_j);
    const double crossing_norm = norm(crossing);
    if (crossing_norm > feature_angle_tolerance) consider(pair, crossing / crossing_norm, best);
    const Vec3 across_i = reject(pair.offset, pair.axis_i);
    const Vec3 across_j = reject(pair.offset, pair.axis_j);
    if (norm_squared(across_i) > 0.0) consider(pair, normalized(across_i), best);
    if (norm_squared(across_j) > 0.0) consider(pair, normalized(across_j), best);
}

}  // namespace cylpack::detail
