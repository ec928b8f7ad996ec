// Coordination number and contact-scenario fractions of a packing (paper section 4.3, Figs. 6-7).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "analysis/structure.hpp"
#include "geometry/cylinder.hpp"

namespace cylpack::analysis {

// Distinct particle-particle contact partners of every particle id 0..particle_count-1, across
// periodic boundaries (the contact list already holds the images). Wall contacts are excluded, and
// a pair listed more than once (should the narrow phase ever report two contact points for one
// pair) counts as one neighbour: CN counts contacting neighbours (section 4.3). Throws
// std::invalid_argument for an id outside [0, particle_count) or i == j.
std::vector<int> contact_partner_counts(std::span<const ContactRecord> contacts,
                                        std::size_t particle_count);

// CN statistics over the particles whose centre lies in the slab (their partners may lie
// anywhere). count_by_coordination[k] is the number of slab particles with CN = k and
// fraction_by_coordination[k] that number over particle_count.
struct CoordinationStatistics {
    int particle_count = 0;
    double mean_coordination = 0.0;   // <CN>, Fig. 6
    double standard_deviation = 0.0;  // of the CN of one particle
    int rattler_count = 0;            // slab particles with CN = 0
    std::vector<int> count_by_coordination;
    std::vector<double> fraction_by_coordination;
};

CoordinationStatistics coordination_statistics(std::span<const Vec3> positions,
                                               std::span<const ContactRecord> contacts, Slab slab);

// Counts and fractions of the particle-particle contact scenarios of section 4.3 / Fig. 7 among
// contacts whose contact point lies in the slab. Fractions are over total_contacts, the sum of
// the six paper categories (band-band = parallel + skewed), so they sum to 1; band_band_parallel
// and band_band_skewed split band_band. A particle-particle contact with any other label
// (none, a plane label) is counted in unlabelled_contacts and left out of the fractions.
struct ScenarioFractions {
    int total_contacts = 0;
    int unlabelled_contacts = 0;
    int face_face_count = 0, face_band_count = 0, face_edge_count = 0, band_band_count = 0,
        band_band_parallel_count = 0, band_band_skewed_count = 0, band_edge_count = 0,
        edge_edge_count = 0;
    double face_face = 0.0, face_band = 0.0, face_edge = 0.0, band_band = 0.0,
           band_band_parallel = 0.0, band_band_skewed = 0.0, band_edge = 0.0, edge_edge = 0.0;
};

ScenarioFractions scenario_fractions(std::span<const ContactRecord> contacts, Slab slab);

// <CN> counting the pairs that come within a gap of touching, for each gap g (m, >= 0): the paper
// does not say whether its CN allows one, and a bed of rods holds many neighbours just apart. A
// pair counts where its two cylinders, each grown to radius R + g/2 and length L + g (band and
// faces moved out by g/2), touch (the exact narrow phase). That is not the surface distance: it
// counts every pair whose surfaces come within g, and no pair further apart than sqrt(2) g. The
// grown cylinder holds every point within g/2 of the cylinder and, at each rim, a square corner
// whose tip is g/sqrt(2) from the rim; so across two faces or two bands the rule is the gap
// exactly, and across a rim it admits pairs up to (1/2 + 1/sqrt(2)) g apart (rim to face or
// band) and sqrt(2) g (rim to rim) (tests/coordination_test.cpp, against a surface distance
// reference and a sampled evaluation of the rule). Pairs by the minimum image in the periodic x/y
// box (widths); a gap whose grown bodies the box does not hold twice over (the neighbour grid's
// condition, width >= 4 bounding radii; a box at the config's limit of two bounding diameters
// holds none) gets no value rather than an ambiguous count. Mean over the particles whose centre
// lies in the slab, as coordination_statistics. periodic false (a closed box or a tube): no
// images, every gap held, positions taken as they stand. gap 0 counts what the narrow phase counts
// in the packing as it stands. Throws std::invalid_argument for a negative gap or mismatched sizes.
std::vector<std::optional<double>> mean_coordination_within_gaps(
    std::span<const Cylinder> shapes, std::span<const Pose> poses, double width_x, double width_y,
    Slab slab, std::span<const double> gaps, bool periodic = true);

}  // namespace cylpack::analysis
