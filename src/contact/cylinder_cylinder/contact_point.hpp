// Where the force acts, by the exact class of the contact normal: closed forms for face-face (the
// lens centroid), face-band and parallel bands; the centroid of the contact section for skewed
// bands and every edge label (contact_section.hpp, docs/contact_point.md).
#pragma once

#include <cmath>

#include "contact/contact_geometry.hpp"
#include "contact/cylinder_cylinder/body_points.hpp"
#include "contact/cylinder_cylinder/contact_section.hpp"
#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "contact/cylinder_cylinder/scenario.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// Area (m^2) of the part of a disk of radius r beyond a chord at signed distance h from its centre.
CYLPACK_HD double segment_area(double r, double h) {
    const double ratio = clamp(h / r, -1.0, 1.0);
    const double half_chord_squared = r * r - h * h;
    return r * r * std::acos(ratio) -
           h * std::sqrt(half_chord_squared > 0.0 ? half_chord_squared : 0.0);
}

// Face-face: centroid of the lens where the face disks overlap (radii r_i at 0 and r_j at distance
// e along the line of centres), as its distance from i's centre. Each circular segment has the
// first moment (2/3) c^3 about its own disk's centre (c the half-chord), so about i's centre the
// lens has (2/3) c^3 + (e A_j - (2/3) c^3) = e A_j: the centroid is at e A_j / (A_i + A_j).
CYLPACK_HD double lens_centroid_offset(double r_i, double r_j, double e) {
    if (e <= std::fabs(r_i - r_j)) return r_i <= r_j ? 0.0 : e;  // smaller disk lies inside
    if (e >= r_i + r_j) return 0.5 * e;                          // no lens: gap midpoint
    const double chord = (e * e + r_i * r_i - r_j * r_j) / (2.0 * e);
    const double area_i = segment_area(r_i, chord);
    const double area_j = segment_area(r_j, e - chord);
    return e * area_j / (area_i + area_j);
}

// Face of i (normal n = +-a_i) against the band of j (a_j perpendicular to n): middle of the part
// of j's contact line that lies over i's face disk, at mid-depth.
CYLPACK_HD Vec3 face_band_point(const Cylinder& ci, Vec3 xi, const Cylinder& cj, Vec3 xj, Vec3 aj,
                                Vec3 n, double overlap) {
    const Vec3 line_base = xj - cj.radius * n;
    const Vec3 base = reject(line_base - xi, n);  // in i's face plane, from i's axis
    const double centre_t = -dot(base, aj);
    const double miss_squared = norm_squared(base + centre_t * aj);
    double lo = -0.5 * cj.length, hi = 0.5 * cj.length;
    const double half_squared = ci.radius * ci.radius - miss_squared;
    double t;
    if (half_squared >= 0.0) {
        const double half = std::sqrt(half_squared);
        lo = greater(lo, centre_t - half);
        hi = lesser(hi, centre_t + half);
        t = lo <= hi ? 0.5 * (lo + hi) : clamp(centre_t, -0.5 * cj.length, 0.5 * cj.length);
    } else {
        t = clamp(centre_t, -0.5 * cj.length, 0.5 * cj.length);
    }
    return line_base + t * aj + (0.5 * overlap) * n;
}

// The contact point (world) of a touching pair: x_i and x_j the centres, n the contact normal and
// overlap the depth, exact the exact class of n (exact_scenario) and feature_i, feature_j its
// features on each body; reach the sum of the bounding radii (section_frame).
CYLPACK_HD Vec3 contact_point(const PairFrame& pair, Vec3 x_i, Vec3 x_j, Scenario exact,
                              Feature feature_i, Feature feature_j, Vec3 n, double overlap,
                              double reach) {
    const Cylinder &cylinder_i = pair.cylinder_i, &cylinder_j = pair.cylinder_j;
    const Vec3 axis_i = pair.axis_i, axis_j = pair.axis_j, offset = pair.offset;
    switch (exact) {
        case Scenario::face_face: {
            // Lens of the two face disks, at mid-depth between the faces.
            const Vec3 lateral = reject(offset, n);
            const double e = norm(lateral);
            const Vec3 direction = e > 0.0 ? lateral / e : Vec3{};
            return x_i + (0.5 * cylinder_i.length - 0.5 * overlap) * n +
                   lens_centroid_offset(cylinder_i.radius, cylinder_j.radius, e) * direction;
        }
        case Scenario::face_band:
            return feature_i == Feature::face
                       ? face_band_point(cylinder_i, x_i, cylinder_j, x_j, axis_j, n, overlap)
                       : face_band_point(cylinder_j, x_j, cylinder_i, x_i, axis_i, -n, overlap);
        case Scenario::band_band_parallel: {
            // Middle of the common stretch of the two contact lines.
            const double along = dot(offset, axis_i);
            const double lo = std::fmax(-0.5 * cylinder_i.length, along - 0.5 * cylinder_j.length);
            const double hi = std::fmin(0.5 * cylinder_i.length, along + 0.5 * cylinder_j.length);
            return x_i + (0.5 * (lo + hi)) * axis_i + (cylinder_i.radius - 0.5 * overlap) * n;
        }
        case Scenario::band_band_skewed: {
            Vec3 on_i, on_j;
            closest_points_of_segments(x_i, axis_i, 0.5 * cylinder_i.length, x_j, axis_j,
                                       0.5 * cylinder_j.length, on_i, on_j);
            const Vec3 point =
                0.5 * ((on_i + cylinder_i.radius * n) + (on_j - cylinder_j.radius * n));
            // The centroid of the crossing of the two band sections: the same point where the
            // crossing lies within both rods, and continuous where it moves past an end or the
            // axes turn parallel (the clamped closest points jump there).
            Vec3 centroid;
            if (band_crossing_point(pair, n, overlap, centroid)) return x_i + centroid;
            return point;
        }
        default: {
            // An edge on at least one side: its support point is unique; the other side's deepest
            // point lies overlap further along the normal.
            const Vec3 deepest_i = support_point(cylinder_i, x_i, axis_i, n);
            const Vec3 deepest_j = support_point(cylinder_j, x_j, axis_j, -n);
            Vec3 point;
            if (feature_i == Feature::edge && feature_j == Feature::edge)
                point = 0.5 * (deepest_i + deepest_j);
            else if (feature_j == Feature::edge)
                point = deepest_j + (0.5 * overlap) * n;
            else
                point = deepest_i - (0.5 * overlap) * n;
            // That point jumps between rim points where a face or a band of the edge body lies
            // nearly flat on the other body; the centroid of the contact section does not, and
            // tends to it for a sharp, shallow edge contact (contact_section_point).
            Vec3 e1, e2, centroid;
            section_frame(n, axis_i, axis_j, offset, reach, e1, e2);
            if (contact_section_point(pair, n, overlap, e1, e2, point - x_i, centroid))
                return x_i + centroid;
            return point;
        }
    }
}

}  // namespace cylpack::detail
