// `cylpack export RUN --stl FILE`: the bed as closed shells for CFD meshing (src/mesh/bed_export).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.hpp"
#include "io/run_reader.hpp"
#include "mesh/bed_export.hpp"

namespace cylpack::cli {
namespace {

constexpr const char* help_footer = R"(
Reads RUN/config.toml (the box) and RUN/packing.csv and writes the bed for a CFD mesher:
  --stl FILE   binary STL (little-endian; 80-byte header naming cylpack and the run; per triangle
               the outward unit normal and three vertices as float32, m)
  --obj FILE   Wavefront OBJ, one object per shell (particle_<id>_image_<ix>_<iy>), shared vertices
Each particle is one closed shell (every edge shared by exactly two triangles, counter-clockwise
seen from outside): the prism on the regular K-gon inscribed in its end faces, so that the shell
lies inside the cylinder and its volume is (K / 2 pi) sin(2 pi / K) of the cylinder's (the default
K = 26 is the fewest within 1 %: 0.970 % short). A particle cut by the periodic box's x or y faces
is clipped there and capped, and so are its periodic images that enter the box; a particle below
the floor z = 0 is clipped at it. The union of the shells is the bed inside the box; shells of
touching or overlapping particles touch or overlap (no union is made): --shrink F (e.g. 0.985)
scales each particle about its centre by F so that they no longer touch; where RUN/contacts.csv
is there, the command says how many of its particle pairs still overlap when shrunk (exact
cylinders, whose inscribed shells lie inside them).
Files are written atomically (a temporary file and a rename). Exit status: 0 written, 1 a file
could not be written, 2 a usage or input error (no such run, a missing or bad config.toml or
packing.csv, a value out of range).
)";

struct ExportArguments {
    std::string run;
    std::optional<std::string> stl, obj;
    double shrink = 1.0;
    std::optional<int> resolution;
};

int run_export(const ExportArguments& arguments) {
    mesh::BedExportSettings settings;
    if (arguments.stl) settings.stl = *arguments.stl;
    if (arguments.obj) settings.obj = *arguments.obj;
    settings.mesh.shrink = arguments.shrink;
    // 0 stands for the default in the settings; on the command line it is a bad value.
    if (arguments.resolution && *arguments.resolution == 0) {
        std::cerr << "cylpack export: --resolution must be 3 to 10000 segments, got 0\n";
        return 2;
    }
    settings.mesh.segments = arguments.resolution.value_or(0);
    mesh::BedExportSummary summary;
    try {
        summary = mesh::export_bed(arguments.run, settings);
    } catch (const io::RunReadError& e) {
        for (const auto& problem : e.problems()) std::cerr << "cylpack export: " << problem << '\n';
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << "cylpack export: " << e.what() << '\n';
        return 2;
    } catch (const mesh::BedExportWriteError& e) {
        std::cerr << "cylpack export: " << e.what() << '\n';
        return 1;
    }
    const double difference = summary.mesh_volume / summary.cylinder_volume - 1.0;
    std::cout << "cylpack export: " << arguments.run << ": " << summary.particle_count
              << " particles (" << summary.clipped_particle_count
              << " cut by the box or the floor) as " << summary.shell_count << " closed shells, "
              << summary.triangle_count << " triangles, " << summary.segments
              << " segments, shrink " << summary.shrink << '\n'
              << "  volume " << summary.mesh_volume << " m^3 against " << summary.cylinder_volume
              << " m^3 of the cylinders (" << 100.0 * difference
              << " %; the floor's cut counts in it)\n";
    if (summary.contacts_checked) {
        std::cout << "  " << summary.still_overlapping << " of " << summary.pair_contacts
                  << " particle contacts of contacts.csv still overlap";
        if (summary.still_overlapping > 0) {
            std::cout << " (deepest " << summary.deepest_remaining_overlap
                      << " m): their shells may touch";
            if (summary.shrink == 1.0)
                std::cout << "; --shrink F opens gaps";
            else
                std::cout << "; a smaller --shrink opens them";
        }
        std::cout << '\n';
    } else {
        std::cout << "  contacts not checked: " << summary.contacts_note << '\n';
    }
    for (const auto& path : summary.written) std::cout << "  wrote " << path.string() << '\n';
    return 0;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_code) {
    auto* command = app.add_subcommand(
        "export", "The bed as closed triangle shells for CFD meshing (binary STL, OBJ)");
    auto arguments = std::make_shared<ExportArguments>();
    command->add_option("run", arguments->run, "Run directory (config.toml, packing.csv)")
        ->required();
    command->add_option("--stl", arguments->stl, "Binary STL file to write");
    command->add_option("--obj", arguments->obj, "Wavefront OBJ file to write");
    command->add_option("--shrink", arguments->shrink,
                        "Scale each particle about its centre by F, 0 < F <= 1 (default 1)");
    command->add_option("--resolution", arguments->resolution,
                        "Segments K around each cylinder, 3 to 10000 (default 26: volume within "
                        "1 %)");
    command->footer(help_footer);
    command->callback([&exit_code, arguments] { exit_code = run_export(*arguments); });
}

}  // namespace cylpack::cli
