// The files of a run directory (run_output.hpp).
#include "io/run_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "io/source_revision.hpp"
#include "io/vtk_writer.hpp"

namespace cylpack::io {
namespace {

// %.17g: the fewest format that reads back as the same double for any value.
void append_number(std::string& out, double value) {
    char buffer[32];
    const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value == 0.0 ? 0.0 : value);
    out.append(buffer, static_cast<std::size_t>(n));
}

void append_numbers(std::string& out, std::initializer_list<double> values) {
    for (double v : values) {
        out += ',';
        append_number(out, v);
    }
}

}  // namespace

std::string packing_csv(const Simulation& s) {
    std::string out(packing_header);
    out += '\n';
    for (std::size_t p = 0; p < s.size(); ++p) {
        const Vec3 x = s.positions()[p], v = s.velocities()[p], w = s.angular_velocities()[p];
        const Quat q = s.orientations()[p];
        out += std::to_string(s.ids()[p]);
        append_numbers(out, {x.x, x.y, x.z, q.w, q.x, q.y, q.z, s.radii()[p], s.lengths()[p], v.x,
                             v.y, v.z, w.x, w.y, w.z});
        out += '\n';
    }
    return out;
}

std::string contacts_csv(const Simulation& s) {
    std::string out(contacts_header);
    out += '\n';
    const auto row = [&out](std::int64_t i, std::int64_t j, std::string_view wall,
                            const ContactGeometry& g, Scenario scenario, const ContactForce& f) {
        out += std::to_string(i) + ',' + std::to_string(j) + ',';
        out += wall.empty() ? "particle" : "wall";
        out += ',';
        out += scenario_name(scenario);
        append_numbers(out, {g.overlap, g.normal.x, g.normal.y, g.normal.z, g.point.x, g.point.y,
                             g.point.z, f.normal_force, f.tangential_force.x, f.tangential_force.y,
                             f.tangential_force.z});
        out += ',';
        out += wall;
        out += '\n';
    };
    for (const PairContact& c : s.pair_contacts()) {
        row(s.ids()[c.i], s.ids()[c.j], "", c.geometry, s.scenario_of(c), c.force);
    }
    for (const WallContact& c : s.wall_contacts()) {
        row(s.ids()[c.particle], wall_id, s.container().names[c.wall], c.geometry,
            c.geometry.scenario, c.force);
    }
    return out;
}

void write_contact_frame(const std::filesystem::path& path, const Simulation& s, double time,
                         VtkEncoding encoding) {
    std::vector<std::int64_t> id_i, id_j;
    std::vector<Vec3> start, end, tangential;
    std::vector<double> normal_force, overlap;
    std::vector<Scenario> scenario;
    const auto add = [&](std::size_t i, std::int64_t j, Vec3 to, const ContactGeometry& g,
                         Scenario label, const ContactForce& f) {
        id_i.push_back(s.ids()[i]);
        id_j.push_back(j);
        start.push_back(s.positions()[i]);
        end.push_back(to);
        normal_force.push_back(f.normal_force);
        tangential.push_back(f.tangential_force);
        overlap.push_back(g.overlap);
        scenario.push_back(label);
    };
    const PeriodicBox& box = s.settings().box;
    for (const PairContact& c : s.pair_contacts()) {
        const Vec3 d = box.minimum_image(s.positions()[c.j] - s.positions()[c.i]);
        add(c.i, s.ids()[c.j], s.positions()[c.i] + d, c.geometry, s.scenario_of(c), c.force);
    }
    for (const WallContact& c : s.wall_contacts())
        add(c.particle, wall_id, c.geometry.point, c.geometry, c.geometry.scenario, c.force);
    ContactFrameView view;
    view.id_i = id_i;
    view.id_j = id_j;
    view.start = start;
    view.end = end;
    view.normal_force = normal_force;
    view.tangential_force = tangential;
    view.overlap = overlap;
    view.scenario = scenario;
    write_contacts_vtp(path, view, time, encoding);
}

double crude_solid_fraction(const Simulation& s) {
    double top = 0.0, solid = 0.0;
    for (std::size_t p = 0; p < s.size(); ++p) {
        const Cylinder c{s.radii()[p], s.lengths()[p]};
        const Vec3 a = body_z(s.orientations()[p]);
        top = std::max(top, s.positions()[p].z + support_extent(c, a, Vec3{0.0, 0.0, 1.0}));
        solid += volume(c);
    }
    const Vec3 size = s.settings().box.size();
    const double container = size.x * size.y * top;
    return container > 0.0 ? solid / container : 0.0;
}

std::string summary_json(const RunSummary& summary, const RunDescription& d, const Simulation& s) {
    nlohmann::ordered_json j;
    j["settle_reason"] = d.error.empty() ? stop_reason_name(summary.reason) : "error";
    if (!d.error.empty()) j["error"] = d.error;
    if (!d.analysis_error.empty()) j["analysis_error"] = d.analysis_error;
    if (!d.report_error.empty()) j["report_error"] = d.report_error;
    j["settle_criterion"] = s.settling_criterion();
    j["windowed_kinetic_energy_per_particle_relative_to_m_g_dp"] =
        s.windowed_relative_kinetic_energy();
    j["steps"] = summary.total_steps;
    j["simulated_time"] = summary.simulated_time;
    // wall_time: the whole run, every session of a resumed one; session_wall_time and the rates:
    // this session's.
    const bool earlier_known = std::isfinite(d.earlier_wall_time);
    j["wall_time"] = summary.wall_time + (earlier_known ? d.earlier_wall_time : 0.0);
    j["wall_time_covers_every_session"] = earlier_known;
    j["session_wall_time"] = summary.wall_time;
    j["resumed_at_step"] = d.resumed_at_step;
    j["steps_per_second"] = summary.steps_per_second;
    j["particle_steps_per_second"] = summary.particle_steps_per_second;
    j["threads"] = d.threads;
    j["particle_count"] = summary.particle_count;
    j["pair_contacts"] = summary.pair_contacts;
    j["wall_contacts"] = summary.wall_contacts;
    j["neighbor_rebuilds"] = summary.neighbor_rebuilds;
    j["max_overlap"] = summary.max_overlap;
    j["max_overlap_relative_to_equivalent_diameter"] =
        d.equivalent_diameter > 0.0 ? summary.max_overlap / d.equivalent_diameter : 0.0;
    j["kinetic_energy"] = summary.kinetic_energy;
    j["kinetic_energy_per_particle_relative_to_m_g_dp"] = summary.relative_kinetic_energy;
    j["time_step"] = d.time_step.time_step;
    j["time_step_reason"] = d.time_step.reason;
    j["rayleigh_time"] = d.time_step.estimate.rayleigh_time;
    j["hertz_contact_time"] = d.time_step.estimate.hertz_contact_time;
    j["impact_velocity"] = d.time_step.estimate.impact_velocity;
    j["wall_impact_overlap"] = d.time_step.estimate.wall_impact_overlap;
    j["restitution_coefficient"] = d.restitution;
    j["restitution_coefficient_unclipped_equivalent"] = d.restitution_unclipped;
    j["crude_solid_fraction"] = crude_solid_fraction(s);
    // Wall time by part of the step in this process (a resumed run counts from the resume).
    const StepTimings& t = s.timings();
    j["wall_time_by_part"] = {
        {"integration", t.integration},   {"neighbor_search", t.neighbor_search},
        {"narrow_phase", t.narrow_phase}, {"contact_merge", t.contact_merge},
        {"contact_law", t.contact_law},   {"reduction", t.reduction}};
    const double computations =
        static_cast<double>(std::max<std::int64_t>(1, t.force_computations));
    j["mean_candidate_pairs"] = static_cast<double>(t.candidate_pairs) / computations;
    j["mean_cached_separations"] = static_cast<double>(t.cached_separations) / computations;
    j["mean_warm_starts"] = static_cast<double>(t.warm_starts) / computations;
    // Provenance: the binary that wrote this summary (a resumed run's earlier sessions are in
    // log.txt, which every session starts with its own revision).
    j["cylpack_version"] = CYLPACK_VERSION;
    j["source_revision"] = source_revision();
    return j.dump(2) + "\n";
}

namespace {

// The names of the top of a run directory that pour and analyze write (analyze_run.cpp's
// analysis_csv_files and write_analysis for the analysis).
constexpr std::string_view run_file_names[] = {"config.toml",
                                               "packing.csv",
                                               "contacts.csv",
                                               "summary.json",
                                               "log.txt",
                                               "checkpoint.bin",
                                               "checkpoint_at_error.bin",
                                               "particles.pvd",
                                               "contacts.pvd",
                                               "surfaces.vtp",
                                               "analysis.json",
                                               "density_profile.csv",
                                               "rdf.csv",
                                               "rdf_local.csv",
                                               "theta_z_hist.csv",
                                               "theta_z_hist_bottom.csv",
                                               "abs_theta_z_hist.csv",
                                               "abs_theta_z_hist_bottom.csv",
                                               "coordination_hist.csv",
                                               "scenario_fractions.csv",
                                               "stack_sizes.csv",
                                               "force_pdf_linear.csv",
                                               "force_pdf_log.csv",
                                               "force_profile.csv",
                                               "excluded_volume_curves.csv",
                                               "particle_measures.csv"};

std::string_view without_tmp(std::string_view name) {
    return name.ends_with(".tmp") ? name.substr(0, name.size() - 4) : name;
}

// particles_<digits>.vtp or contacts_<digits>.vtp (pour_command.cpp's frame names).
bool is_frame_name(std::string_view name) {
    name = without_tmp(name);
    for (std::string_view prefix : {"particles_", "contacts_"}) {
        if (!name.starts_with(prefix) || !name.ends_with(".vtp")) continue;
        const std::string_view digits = name.substr(prefix.size(), name.size() - prefix.size() - 4);
        return !digits.empty() && std::all_of(digits.begin(), digits.end(),
                                              [](char c) { return c >= '0' && c <= '9'; });
    }
    return false;
}

// What tools/report.py and tools/render_bed.py write into report/.
bool is_report_name(std::string_view name) {
    name = without_tmp(name);
    for (std::string_view extension : {".html", ".png", ".svg", ".pdf", ".pov"})
        if (name.size() > extension.size() && name.ends_with(extension)) return true;
    return false;
}

bool is_run_file_name(std::string_view name) {
    name = without_tmp(name);
    return std::find(std::begin(run_file_names), std::end(run_file_names), name) !=
           std::end(run_file_names);
}

// The regular files (or symlinks) of folder whose names `wanted` accepts.
void add_files(const std::filesystem::path& folder, bool (*wanted)(std::string_view),
               std::vector<std::filesystem::path>& out) {
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) return;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
        const auto status = entry.symlink_status(error);
        if (error || std::filesystem::is_directory(status)) continue;
        if (wanted(entry.path().filename().string())) out.push_back(entry.path());
    }
}

}  // namespace

RunDirectoryState run_directory_state(const std::filesystem::path& directory) {
    std::error_code error;
    if (std::filesystem::exists(directory / "summary.json", error))
        return RunDirectoryState::finished;
    if (std::filesystem::exists(directory / "checkpoint.bin", error))
        return RunDirectoryState::interrupted;
    return RunDirectoryState::empty;
}

std::vector<std::filesystem::path> run_files(const std::filesystem::path& directory) {
    std::vector<std::filesystem::path> files;
    add_files(directory, is_run_file_name, files);
    add_files(directory / "frames", is_frame_name, files);
    add_files(directory / "report", is_report_name, files);
    std::sort(files.begin(), files.end());
    return files;
}

std::size_t remove_run_files(const std::filesystem::path& directory) {
    const std::vector<std::filesystem::path> files = run_files(directory);
    for (const auto& file : files) {
        std::error_code error;
        std::filesystem::remove(file, error);
        if (error)
            throw std::runtime_error("cannot remove " + file.string() + ": " + error.message());
    }
    for (const char* folder : {"frames", "report"}) {
        std::error_code error;
        if (std::filesystem::is_empty(directory / folder, error) && !error)
            std::filesystem::remove(directory / folder, error);
    }
    return files.size();
}

RunLog::RunLog(const std::filesystem::path& path)
    : file_(path, std::ios::app), terminal_(isatty(STDERR_FILENO) != 0) {
    if (!file_) throw std::runtime_error("cannot open " + path.string());
}

void RunLog::line(const std::string& text) {
    if (transient_shown_) {
        std::cerr << "\r\033[K";
        transient_shown_ = false;
    }
    std::cerr << text << '\n';
    file_ << text << '\n';
    file_.flush();
}

void RunLog::file_only(const std::string& text) {
    file_ << text << '\n';
    file_.flush();
}

void RunLog::transient(const std::string& text) {
    if (!terminal_) return;
    std::cerr << "\r\033[K" << text << std::flush;
    transient_shown_ = true;
}

}  // namespace cylpack::io
