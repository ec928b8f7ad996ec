// `cylpack analyze` minus the command line: wires the section-4 measures to one run directory.
#include "analysis/analyze_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "analysis/excluded_volume.hpp"
#include "io/csv.hpp"
#include "io/run_output.hpp"
#include "model/gravity.hpp"
#include "walls/container.hpp"

namespace cylpack::analysis {
namespace {

using Json = nlohmann::ordered_json;

// An orientation of no particles, rather than orientation_statistics' "empty means all".
OrientationStatistics orientation_of(std::span<const Vec3> axes, const std::vector<int>& members,
                                     double aspect_ratio, double bin_width) {
    if (members.empty()) {
        OrientationStatistics none;
        none.order_form = aspect_ratio > 1.0 ? "prolate" : (aspect_ratio < 1.0 ? "oblate" : "both");
        return none;
    }
    return orientation_statistics(axes, members, aspect_ratio, bin_width);
}

// Number of whole bins of width `bin` from r_min that fit below r_cap, with a margin so that
// the rounded-up r_max of radial_distribution never passes the cap (the pair search's limit).
double capped_r_max(double r_min, double r_max, double bin, double r_cap) {
    if (r_max <= r_cap) return r_max;
    const double bins = std::floor((r_cap - r_min) / bin - 1e-9);
    return r_min + std::max(bins, 1.0) * bin;
}

Json orientation_json(const OrientationStatistics& o) {
    return Json{{"particle_count", o.particle_count},
                {"mean_absolute_theta_z_deg", o.mean_absolute_angle_to_horizontal},
                {"nematic_order_S", o.nematic_order},
                {"nematic_order_S_standard_error", o.nematic_order_standard_error},
                {"chi_prolate", o.prolate_order},
                {"chi_prolate_standard_error", o.prolate_order_standard_error},
                {"chi_oblate", o.oblate_order},
                {"chi_oblate_standard_error", o.oblate_order_standard_error},
                {"chi_form", o.order_form},
                {"chi", o.order},
                {"theta_z_bin_low_deg", o.angle_to_horizontal.bin_low},
                {"theta_z_count", o.angle_to_horizontal.count},
                {"abs_theta_z_bin_low_deg", o.absolute_angle_to_horizontal.bin_low},
                {"abs_theta_z_count", o.absolute_angle_to_horizontal.count}};
}

Json force_scalars_json(const ForceStatistics& f) {
    return Json{{"contact_count", f.contact_count},
                {"mean_force_N", f.mean_force},
                {"max_force_N", f.max_force},
                {"fraction_above_2_mean", f.fraction_above_two_mean},
                {"fraction_below_0.2_mean", f.fraction_below_fifth_mean}};
}

std::string csv_text(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
    std::ostringstream out;
    io::write_csv_record(out, header);
    for (const auto& row : rows) io::write_csv_record(out, row);
    return out.str();
}

std::string num(double value) {
    return io::format_number(value);
}
std::string num(int value) {
    return std::to_string(value);
}

std::string rdf_csv(const RadialDistribution& rdf) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t k = 0; k < rdf.g.size(); ++k) {
        rows.push_back({num(rdf.r_centre[k]), num(rdf.g[k]), num(rdf.pair_count[k])});
    }
    return csv_text({"r_over_min_dl", "g", "pairs"}, rows);
}

std::string theta_csv(const OrientationStatistics& o) {
    const AngleHistogram& h = o.angle_to_horizontal;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t k = 0; k < h.count.size(); ++k) {
        rows.push_back(
            {num(h.bin_low[k]), num(h.bin_high[k]), num(h.count[k]), num(h.fraction[k])});
    }
    return csv_text({"theta_deg_low", "theta_deg_high", "count", "fraction"}, rows);
}

std::string abs_theta_csv(const OrientationStatistics& o) {
    const AngleHistogram& h = o.absolute_angle_to_horizontal;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t k = 0; k < h.count.size(); ++k) {
        rows.push_back({num(h.bin_low[k]), num(h.bin_high[k]), num(h.count[k]), num(h.fraction[k]),
                        num(h.density[k])});
    }
    return csv_text(
        {"abs_theta_deg_low", "abs_theta_deg_high", "count", "fraction", "density_per_deg"}, rows);
}

std::string force_pdf_csv(const ForceHistogram& h) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t k = 0; k < h.count.size(); ++k) {
        rows.push_back({num(h.bin_low[k]), num(h.bin_high[k]), num(h.bin_centre[k]),
                        num(h.count[k]), num(h.fraction[k]), num(h.probability_density[k])});
    }
    return csv_text({"f_over_mean_low", "f_over_mean_high", "f_over_mean_centre", "count",
                     "fraction", "probability_density"},
                    rows);
}

}  // namespace

std::vector<double> excluded_volume_curve_aspect_ratios() {
    std::vector<double> ratios;
    for (int k = 0; k <= 60; ++k) ratios.push_back(std::pow(10.0, -1.0 + k / 30.0));
    return ratios;
}

RunAnalysis analyze_run(const io::RunData& run, const AnalysisOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    RunAnalysis a;
    a.directory = run.directory;
    const Config& config = run.config;
    const io::RunPacking& p = run.packing;
    a.particle_count = static_cast<int>(p.poses.size());
    for (const ContactRecord& c : run.contacts) {
        if (c.j == wall_id)
            ++a.wall_contact_count;
        else
            ++a.particle_contact_count;
    }
    const Cylinder shape = particle_shape(config.particles);
    a.aspect_ratio = config.particles.aspect_ratio;
    a.equivalent_diameter = config.particles.equivalent_diameter;
    a.diameter = 2.0 * shape.radius;
    a.length = shape.length;
    const std::optional<ContainerShape> container_shape =
        container_shape_from_name(config.container.shape);
    if (!container_shape)
        throw std::invalid_argument("analysis: unknown container shape '" + config.container.shape +
                                    "'");
    const bool periodic = container_is_periodic(*container_shape);
    a.widths = {config.box.width_x, config.box.width_y, periodic, periodic};
    const double d_p = a.equivalent_diameter;
    ContainerAnalysis& box = a.container;
    box.shape = config.container.shape;
    box.periodic = periodic;
    box.cross_section_area = a.widths.area();
    box.equal_volume_sphere_diameter = equivalent_sphere_diameter(shape);
    if (*container_shape == ContainerShape::tube) {
        box.tube_diameter = config.container.tube_diameter(config.box);
        // The tube's axis through the box's centre, as make_container places it.
        box.axis_x = 0.5 * config.box.width_x;
        box.axis_y = 0.5 * config.box.width_y;
        box.cross_section_area = 0.25 * std::numbers::pi * box.tube_diameter * box.tube_diameter;
        box.tube_to_particle_ratio = box.tube_diameter / box.equal_volume_sphere_diameter;
    }

    // Packing density and the slab every slab measure below shares.
    PackingDensityOptions density_options;
    density_options.equivalent_diameter = d_p;
    density_options.slab_bottom = options.slab_bottom;
    density_options.slab_top = options.slab_top;
    density_options.cross_section_area = box.cross_section_area;
    a.packing = packing_density(p.shapes, p.poses, a.widths.x, a.widths.y, density_options);
    a.slab = {a.packing.slab_bottom, a.packing.slab_top};
    DensityProfileOptions profile_options;
    profile_options.equivalent_diameter = d_p;
    profile_options.cross_section_area = box.cross_section_area;
    a.density_profile =
        cylpack::density_profile(p.shapes, p.poses, a.widths.x, a.widths.y, profile_options);
    a.porosity_sphericity = porosity_sphericity_point(shape, a.packing);

    // The packed-bed measures: bulk porosity over the slab (the packing density's, with the
    // container's cross-section), the profile against the distance to the wall, and the particles
    // on the side wall.
    box.bulk_porosity = a.packing.porosity;
    box.bulk_band = {a.slab.z_low, a.slab.z_high};
    ProfileOptions wall_profile_options;
    wall_profile_options.bin_width =
        options.wall_profile_bin_over_dpe * box.equal_volume_sphere_diameter;
    if (*container_shape == ContainerShape::tube)
        box.wall_profile =
            radial_porosity_profile(p.shapes, p.poses, box.axis_x, box.axis_y,
                                    0.5 * box.tube_diameter, box.bulk_band, wall_profile_options);
    else if (*container_shape == ContainerShape::box)
        box.wall_profile = wall_distance_porosity_profile(p.shapes, p.poses, a.widths.x, a.widths.y,
                                                          box.bulk_band, wall_profile_options);
    if (!periodic) {
        SideWalls walls;
        walls.tube = *container_shape == ContainerShape::tube;
        walls.axis_x = box.axis_x;
        walls.axis_y = box.axis_y;
        walls.radius = 0.5 * box.tube_diameter;
        walls.width_x = a.widths.x;
        walls.width_y = a.widths.y;
        std::vector<Vec3> centres(p.poses.size()), particle_axes(p.poses.size());
        for (std::size_t k = 0; k < p.poses.size(); ++k) {
            centres[k] = p.poses[k].position;
            particle_axes[k] = normalized(axis(p.poses[k]));
        }
        box.wall_orientation = wall_orientation_profile(
            centres, particle_axes, walls, a.slab,
            options.wall_orientation_bin_over_dpe * box.equal_volume_sphere_diameter);
    }
    {
        std::vector<char> on_wall(p.poses.size(), 0);
        for (const ContactRecord& c : run.contacts)
            if (c.j == wall_id && !c.wall.empty() && c.wall != "floor")
                on_wall[static_cast<std::size_t>(c.i)] = 1;
        box.particles_touching_wall =
            static_cast<int>(std::count(on_wall.begin(), on_wall.end(), 1));
        box.fraction_touching_wall =
            p.poses.empty() ? 0.0
                            : box.particles_touching_wall / static_cast<double>(p.poses.size());
    }

    const double x = a.aspect_ratio;
    a.excluded_volume.spheroid_7a = spheroid_excluded_volume_ratio(x);
    a.excluded_volume.cylinder_7b = cylinder_excluded_volume_ratio(x);
    a.excluded_volume.cylinder_7b_as_printed = cylinder_excluded_volume_ratio_as_printed(x);
    a.excluded_volume.spherocylinder_7c_part = spherocylinder_excluded_volume_ratio(x);
    if (x >= 1.0)
        a.excluded_volume.spherocylinder_7c_total = spherocylinder_excluded_volume_ratio(x - 1.0);

    std::vector<Vec3> positions(p.poses.size());
    std::vector<Quat> orientations(p.poses.size());
    std::vector<double> radii(p.poses.size()), lengths(p.poses.size());
    for (std::size_t k = 0; k < p.poses.size(); ++k) {
        positions[k] = p.poses[k].position;
        orientations[k] = p.poses[k].orientation;
        radii[k] = p.shapes[k].radius;
        lengths[k] = p.shapes[k].length;
    }
    const std::vector<Vec3> axes = axes_from_orientations(orientations);

    a.coordination = coordination_statistics(positions, run.contacts, a.slab);
    std::vector<double> gaps;
    for (int divisor : coordination_gap_divisors) gaps.push_back(d_p / divisor);
    a.coordination_within_gap = mean_coordination_within_gaps(p.shapes, p.poses, a.widths.x,
                                                              a.widths.y, a.slab, gaps, periodic);
    a.scenarios = scenario_fractions(run.contacts, a.slab);

    // RDF out to max(5 units, the longer dimension + 1 unit), within half the box width: the
    // minimum image holds no further (nor, in a closed container, do most shells stay inside).
    const double half_width = 0.5 * std::min(a.widths.x, a.widths.y);
    RdfOptions rdf_options = paper_rdf_options(
        d_p, a.diameter, a.length, rdf_reach_units(options.rdf_max_units, a.diameter, a.length));
    rdf_options.cross_section_area = box.cross_section_area;
    using Footprint = RdfOptions::ContainerFootprint;
    if (*container_shape == ContainerShape::tube)
        rdf_options.footprint = {Footprint::Kind::tube,  0.0, 0.0, box.axis_x, box.axis_y,
                                 0.5 * box.tube_diameter};
    else if (*container_shape == ContainerShape::box)
        rdf_options.footprint = {Footprint::Kind::box, a.widths.x, a.widths.y, 0.0, 0.0, 0.0};
    rdf_options.r_max =
        capped_r_max(rdf_options.r_min, rdf_options.r_max, rdf_options.bin_width, half_width);
    a.rdf = radial_distribution(positions, a.widths, a.slab, rdf_options);

    RdfOptions local = rdf_options;
    const double unit = rdf_options.length_unit;
    const double local_min_units =
        options.local_rdf_min_units > 0.0 ? options.local_rdf_min_units : 0.5;
    const double local_max_units = options.local_rdf_max_units > 0.0
                                       ? options.local_rdf_max_units
                                       : std::max(a.diameter, a.length) / unit + 0.5;
    local.bin_width = options.local_rdf_bin_over_dp * d_p;
    local.r_min = std::min(local_min_units * unit, 0.5 * rdf_options.r_max);
    local.r_max = capped_r_max(local.r_min, std::min(local_max_units * unit, rdf_options.r_max),
                               local.bin_width, half_width);
    a.rdf_local = radial_distribution(positions, a.widths, a.slab, local);

    const std::vector<int> slab_members = particles_in_slab(positions, a.slab);
    a.orientation_slab =
        orientation_of(axes, slab_members, a.aspect_ratio, options.orientation_bin_degrees);
    const std::vector<int> bottom = bottom_layer_particles(
        positions, axes, radii, lengths, 0.0, options.bottom_layer_tolerance_over_dp * d_p);
    a.orientation_bottom_layer =
        orientation_of(axes, bottom, a.aspect_ratio, options.orientation_bin_degrees);

    a.stacks = paper_stack_statistics(positions, axes, radii, lengths, a.widths);

    a.coordination_by_particle = contact_partner_counts(run.contacts, positions.size());
    a.in_slab.assign(positions.size(), 0);
    for (int k : slab_members) a.in_slab[static_cast<std::size_t>(k)] = 1;
    a.in_bottom_layer.assign(positions.size(), 0);
    for (int k : bottom) a.in_bottom_layer[static_cast<std::size_t>(k)] = 1;
    a.particle_weight = config.particles.density * volume(shape) * standard_gravity;

    ForceOptions slab_forces;
    slab_forces.restrict_to_slab = true;
    slab_forces.slab = a.slab;
    a.forces_slab = force_statistics(run.contacts, slab_forces);
    ForceOptions bed_forces;
    bed_forces.profile_bin_height = options.force_profile_bin_over_dp * d_p;
    a.forces_bed = force_statistics(run.contacts, bed_forces);

    a.positions = std::move(positions);
    a.axes = axes;
    a.radii = std::move(radii);
    a.lengths = std::move(lengths);
    a.analysis_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    a.threads = omp_get_max_threads();
    return a;
}

nlohmann::ordered_json analysis_json(const RunAnalysis& a) {
    Json j;
    j["units"] = {{"length", "m (keys ending _m)"},
                  {"force", "N (keys ending _N)"},
                  {"angle", "degrees (keys ending _deg)"},
                  {"rdf_r", "units of min(D, L) (keys with _over_min_dl)"},
                  {"time", "s (keys ending _s)"},
                  {"other", "dimensionless"}};
    j["run"] = {{"directory", a.directory.string()},
                {"particle_count", a.particle_count},
                {"particle_contact_count", a.particle_contact_count},
                {"wall_contact_count", a.wall_contact_count},
                {"aspect_ratio_L_over_D", a.aspect_ratio},
                {"equivalent_diameter_m", a.equivalent_diameter},
                {"diameter_m", a.diameter},
                {"length_m", a.length},
                {"box_width_x_m", a.widths.x},
                {"box_width_y_m", a.widths.y},
                {"particle_weight_N", a.particle_weight},
                {"gravity_m_s2", standard_gravity}};
    j["packing"] = {{"packing_density", a.packing.packing_density},
                    {"porosity", a.packing.porosity},
                    {"slab_bottom_m", a.packing.slab_bottom},
                    {"slab_top_m", a.packing.slab_top},
                    {"bed_top_m", a.packing.bed_top},
                    {"H_max_m", a.packing.max_height},
                    {"particles_in_slab", a.packing.particles_in_slab},
                    {"solid_volume_m3", a.packing.solid_volume},
                    {"box_area_m2", a.packing.box_area}};
    {
        const ContainerAnalysis& c = a.container;
        const bool tube = c.shape == "tube";
        Json container = {
            {"shape", c.shape},
            {"periodic_images", c.periodic},
            {"diameter_m", tube ? Json(c.tube_diameter) : Json()},
            {"axis_x_m", tube ? Json(c.axis_x) : Json()},
            {"axis_y_m", tube ? Json(c.axis_y) : Json()},
            {"cross_section_area_m2", c.cross_section_area},
            {"equal_volume_sphere_diameter_m", c.equal_volume_sphere_diameter},
            {"tube_to_particle_ratio", tube ? Json(c.tube_to_particle_ratio) : Json()},
            {"bulk_porosity", c.bulk_porosity},
            {"bulk_z_range_m", Json::array({c.bulk_band.z_low, c.bulk_band.z_high})},
            {"particles_touching_wall", c.particles_touching_wall},
            {"fraction_touching_wall", c.fraction_touching_wall},
            {"wall_profile_file", tube ? Json("radial_porosity.csv")
                                       : (c.shape == "box" ? Json("wall_porosity.csv") : Json())},
            {"wall_orientation_file", c.periodic ? Json() : Json("wall_orientation.csv")},
            {"wall_profile_bin_m", c.wall_profile.empty() ? Json()
                                                          : Json(c.wall_profile.front().high -
                                                                 c.wall_profile.front().low)}};
        container["touching_wall_rule"] =
            "particles with a contacts.csv wall row on a side wall or the tube (not the floor), "
            "over all particles";
        if (!c.periodic)
            container["closed_container_notes"] =
                "no periodic images: pairs (RDF, stacks, coordination within gaps) are counted "
                "only inside the container; packing density and bulk porosity use the "
                "container's cross-section; the RDF's ideal shells are clipped at the side walls "
                "as at the slab's planes (an ideal gas filling the container gives g = 1), so the "
                "centres' depletion layer at the wall makes g(r) a little below 1 at large r; "
                "the excluded-volume ratios are formulas of L/D alone and do not depend on the "
                "container";
        j["container"] = container;
    }
    j["sphericity"] = {{"sphericity", a.porosity_sphericity.sphericity},
                       {"porosity", a.porosity_sphericity.porosity}};
    Json ev = {{"spheroid_7a", a.excluded_volume.spheroid_7a},
               {"cylinder_7b_corrected", a.excluded_volume.cylinder_7b},
               {"cylinder_7b_as_printed", a.excluded_volume.cylinder_7b_as_printed},
               {"spherocylinder_7c_cylinder_part", a.excluded_volume.spherocylinder_7c_part}};
    ev["spherocylinder_7c_total_length"] = a.excluded_volume.spherocylinder_7c_total
                                               ? Json(*a.excluded_volume.spherocylinder_7c_total)
                                               : Json();
    j["excluded_volume_ratio"] = ev;
    const CoordinationStatistics& cn = a.coordination;
    j["coordination"] = {{"particle_count", cn.particle_count},
                         {"mean", cn.mean_coordination},
                         {"standard_deviation", cn.standard_deviation},
                         {"rattler_count", cn.rattler_count},
                         {"count_by_coordination", cn.count_by_coordination},
                         {"fraction_by_coordination", cn.fraction_by_coordination}};
    Json within = Json::object();
    // Only the gaps the box holds (mean_coordination_within_gaps): the others are left out.
    for (std::size_t k = 0; k < a.coordination_within_gap.size(); ++k)
        if (a.coordination_within_gap[k])
            within["dp_over_" + std::to_string(coordination_gap_divisors[k])] =
                *a.coordination_within_gap[k];
    j["coordination"]["mean_within_gap"] = within;
    j["coordination"]["mean_within_gap_rule"] =
        "mean over the slab particles of the pairs whose cylinders, grown to radius R + g/2 and "
        "length L + g with g = d_p/k for dp_over_k, overlap: every pair whose surfaces come "
        "within g, and across rims some up to sqrt(2) g apart (not the surface distance)";
    const ScenarioFractions& s = a.scenarios;
    j["scenarios"] = {{"total_contacts", s.total_contacts},
                      {"unlabelled_contacts", s.unlabelled_contacts},
                      {"face-face", s.face_face},
                      {"face-band", s.face_band},
                      {"face-edge", s.face_edge},
                      {"band-band", s.band_band},
                      {"band-band-parallel", s.band_band_parallel},
                      {"band-band-skewed", s.band_band_skewed},
                      {"band-edge", s.band_edge},
                      {"edge-edge", s.edge_edge}};
    const auto rdf_json = [](const RadialDistribution& r) {
        double peak_g = 0.0, peak_r = 0.0;
        for (std::size_t k = 0; k < r.g.size(); ++k) {
            if (r.g[k] > peak_g) {
                peak_g = r.g[k];
                peak_r = r.r_centre[k];
            }
        }
        return Json{{"length_unit_m", r.length_unit},
                    {"bin_width_over_min_dl", r.bin_width},
                    {"r_min_over_min_dl", r.r_low.empty() ? 0.0 : r.r_low.front()},
                    {"r_max_over_min_dl", r.r_high.empty() ? 0.0 : r.r_high.back()},
                    {"number_density_per_m3", r.density},
                    {"reference_count", r.reference_count},
                    {"peak_g", peak_g},
                    {"peak_r_over_min_dl", peak_r}};
    };
    j["rdf"] = rdf_json(a.rdf);
    j["rdf_local"] = rdf_json(a.rdf_local);
    j["orientation"] = {{"slab", orientation_json(a.orientation_slab)},
                        {"bottom_layer", orientation_json(a.orientation_bottom_layer)}};
    Json stacks = Json::array();
    for (const StackStatistics& st : a.stacks) {
        stacks.push_back({{"delta_cr_over_R", st.critical_radial_fraction},
                          {"stack_count", st.stack_count},
                          {"particles_in_stacks", st.particles_in_stacks},
                          {"joined_pairs", st.joined_pairs},
                          {"largest_stack", st.largest_stack},
                          {"mean_stack_size", st.mean_stack_size},
                          {"count_by_size", st.count_by_size}});
    }
    j["stacks"] = stacks;
    Json forces = force_scalars_json(a.forces_slab);
    forces["scope"] = "inter-particle contacts with their point in the slab";
    forces["bed"] = force_scalars_json(a.forces_bed);
    forces["bed"]["scope"] = "all inter-particle contacts (the profile's)";
    forces["linear_below_range"] = a.forces_slab.linear.below_range;
    forces["linear_above_range"] = a.forces_slab.linear.above_range;
    forces["log_below_range"] = a.forces_slab.logarithmic.below_range;
    forces["log_above_range"] = a.forces_slab.logarithmic.above_range;
    j["forces"] = forces;
    j["timing"] = {{"analysis_s", a.analysis_seconds}, {"threads", a.threads}};
    return j;
}

std::vector<CurveFile> analysis_csv_files(const RunAnalysis& a) {
    std::vector<CurveFile> files;
    {
        std::vector<std::vector<std::string>> rows;
        for (const DensityBin& b : a.density_profile)
            rows.push_back({num(b.z_centre), num(b.density)});
        files.push_back({"density_profile.csv", csv_text({"z_m", "density"}, rows)});
    }
    if (!a.container.wall_profile.empty()) {
        const bool tube = a.container.shape == "tube";
        const double d_pe = a.container.equal_volume_sphere_diameter;
        std::vector<std::vector<std::string>> rows;
        for (const PorosityBin& b : a.container.wall_profile)
            rows.push_back({num(b.centre), num(b.centre / d_pe), num(b.porosity)});
        if (tube)
            files.push_back(
                {"radial_porosity.csv", csv_text({"r_m", "r_over_dpe", "porosity"}, rows)});
        else
            files.push_back({"wall_porosity.csv",
                             csv_text({"distance_m", "distance_over_dpe", "porosity"}, rows)});
    }
    if (!a.container.periodic) {
        const double d_pe = a.container.equal_volume_sphere_diameter;
        std::vector<std::vector<std::string>> rows;
        for (const WallOrientationBin& b : a.container.wall_orientation)
            rows.push_back({num(b.centre), num(b.centre / d_pe), num(b.count),
                            num(b.mean_absolute_theta_z_deg),
                            num(b.mean_absolute_cos_wall_normal)});
        files.push_back(
            {"wall_orientation.csv", csv_text({"distance_m", "distance_over_dpe", "count",
                                               "mean_abs_theta_z_deg", "mean_abs_cos_wall_normal"},
                                              rows)});
    }
    files.push_back({"rdf.csv", rdf_csv(a.rdf)});
    files.push_back({"rdf_local.csv", rdf_csv(a.rdf_local)});
    files.push_back({"theta_z_hist.csv", theta_csv(a.orientation_slab)});
    files.push_back({"theta_z_hist_bottom.csv", theta_csv(a.orientation_bottom_layer)});
    files.push_back({"abs_theta_z_hist.csv", abs_theta_csv(a.orientation_slab)});
    files.push_back({"abs_theta_z_hist_bottom.csv", abs_theta_csv(a.orientation_bottom_layer)});
    {
        std::vector<std::vector<std::string>> rows;
        const CoordinationStatistics& cn = a.coordination;
        for (std::size_t k = 0; k < cn.count_by_coordination.size(); ++k) {
            rows.push_back({std::to_string(k), num(cn.count_by_coordination[k]),
                            num(cn.fraction_by_coordination[k])});
        }
        files.push_back({"coordination_hist.csv", csv_text({"cn", "count", "fraction"}, rows)});
    }
    {
        // The six paper categories sum to 1; the two band-band rows split band-band.
        const ScenarioFractions& s = a.scenarios;
        const std::vector<std::vector<std::string>> rows{
            {"face-face", num(s.face_face_count), num(s.face_face), ""},
            {"face-band", num(s.face_band_count), num(s.face_band), ""},
            {"face-edge", num(s.face_edge_count), num(s.face_edge), ""},
            {"band-band", num(s.band_band_count), num(s.band_band), ""},
            {"band-edge", num(s.band_edge_count), num(s.band_edge), ""},
            {"edge-edge", num(s.edge_edge_count), num(s.edge_edge), ""},
            {"band-band-parallel", num(s.band_band_parallel_count), num(s.band_band_parallel),
             "band-band"},
            {"band-band-skewed", num(s.band_band_skewed_count), num(s.band_band_skewed),
             "band-band"}};
        files.push_back({"scenario_fractions.csv",
                         csv_text({"scenario", "count", "fraction", "part_of"}, rows)});
    }
    {
        std::vector<std::vector<std::string>> rows;
        for (const StackStatistics& st : a.stacks) {
            for (std::size_t size = 2; size < st.count_by_size.size(); ++size) {
                if (st.count_by_size[size] == 0) continue;
                rows.push_back({num(st.critical_radial_fraction), std::to_string(size),
                                num(st.count_by_size[size])});
            }
        }
        files.push_back({"stack_sizes.csv", csv_text({"delta_cr_over_r", "size", "count"}, rows)});
    }
    files.push_back({"force_pdf_linear.csv", force_pdf_csv(a.forces_slab.linear)});
    files.push_back({"force_pdf_log.csv", force_pdf_csv(a.forces_slab.logarithmic)});
    {
        const ForceProfile& fp = a.forces_bed.profile;
        std::vector<std::vector<std::string>> rows;
        for (std::size_t k = 0; k < fp.mean_force.size(); ++k) {
            rows.push_back({num(fp.z_low[k]), num(fp.z_high[k]), num(fp.z_centre[k]),
                            num(fp.contact_count[k]), num(fp.mean_force[k])});
        }
        files.push_back({"force_profile.csv", csv_text({"z_low_m", "z_high_m", "z_centre_m",
                                                        "contact_count", "mean_force_N"},
                                                       rows)});
    }
    {
        // The formulas' V_ex / V_p against L/D (Fig. 5); 7c twice, as the L/D of the cylinder
        // part and as the total length (defined from L/D = 1).
        std::vector<std::vector<std::string>> rows;
        for (double x : excluded_volume_curve_aspect_ratios()) {
            const Cylinder c = equal_volume_cylinder(1.0, x);
            rows.push_back({num(x), num(spheroid_excluded_volume_ratio(x)),
                            num(cylinder_excluded_volume_ratio(x)),
                            num(cylinder_excluded_volume_ratio_as_printed(x)),
                            num(spherocylinder_excluded_volume_ratio(x)),
                            x >= 1.0 ? num(spherocylinder_excluded_volume_ratio(x - 1.0)) : "",
                            num(sphericity(c))});
        }
        files.push_back({"excluded_volume_curves.csv",
                         csv_text({"aspect_ratio", "spheroid_7a", "cylinder_7b_corrected",
                                   "cylinder_7b_as_printed", "spherocylinder_7c_cylinder_part",
                                   "spherocylinder_7c_total_length", "sphericity"},
                                  rows)});
    }
    {
        // One row per particle id: what the pictures colour by, and CN over all contacts.
        std::vector<std::string> header{"id", "x_m",     "y_m",         "z_m", "ax",
                                        "ay", "az",      "R_m",         "L_m", "theta_z_deg",
                                        "cn", "in_slab", "bottom_layer"};
        for (const StackStatistics& st : a.stacks)
            header.push_back("stack_" + num(st.critical_radial_fraction));
        std::vector<std::vector<std::string>> rows;
        for (std::size_t k = 0; k < a.positions.size(); ++k) {
            const Vec3& x = a.positions[k];
            const Vec3& axis = a.axes[k];
            const double theta =
                std::asin(std::clamp(axis.z, -1.0, 1.0)) * 180.0 / std::numbers::pi;
            std::vector<std::string> row{std::to_string(k)};
            for (double value :
                 {x.x, x.y, x.z, axis.x, axis.y, axis.z, a.radii[k], a.lengths[k], theta})
                row.push_back(num(value));
            for (int value :
                 {a.coordination_by_particle[k], int{a.in_slab[k]}, int{a.in_bottom_layer[k]}})
                row.push_back(num(value));
            for (const StackStatistics& st : a.stacks) row.push_back(num(st.stack_of[k]));
            rows.push_back(std::move(row));
        }
        files.push_back({"particle_measures.csv", csv_text(header, rows)});
    }
    return files;
}

std::vector<std::string> write_analysis(const std::filesystem::path& directory,
                                        const RunAnalysis& analysis) {
    // All or nothing: an analysis.json from before goes first, so that it never stands beside
    // curves of another analysis, and a file that cannot be written (a full disk) takes every
    // curve file with it, this call's and those an earlier analysis left.
    std::error_code ignored;
    std::filesystem::remove(directory / "analysis.json", ignored);
    const std::vector<CurveFile> files = analysis_csv_files(analysis);
    std::vector<std::string> written;
    try {
        for (const CurveFile& file : files) {
            io::write_file_atomic(directory / file.name, file.text);
            written.push_back(file.name);
        }
        // Last, so that a complete analysis.json means complete curves beside it.
        io::write_file_atomic(directory / "analysis.json", analysis_json(analysis).dump(2) + "\n");
    } catch (const std::runtime_error&) {
        for (const CurveFile& file : files) std::filesystem::remove(directory / file.name, ignored);
        throw;
    }
    written.push_back("analysis.json");
    return written;
}

std::string analysis_summary(const RunAnalysis& a) {
    std::string out;
    char line[256];
    const auto add = [&](const char* label, const std::string& value) {
        std::snprintf(line, sizeof line, "  %-28s %s\n", label, value.c_str());
        out += line;
    };
    const auto f = [](const char* format, auto... values) {
        char buffer[200];
        std::snprintf(buffer, sizeof buffer, format, values...);
        return std::string(buffer);
    };
    add("particles / contacts (+wall)",
        f("%d / %d (+%d)", a.particle_count, a.particle_contact_count, a.wall_contact_count));
    add("L/D, d_p", f("%.4g, %.4g m", a.aspect_ratio, a.equivalent_diameter));
    add("slab", f("%.5g .. %.5g m (H_max %.5g m), %zu particles", a.packing.slab_bottom,
                  a.packing.slab_top, a.packing.max_height, a.packing.particles_in_slab));
    add("packing density, porosity",
        f("%.4f, %.4f", a.packing.packing_density, a.packing.porosity));
    add("sphericity", f("%.4f", a.porosity_sphericity.sphericity));
    add("V_ex/V_p cylinder (7b)", f("%.4f", a.excluded_volume.cylinder_7b));
    add("mean CN (std)",
        f("%.3f (%.3f)", a.coordination.mean_coordination, a.coordination.standard_deviation));
    const ScenarioFractions& s = a.scenarios;
    add("scenarios ff/fb/fe/bb/be/ee", f("%.3f %.3f %.3f %.3f %.3f %.3f", s.face_face, s.face_band,
                                         s.face_edge, s.band_band, s.band_edge, s.edge_edge));
    add("chi slab / bottom layer",
        f("%.3f / %.3f (%s)", a.orientation_slab.order, a.orientation_bottom_layer.order,
          a.orientation_slab.order_form.c_str()));
    std::string stacks;
    for (const StackStatistics& st : a.stacks) {
        stacks += (stacks.empty() ? "" : ", ") + f("%d", st.stack_count);
    }
    add("stacks at 0.05/0.1/0.15 R", stacks);
    add("<f>, >2<f>, <0.2<f> (slab)",
        f("%.4g N, %.3f, %.3f", a.forces_slab.mean_force, a.forces_slab.fraction_above_two_mean,
          a.forces_slab.fraction_below_fifth_mean));
    add("analysis time",
        f("%.3f s, %d thread%s", a.analysis_seconds, a.threads, a.threads == 1 ? "" : "s"));
    return out;
}

}  // namespace cylpack::analysis
