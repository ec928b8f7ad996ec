// The result of a narrow-phase test, its scenario labels, and cylpack's sign conventions.
//
// Sign conventions (fixed here, once, for the whole code):
//  - overlap  > 0 is the penetration depth (m): the shortest distance j must move along `normal`
//             to stop touching i. A separated pair has touching = false and overlap = 0.
//  - normal   is a unit vector pointing from body i towards body j (for a wall, from the particle
//             into the wall). The force that j exerts on i is along -normal.
//  - point    is the contact point (world, m), midway between the deepest point of i inside j
//             and the deepest point of j inside i.
#pragma once

#include <cstdint>
#include <string_view>

#include "geometry/vec.hpp"

namespace cylpack {

// Which features of the two bodies touch (paper Table 1 and Fig. 1; DESIGN.md labels). The label
// is symmetric: face-edge means a face of one body against an edge of the other.
enum class Scenario : std::uint8_t {
    none,
    face_face,
    face_band,
    face_edge,
    band_band_parallel,
    band_band_skewed,
    band_edge,
    edge_edge,
    face_plane,
    band_plane,
    edge_plane,
};

inline constexpr int scenario_count = 11;

constexpr std::string_view scenario_name(Scenario s) {
    switch (s) {
        case Scenario::none:
            return "none";
        case Scenario::face_face:
            return "face-face";
        case Scenario::face_band:
            return "face-band";
        case Scenario::face_edge:
            return "face-edge";
        case Scenario::band_band_parallel:
            return "band-band-parallel";
        case Scenario::band_band_skewed:
            return "band-band-skewed";
        case Scenario::band_edge:
            return "band-edge";
        case Scenario::edge_edge:
            return "edge-edge";
        case Scenario::face_plane:
            return "face-plane";
        case Scenario::band_plane:
            return "band-plane";
        case Scenario::edge_plane:
            return "edge-plane";
    }
    return "none";
}

// Parses a label written by scenario_name; returns false for anything else.
constexpr bool parse_scenario(std::string_view name, Scenario& out) {
    for (int k = 0; k < scenario_count; ++k) {
        const auto s = static_cast<Scenario>(k);
        if (scenario_name(s) == name) {
            out = s;
            return true;
        }
    }
    return false;
}

struct ContactGeometry {
    bool touching = false;
    double overlap = 0.0;  // m, > 0 when touching
    Vec3 normal;           // unit, from i towards j
    Vec3 point;            // world, m
    Scenario scenario = Scenario::none;
    // The normal force is the Hertz force of `overlap` times this: the derivative of the contact
    // depth with respect to a translation along the normal (contact/smoothed_contact.hpp; 1 for
    // a point-like contact).
    double force_factor = 1.0;
};

}  // namespace cylpack
