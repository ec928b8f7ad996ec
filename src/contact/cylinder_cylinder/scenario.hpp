// Scenario labels: the exact normal-cone class of each body for the contact normal (face, band or
// edge), which picks the contact-point formula, and the overlap-relative label reported in
// contacts.csv and the paper's scenario fractions (reported_scenario, docs/contact_point.md).
#pragma once

#include <cmath>
#include <cstdint>

#include "contact/contact_geometry.hpp"
#include "contact/cylinder_cylinder/directional_overlap.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::detail {

// The normal-cone class of a body for a direction: its face (n along the axis), its band (n across
// it) or an edge (a rim, anything between).
enum class Feature : std::uint8_t { face, band, edge };

// Normal-cone class of unit direction n for a body with unit axis a.
CYLPACK_HD Feature feature_of(Vec3 n, Vec3 a) {
    const double sine = norm(cross(n, a));
    if (sine <= feature_angle_tolerance) return Feature::face;
    if (std::fabs(dot(n, a)) <= feature_angle_tolerance) return Feature::band;
    return Feature::edge;
}

// The scenario of a pair of features; parallel_axes decides band-band (read only there).
CYLPACK_HD Scenario scenario_of(Feature feature_i, Feature feature_j, bool parallel_axes) {
    if (feature_i == Feature::face && feature_j == Feature::face) return Scenario::face_face;
    if (feature_i == Feature::edge && feature_j == Feature::edge) return Scenario::edge_edge;
    if (feature_i == Feature::band && feature_j == Feature::band)
        return parallel_axes ? Scenario::band_band_parallel : Scenario::band_band_skewed;
    if (feature_i == Feature::edge || feature_j == Feature::edge)
        return (feature_i == Feature::face || feature_j == Feature::face) ? Scenario::face_edge
                                                                          : Scenario::band_edge;
    return Scenario::face_band;
}

// The exact scenario of the contact normal's pair of features, two bands parallel only where the
// axes are parallel to feature_angle_tolerance: it picks the contact-point formula.
CYLPACK_HD Scenario exact_scenario(const PairFrame& pair, Feature feature_i, Feature feature_j) {
    return scenario_of(feature_i, feature_j,
                       feature_i == Feature::band && feature_j == Feature::band &&
                           norm(cross(pair.axis_i, pair.axis_j)) <= feature_angle_tolerance);
}

// ---------------------------------------------------------------------------------------------
// The label reported for a contact (contacts.csv, the scenario fractions of the paper's Fig. 7).
//
// The normal-cone classes above are exact: a face only where n is along the axis to 1e-9 rad.
// They pick the contact-point formula, but as labels they would count no face-face, face-band or
// parallel-band contact in a real packing, where no two axes are parallel to 1e-9 rad (the
// paper's Table 1 writes |e_i . e_j| = 1 and is silent on the tolerance). The reported label
// instead asks whether a feature lies flat on the other body within the overlap depth, over the
// width the two bodies share:
//  - a face of k counts as a face where its tilt from the contact plane, sin(n, a_k), times the
//    width it can touch, min(2 R_k, the other body's width along the tilt), is at most the
//    overlap: then the whole shared part of the face is within the overlap of the deepest point,
//    so the face presses as a whole, not by its rim (a face-edge contact);
//  - a band of k counts as a band where |n . a_k| times min(L_k, the other's width along a_k) is
//    at most the overlap: its whole shared generator presses;
//  - two bands are parallel where they also stay within one contact strip along their common
//    length: min(L_i, L_j) |a_i x a_j| at most the width of the overlap lens of the two circles.
// Everything else keeps its exact class. As the overlap goes to zero this is the exact rule.
CYLPACK_HD Feature flat_feature(Feature exact, Vec3 n, Vec3 a, double radius, double length,
                                const Cylinder& other, Vec3 other_axis, double overlap) {
    if (exact != Feature::edge) return exact;
    const double along = std::fabs(dot(n, a));
    const double across = norm(cross(n, a));
    const Vec3 in_plane = reject(a, n);
    const double in_plane_norm = norm(in_plane);
    if (!(in_plane_norm > 0.0)) return Feature::face;
    const double other_width = 2.0 * support_extent(other, other_axis, in_plane / in_plane_norm);
    if (across <= along) {
        if (across * lesser(2.0 * radius, other_width) <= overlap) return Feature::face;
    } else if (along * lesser(length, other_width) <= overlap) {
        return Feature::band;
    }
    return Feature::edge;
}

// Full width (m) of the lens of two circles of radii r1 and r2 whose centres are r1 + r2 - depth
// apart: the width of the strip in which two parallel bands overlap by `depth`.
CYLPACK_HD double lens_width(double r1, double r2, double depth) {
    const double d = r1 + r2 - depth;
    if (depth <= 0.0) return 0.0;
    if (d <= std::fabs(r1 - r2)) return 2.0 * lesser(r1, r2);
    const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
    return 2.0 * std::sqrt(greater(0.0, r1 * r1 - x * x));
}

CYLPACK_HD Scenario reported_scenario(const PairFrame& pair, Vec3 n, Feature exact_i,
                                      Feature exact_j, double overlap) {
    const Cylinder &ci = pair.cylinder_i, &cj = pair.cylinder_j;
    const Feature fi =
        flat_feature(exact_i, n, pair.axis_i, ci.radius, ci.length, cj, pair.axis_j, overlap);
    const Feature fj =
        flat_feature(exact_j, n, pair.axis_j, cj.radius, cj.length, ci, pair.axis_i, overlap);
    const bool parallel = fi == Feature::band && fj == Feature::band &&
                          lesser(ci.length, cj.length) * norm(cross(pair.axis_i, pair.axis_j)) <=
                              lens_width(ci.radius, cj.radius, overlap);
    return scenario_of(fi, fj, parallel);
}

}  // namespace cylpack::detail
