// Checkpoint files: the bit-exact state of a run (SimulationState) with its config, for --resume.
//
// Format, version 3 (all numbers little-endian, doubles as IEEE-754 binary64 bit patterns):
//   header, 40 bytes:
//     magic     8 bytes  "CYLPCKPT"
//     version   u32      3 (versions 1 and 2, one floor contact per particle, are refused)
//     byte order u32     0x01020304 as written by the writer (refused if it reads otherwise)
//     payload   u64      length in bytes of what follows the header
//     checksum  u64      FNV-1a 64 of the payload
//     reserved  u64      0
//   payload:
//     config    u64 length + bytes: to_toml() of the resolved config the state belongs to
//     wall_time f64: wall-clock seconds the run had taken when this was written, over all its
//               resumptions
//     scalars   step_count i64, time_step f64, forces_ready u8, grid_built u8, skin f64,
//               neighbor_rebuilds i64, kinetic_energy f64, max_overlap f64,
//               hold_start_step i64, settling_window_count i64, settling_window_sum f64
//     arrays    each as u64 count + raw elements: radius, length (f64); position, velocity,
//               angular_momentum (WORLD), angular_velocity, force, torque (3 f64); orientation
//               (4 f64, w x y z); particle_kinetic_energy (f64); grid_positions_at_build
//               (3 f64); settling_window (f64)
//     contacts  u64 count, then per pair: i i32, j i32, geometry, warm start, history_before,
//               force
//     walls     u64 count, then per touching wall contact, sorted by (particle, wall, feature):
//               particle i32, wall i32 (index into the container's walls), feature i32,
//               geometry, saddle_overlap f64, history_before, force
//   geometry = touching u8, scenario u8, overlap f64, normal 3 f64, point 3 f64
//   warm start = level f64 (m; -inf for none), support zone of i u8, of j u8 (0 dome, 1 barrel,
//              2 rim): the energy-consistent contact's state for the next step (WarmStart)
//   history  = tangential_displacement 3 f64
//   force    = force_on_i, torque_on_i, torque_on_j 3 f64 each, history, normal_force f64,
//              tangential_force 3 f64, sliding u8
// The reader checks everything before it builds anything: a file it refuses leaves no partial
// state behind.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/simulation.hpp"

namespace cylpack::io {

inline constexpr std::string_view checkpoint_magic = "CYLPCKPT";
inline constexpr std::uint32_t checkpoint_version = 3;
inline constexpr std::string_view checkpoint_file_name = "checkpoint.bin";

// A checkpoint that cannot be used; what() names the file and what is wrong with it.
class CheckpointError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct Checkpoint {
    std::string config_text;  // to_toml() of the run's config
    // Wall-clock seconds of the run up to this state, all resumptions (--resume) together. Not
    // part of the physics: a resumed run's bits do not depend on it.
    double wall_time = 0.0;
    SimulationState state;
};

// FNV-1a 64 (Fowler, Noll, Vo): a checksum against torn or flipped bytes, not an authenticator.
std::uint64_t fnv1a_64(std::string_view bytes);

// The file's bytes and their parse; serialize(parse(b)) == b.
std::string serialize_checkpoint(const Checkpoint& checkpoint);
// source_name names the file in messages. Throws CheckpointError.
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& source_name);

// Written through "<path>.tmp", fsync of file and directory, and a rename, so that a crash at
// any moment leaves either the old checkpoint or the new one, never a torn file. A write that
// fails (std::runtime_error naming the file and the reason) removes the .tmp.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace cylpack::io
