// Every measure of the paper's section 4 on one run directory, and the files that record them.
#pragma once

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/coordination.hpp"
#include "analysis/forces.hpp"
#include "analysis/orientation.hpp"
#include "analysis/packing_density.hpp"
#include "analysis/rdf.hpp"
#include "analysis/stacks.hpp"
#include "analysis/wall_orientation.hpp"
#include "analysis/wall_porosity.hpp"
#include "io/run_reader.hpp"

namespace cylpack::analysis {

// Unset values take the paper's choices (DESIGN.md "Analysis"). Lengths in m unless named.
// Gaps for the gap-tolerant <CN> (analysis.json coordination.mean_within_gap.dp_over_<k>, the
// grown-cylinder rule of mean_coordination_within_gaps, which coordination.mean_within_gap_rule
// states): d_p / 400, / 200, / 100, / 50, i.e. 0.25 % to 2 % of d_p.
inline constexpr int coordination_gap_divisors[] = {400, 200, 100, 50};

// How far the RDF reaches, in units of min(D, L): the requested reach, or the longer dimension
// plus one unit where that is further.
inline double rdf_reach_units(double requested, double diameter, double length) {
    return std::max(requested, std::max(diameter, length) / std::min(diameter, length) + 1.0);
}

struct AnalysisOptions {
    std::optional<double> slab_bottom;  // default 2 d_p
    std::optional<double> slab_top;     // default H_max - 2 d_p
    // In units of min(D, L), raised to max(D, L)/min(D, L) + 1 where that is further (the peak at
    // the longer dimension: D = 6.67 L at L/D = 0.15, L = 5.5 D at 5.5); capped at half the box
    // width.
    double rdf_max_units = 5.0;
    // Local RDF (Fig. 8c): a narrowed range at a finer bin. 0 = automatic: from 0.5 units to
    // max(D, L)/min(D, L) + 0.5 units, which holds the L, (L+D)/2 and D peaks of section 4.4.
    double local_rdf_min_units = 0.0;
    double local_rdf_max_units = 0.0;
    double local_rdf_bin_over_dp = 0.005;  // the paper's curve uses 0.02 d_p
    double bottom_layer_tolerance_over_dp = 0.05;
    double orientation_bin_degrees = 5.0;
    double force_profile_bin_over_dp = 1.0;
    // Bin of the porosity profiles against the distance to the wall (radial_porosity.csv,
    // wall_porosity.csv), in units of d_pe, the diameter of the sphere of equal volume.
    double wall_profile_bin_over_dpe = 0.05;
    // Bin of the axes' orientation against the centres' distance to the wall
    // (wall_orientation.csv), in units of d_pe: a count of centres, so coarser.
    double wall_orientation_bin_over_dpe = 0.25;
};

// The container the run was poured into ([container] of config.toml) and its packed-bed
// measures. A closed container (box, tube) has no periodic images; the tube's axis is the box's
// centre line (walls/container.hpp).
struct ContainerAnalysis {
    std::string shape = "periodic_box";
    bool periodic = true;
    double tube_diameter = 0.0;                 // D_t, m; tube only
    double axis_x = 0.0, axis_y = 0.0;          // the tube's axis, m; tube only
    double cross_section_area = 0.0;            // m^2: W_x W_y, or pi D_t^2 / 4
    double equal_volume_sphere_diameter = 0.0;  // d_pe = (6 V / pi)^(1/3), m
    double tube_to_particle_ratio = 0.0;        // N_t = D_t / d_pe; tube only
    double bulk_porosity = 0.0;                 // over the central band, whole cross-section
    HeightBand bulk_band;                       // the packing density's slab
    int particles_touching_wall = 0;            // with a contacts.csv row on a side wall or tube
    double fraction_touching_wall = 0.0;        // of all particles
    std::vector<PorosityBin> wall_profile;      // radial (tube) or wall distance (box); else empty
    std::vector<WallOrientationBin> wall_orientation;  // slab centres; closed containers only
};

// The isotropic excluded-volume ratios V_ex / V_p at the run's L/D (eqs. 7a-c).
struct ExcludedVolumeRatios {
    double spheroid_7a = 0.0;
    double cylinder_7b = 0.0;  // corrected (docs/excluded_volume.md)
    double cylinder_7b_as_printed = 0.0;
    double spherocylinder_7c_part = 0.0;            // L/D read as the cylinder part
    std::optional<double> spherocylinder_7c_total;  // L/D read as the total length (>= 1)
};

struct RunAnalysis {
    std::filesystem::path directory;
    int particle_count = 0;
    int particle_contact_count = 0;
    int wall_contact_count = 0;
    double aspect_ratio = 0.0;            // L/D of the config
    double equivalent_diameter = 0.0;     // d_p of the config, m
    double diameter = 0.0, length = 0.0;  // D, L of the config's particle shape, m
    PeriodicWidths widths;
    Slab slab;
    ContainerAnalysis container;

    PackingDensity packing;
    std::vector<DensityBin> density_profile;
    PorositySphericityPoint porosity_sphericity;
    ExcludedVolumeRatios excluded_volume;
    CoordinationStatistics coordination;
    // <CN> counting pairs within d_p / divisor of touching, one entry per divisor of
    // coordination_gap_divisors; empty where the box is too narrow for that gap
    // (mean_coordination_within_gaps).
    std::vector<std::optional<double>> coordination_within_gap;
    ScenarioFractions scenarios;
    RadialDistribution rdf, rdf_local;
    OrientationStatistics orientation_slab, orientation_bottom_layer;
    std::vector<StackStatistics> stacks;  // delta_cr = 0.05, 0.1, 0.15 R
    ForceStatistics forces_slab;          // inter-particle contacts with their point in the slab
    ForceStatistics forces_bed;           // all inter-particle contacts, with the z profile
    double particle_weight =
        0.0;  // m g of the config's particle, N (g = standard_gravity, model/gravity.hpp)

    // Per particle (index = id), for pictures and for per-particle work outside cylpack:
    // the unit axis (world), CN (all contacts, slab or not), whether the centre is in the slab,
    // whether it is in the bottom layer. Stack membership is stacks[k].stack_of.
    std::vector<Vec3> positions, axes;
    std::vector<double> radii, lengths;
    std::vector<int> coordination_by_particle;
    std::vector<char> in_slab, in_bottom_layer;
    double analysis_seconds = 0.0;
    int threads = 1;  // OpenMP threads the analysis ran with
};

// Runs every measure. Throws std::invalid_argument (from the measures) for a bed too low for
// the default slab, a slab of no height, or options they refuse.
RunAnalysis analyze_run(const io::RunData& run, const AnalysisOptions& options = {});

// The scalars and small arrays, with units in the key names and a "units" block.
nlohmann::ordered_json analysis_json(const RunAnalysis& analysis);

// The aspect ratios of excluded_volume_curves.csv: 61 values log-spaced over 0.1..10.
std::vector<double> excluded_volume_curve_aspect_ratios();

// The curve files, name -> CSV text with a header row.
struct CurveFile {
    std::string name;
    std::string text;
};
std::vector<CurveFile> analysis_csv_files(const RunAnalysis& analysis);

// Writes analysis.json and every curve file into the run directory, each atomically; returns
// the names written. All or nothing: an earlier analysis.json is removed first, and when a file
// cannot be written (std::runtime_error naming it) every curve file is removed.
std::vector<std::string> write_analysis(const std::filesystem::path& directory,
                                        const RunAnalysis& analysis);

// A short plain-text table of the key numbers.
std::string analysis_summary(const RunAnalysis& analysis);

}  // namespace cylpack::analysis
