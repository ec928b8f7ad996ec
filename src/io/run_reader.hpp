// Reading a run directory (config.toml, packing.csv, contacts.csv) back into typed data.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/cylinder.hpp"
#include "io/config.hpp"
#include "io/contact_record.hpp"

namespace cylpack::io {

// Every problem found while reading a run; what() lists them one per line, each as
// "file:line:column: message" (line and column 1-based, left out where none applies).
class RunReadError : public std::runtime_error {
  public:
    explicit RunReadError(std::vector<std::string> problems);
    const std::vector<std::string>& problems() const { return problems_; }

  private:
    std::vector<std::string> problems_;
};

// The particles of packing.csv, indexed by particle id (the file may list them in any order, but
// the ids must be exactly 0..N-1, since contacts.csv refers to them).
struct RunPacking {
    std::vector<Pose> poses;               // centre (m) and unit orientation
    std::vector<Cylinder> shapes;          // R, L (m)
    std::vector<Vec3> velocities;          // m/s
    std::vector<Vec3> angular_velocities;  // world, rad/s
};

struct RunData {
    std::filesystem::path directory;
    Config config;
    RunPacking packing;
    std::vector<ContactRecord> contacts;  // file order; j = wall_id for walls
};

// packing.csv: header naming at least id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz (any order,
// extra columns ignored). Throws RunReadError for an unreadable file, a bad header, a malformed
// or non-finite number, R or L not positive, a quaternion whose length is off 1 by more than
// 1e-6 (closer ones are normalised), duplicate ids or ids that are not 0..N-1, no particles.
RunPacking read_packing_csv(const std::filesystem::path& path);

// contacts.csv: header naming at least i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz.
// i and j are ids in [0, particle_count); j = -1 is a wall, and so is j = `wall`, the older form
// (no partner or wall columns). Optional columns of the current form, checked where present:
// partner (`particle` or `wall`, as j says) and wall (a DESIGN.md wall name in a wall row, empty in
// a particle row). The scenario is a DESIGN.md label (`none` included). Throws RunReadError as
// read_packing_csv does, and for ids out of range, i == j, partner or wall at odds with j, and
// unknown scenario labels. Every wall is j = wall_id; the wall's name is kept in
// ContactRecord::wall (empty in the older form, whose only wall is the floor).
std::vector<ContactRecord> read_contacts_csv(const std::filesystem::path& path,
                                             std::size_t particle_count);

// contacts.csv's rows against the counts pour recorded in directory/summary.json from the same
// state (pair_contacts, wall_contacts): a file cut at a row boundary reads without a syntax
// error, and only the counts show it. Throws RunReadError naming the file, the counts expected
// and found; does nothing where summary.json is absent, does not parse or lacks the counts (a run
// directory another tool wrote).
void check_contact_counts(const std::filesystem::path& directory,
                          const std::vector<ContactRecord>& contacts);

// The whole run: config.toml through load_config (its ConfigError becomes a RunReadError that
// names the file), then packing.csv and contacts.csv, checked against summary.json's counts
// (check_contact_counts).
RunData read_run(const std::filesystem::path& directory);

}  // namespace cylpack::io
