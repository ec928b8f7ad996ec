// `cylpack export`'s work: a run directory's packing as a binary STL (and OBJ) of closed shells.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/bed_mesh.hpp"

namespace cylpack::mesh {

struct BedExportSettings {
    std::optional<std::filesystem::path> stl;  // binary STL to write
    std::optional<std::filesystem::path> obj;  // Wavefront OBJ to write
    BedMeshSettings mesh;
};

struct BedExportSummary {
    std::size_t particle_count = 0;
    std::size_t shell_count = 0;
    std::size_t triangle_count = 0;
    std::size_t clipped_particle_count = 0;  // particles cut by a box face or the floor
    int segments = 0;
    double shrink = 1.0;
    double mesh_volume = 0.0;      // sum of the shells' volumes, m^3
    double cylinder_volume = 0.0;  // sum of pi (F R)^2 (F L) over the particles, m^3
    // The particle pairs of contacts.csv, and those whose shrunk cylinders still overlap (exact
    // test, collide at the minimum image); their inscribed shells may or may not. Pairs not in
    // contact cannot come to overlap, since each shrunk cylinder lies inside its own. False where
    // contacts.csv is missing or unreadable, with the reason in contacts_note.
    bool contacts_checked = false;
    std::size_t pair_contacts = 0;
    std::size_t still_overlapping = 0;
    double deepest_remaining_overlap = 0.0;  // m
    std::string contacts_note;
    std::vector<std::filesystem::path> written;
};

// A file that could not be written (exit status 1); what() names it.
class BedExportWriteError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Reads run/config.toml (the box) and run/packing.csv, makes the bed's shells (bed_mesh.hpp) in
// the config's periodic box, floor at z = 0, and writes each requested file atomically (temporary
// file and rename; io::write_file_atomic); checks the pairs of run/contacts.csv, where there is
// one, for overlaps left after the shrink. Throws io::RunReadError for a missing or unreadable
// directory, config.toml or packing.csv, naming it; std::invalid_argument for settings out
// of range or no file asked for; BedExportWriteError when a file cannot be written.
BedExportSummary export_bed(const std::filesystem::path& run, const BedExportSettings& settings);

}  // namespace cylpack::mesh
