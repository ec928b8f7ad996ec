// Reading a run, meshing its bed and writing the files (bed_export.hpp).
#include "mesh/bed_export.hpp"

#include <algorithm>
#include <cstdio>

#include "contact/cylinder_cylinder.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "io/run_reader.hpp"
#include "mesh/mesh_files.hpp"
#include "walls/container.hpp"

namespace cylpack::mesh {
namespace {

// The config of the run, its ConfigError turned into a RunReadError naming the file, as read_run
// does; packing.csv without contacts.csv, which the mesh does not need.
Config read_run_config(const std::filesystem::path& run) {
    std::error_code ec;
    if (!std::filesystem::is_directory(run, ec)) {
        throw io::RunReadError({run.string() + ": not a run directory (no such directory)"});
    }
    const std::filesystem::path path = run / "config.toml";
    if (!std::filesystem::exists(path, ec))
        throw io::RunReadError({path.string() + ": file not found"});
    try {
        return load_config(path);
    } catch (const ConfigError& e) {
        std::vector<std::string> problems(e.problems().begin(), e.problems().end());
        if (problems.empty()) problems.push_back(path.string() + ": " + e.what());
        throw io::RunReadError(problems);
    }
}

// The run's name for the STL header: the directory's last component.
std::string run_name(const std::filesystem::path& run) {
    std::filesystem::path normal = run.lexically_normal();
    if (normal.filename().empty()) normal = normal.parent_path();
    std::error_code ec;
    if (normal.filename() == "." || normal.filename() == ".." || normal.empty()) {
        const auto absolute = std::filesystem::weakly_canonical(run, ec);
        if (!ec) normal = absolute;
    }
    return normal.filename().string();
}

void write(const std::filesystem::path& path, const std::string& contents,
           BedExportSummary& summary) {
    try {
        io::write_file_atomic(path, contents);
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(path.string() + ".tmp", ec);
        const std::filesystem::path parent = path.parent_path();
        if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
            throw BedExportWriteError(path.string() + ": cannot write: no such directory " +
                                      parent.string());
        }
        throw BedExportWriteError(path.string() + ": cannot write (" + e.what() + ")");
    }
    summary.written.push_back(path);
}

// The pairs of contacts.csv whose cylinders, shrunk by F about their centres, still overlap.
void check_contacts(const std::filesystem::path& run, const io::RunPacking& packing,
                    const PeriodicBox& box, double shrink, BedExportSummary& summary) {
    std::vector<io::ContactRecord> contacts;
    try {
        contacts = io::read_contacts_csv(run / "contacts.csv", packing.poses.size());
    } catch (const io::RunReadError& e) {
        summary.contacts_note = e.problems().empty() ? e.what() : e.problems().front();
        return;
    }
    summary.contacts_checked = true;
    const auto shrunk = [&](int id) {
        const Cylinder& c = packing.shapes[static_cast<std::size_t>(id)];
        return Cylinder{shrink * c.radius, shrink * c.length};
    };
    for (const auto& c : contacts) {
        if (c.j == io::wall_id) continue;
        ++summary.pair_contacts;
        const Pose& pose_i = packing.poses[static_cast<std::size_t>(c.i)];
        Pose pose_j = packing.poses[static_cast<std::size_t>(c.j)];
        pose_j.position = pose_i.position + box.minimum_image(pose_j.position - pose_i.position);
        const ContactGeometry g = collide(shrunk(c.i), pose_i, shrunk(c.j), pose_j);
        if (!g.touching) continue;
        ++summary.still_overlapping;
        summary.deepest_remaining_overlap = std::max(summary.deepest_remaining_overlap, g.overlap);
    }
}

}  // namespace

BedExportSummary export_bed(const std::filesystem::path& run, const BedExportSettings& settings) {
    if (!settings.stl && !settings.obj) {
        throw std::invalid_argument("nothing to write: give --stl FILE and/or --obj FILE");
    }
    check_settings(settings.mesh);
    const Config config = read_run_config(run);
    const io::RunPacking packing = io::read_packing_csv(run / "packing.csv");
    // The run's box, the floor at z = 0: periodic in x and y for the paper's periodic_box, closed
    // for a box or tube, whose particles lie inside the walls whole (no image, no clip there).
    const bool periodic = container_is_periodic(
        container_shape_from_name(config.container.shape).value_or(ContainerShape::periodic_box));
    const PeriodicBox box{{0.0, 0.0, 0.0},
                          {config.box.width_x, config.box.width_y, config.box.height},
                          periodic,
                          periodic};
    const BedMesh mesh = bed_mesh(packing.poses, packing.shapes, box, settings.mesh);

    BedExportSummary summary;
    summary.particle_count = packing.poses.size();
    summary.shell_count = mesh.shells.size();
    summary.triangle_count = mesh.triangle_count();
    summary.segments = mesh.segments;
    summary.shrink = mesh.shrink;
    summary.mesh_volume = mesh.volume();
    const double f = mesh.shrink;
    for (const Cylinder& c : packing.shapes) summary.cylinder_volume += f * f * f * volume(c);
    std::vector<bool> clipped(packing.poses.size(), false);
    for (const auto& s : mesh.shells)
        if (s.clipped) clipped[static_cast<std::size_t>(s.particle_id)] = true;
    for (const bool c : clipped) summary.clipped_particle_count += c ? 1 : 0;

    check_contacts(run, packing, box, mesh.shrink, summary);

    char description[200];
    std::snprintf(description, sizeof description, "%zu particles, %zu shells, K=%d, shrink %g",
                  summary.particle_count, summary.shell_count, mesh.segments, mesh.shrink);
    const std::string name = run_name(run);
    if (settings.stl) {
        write(*settings.stl,
              binary_stl(mesh, "cylpack " CYLPACK_VERSION ", run " + name + ": " + description),
              summary);
    }
    if (settings.obj) {
        write(*settings.obj,
              wavefront_obj(mesh, "cylpack " CYLPACK_VERSION " export of run " + run.string() +
                                      "\n" + description +
                                      "\none object per closed shell, m, counter-clockwise "
                                      "seen from outside"),
              summary);
    }
    return summary;
}

}  // namespace cylpack::mesh
