// VTK XML PolyData (.vtp) frames of particles, cylinder surfaces and contacts, and .pvd series.
//
// File format, fixed here once:
//  - VTK XML PolyData in one of two encodings (VtkEncoding), both of which ParaView reads:
//    binary (the default): every point and cell array as zlib-compressed raw bytes in the
//      file's <AppendedData encoding="raw">, VTKFile version="1.0" header_type="UInt64"
//      compressor="vtkZLibDataCompressor", as VTK's own writer lays it out: each array's
//      DataArray element has format="appended" and offset="N", N the byte offset of its data
//      from the byte after the "_" that opens the appended block; there, the array is a UInt64
//      header {number of blocks, uncompressed block size (32768 bytes), uncompressed size of the
//      last block (0 when it is full), compressed size of each block} followed by the blocks, each
//      compressed on its own with zlib's compress2 (zlib stream format, readable by uncompress).
//      Bytes are in the machine's order, which byte_order names. A particle frame is about a
//      third of its ASCII size and the surfaces about a sixth, for a few times the formatting
//      time (bench/README.md has the sizes and times). The field data (TimeValue,
//      scenario_names) stays inline ASCII, so that `head` shows a frame's time. A generic XML
//      parser reads the markup up to <AppendedData, as VTK's own reader does; the raw bytes after
//      it are not XML.
//    ascii: format="ascii" for every DataArray (VTKFile version="0.1"), so that any XML parser
//      reads the files as they are and a diff shows what changed. Float64 arrays hold the
//      shortest decimal text that reads back as the same double (std::to_chars, at most 17
//      significant digits); Float32 arrays the shortest that reads back as the same float (at most
//      9).
//  - Integers are Int64 (ids, connectivity, offsets) or Int32 (codes).
//  - Non-finite values are refused (std::domain_error naming the file, array and tuple), in both
//    encodings: VTK's ASCII reader cannot parse "nan" or "inf" and would reject the whole file,
//    and a non-finite state is a bug for the engine's own checks to catch.
//  - Every file is written to "<path>.tmp" and renamed onto <path> only once complete, so a viewer
//    or a crash never sees half a frame. Failures throw std::runtime_error naming the path.
//  - Field data "TimeValue" (Float64, 1 tuple) carries the simulated time (s) where one is given.
//
// Units are SI and vectors world-frame, as everywhere in cylpack.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "contact/contact_geometry.hpp"
#include "geometry/vec.hpp"
#include "io/contact_record.hpp"

namespace cylpack::io {

// How the point and cell arrays of a .vtp file are stored (see the top of this file).
enum class VtkEncoding { binary, ascii };

// "binary", "ascii": the values of the config key output.vtk_encoding.
std::string_view vtk_encoding_name(VtkEncoding encoding);
// The encoding of a name vtk_encoding_name gives; nothing for any other text.
std::optional<VtkEncoding> parse_vtk_encoding(std::string_view name);

// One frame of particle state as plain spans over structure-of-arrays storage (no copy).
// `position`, `orientation`, `radius` and `length` must all have the same size N; `id`,
// `velocity` and `angular_velocity` either size N or empty, meaning array index and zero.
struct ParticleFrameView {
    std::span<const std::int64_t> id;
    std::span<const Vec3> position;          // centre of mass, m
    std::span<const Vec3> velocity;          // m/s
    std::span<const Vec3> angular_velocity;  // rad/s, world frame
    std::span<const Quat> orientation;       // body -> world; body z is the cylinder axis
    std::span<const double> radius;          // m
    std::span<const double> length;          // m

    std::size_t size() const { return position.size(); }
};

// One frame of the contact list, all spans of the same size M. Each contact is drawn as a line
// from `start` (centre of i) to `end`: the centre of j as seen from i (its nearest periodic image,
// so that a contact across the periodic boundary does not span the box), or the contact point for
// a wall contact (id_j = wall_id).
struct ContactFrameView {
    std::span<const std::int64_t> id_i;
    std::span<const std::int64_t> id_j;
    std::span<const Vec3> start;             // m
    std::span<const Vec3> end;               // m
    std::span<const double> normal_force;    // magnitude F_n >= 0, N
    std::span<const Vec3> tangential_force;  // vector F_t on i, N
    std::span<const double> overlap;         // m
    std::span<const Scenario> scenario;

    std::size_t size() const { return id_i.size(); }
};

// Angle (degrees) between a cylinder axis and the horizontal plane, asin(a_z) in [-90, 90], with
// the sign of a_z: 0 for a lying cylinder, +-90 for a standing one. A cylinder is symmetric, so a
// and -a describe the same body and the sign only follows the body z axis; |theta_z| is the
// physical angle. The range matches the paper's Fig. 9 histograms (-90...90).
double axis_elevation_degrees(Vec3 axis);

// |theta_z| (degrees), the physical angle of the axis to the horizontal plane, in [0, 90]: the same
// for a and -a.
double axis_angle_to_horizontal_degrees(Vec3 axis);

// One vertex per particle with point data: id (Int64), velocity, angular_velocity, axis (unit,
// world), orientation (quaternion w, x, y, z, body -> world), size (D, D, L: diameter, diameter,
// length, m, the body-frame extents along body x, y and z), radius, length, speed, theta_z_deg
// (signed, axis_elevation_degrees) and absolute_theta_z_deg (|theta_z|, the active scalar), all
// Float64; velocity is the active vector.
// A glyph of a cylinder of diameter 1 and length 1 along its own z axis, scaled component-wise by
// `size` and rotated by the quaternion `orientation`, is the particle for any L/D: in ParaView,
// the 3D Glyphs representation with Orientation Mode "Quaternion" on orientation, Scale Mode
// "Vector Components" on size and scale factor 1 (ParaView's cylinder glyph, of that diameter and
// length, lies along y: rotate it 90 degrees about x in its glyph transform).
void write_particles_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                         double time, VtkEncoding encoding = VtkEncoding::binary);

inline constexpr int default_surface_segments = 24;

// Each cylinder as a closed, outward-oriented triangle surface: a polygon of `segments` (>= 3)
// vertices on each face, band quads split into two triangles and each face a fan about its centre
// point, so 2*segments + 2 points and 4*segments triangles per particle; the polygon's vertices
// lie on the true circles. Points are Float32 (enough to draw; halves the file). Cell data: id
// (Int64), theta_z_deg (signed) and absolute_theta_z_deg (|theta_z|, the active scalar, so that
// ParaView colours by orientation), both Float32.
// Faces share their rim vertices with the band: apply "Generate Surface Normals" (feature angle
// 30 degrees splits the rims) for smooth shading.
void write_particle_surfaces_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                                 int segments = default_surface_segments,
                                 std::optional<double> time = std::nullopt,
                                 VtkEncoding encoding = VtkEncoding::binary);

// The contact network as one line cell per contact (two points each, not shared). Cell data:
// fn (N, active scalar), tangential_force (3 components, N), force_magnitude sqrt(fn^2 + |ft|^2),
// overlap (m), scenario (Int32 code, the value of the Scenario enum), id_i and id_j (Int64,
// wall_id for a wall). Field data "scenario_names" (String, one per code, in code order) maps
// codes to the labels of scenario_name.
void write_contacts_vtp(const std::filesystem::path& path, const ContactFrameView& view,
                        double time, VtkEncoding encoding = VtkEncoding::binary);

// One frame of a ParaView Data collection: simulated time (s) and the data file, best given
// relative to the .pvd's folder so that the run folder can be moved.
struct PvdEntry {
    double time = 0.0;
    std::string file;
};

// Writes a .pvd collection (plain XML text in either encoding) listing the entries in increasing
// time (stable for equal times), so that ParaView opens the series as an animation. Atomic, so it
// may be rewritten after each frame while ParaView has it open.
void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries);

// A growing time series: add() appends a frame and rewrites the .pvd at once, so the collection
// on disk is always complete up to the last frame written.
class PvdSeries {
  public:
    explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}

    void add(double time, std::string file);
    const std::vector<PvdEntry>& entries() const { return entries_; }
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
    std::vector<PvdEntry> entries_;
};

}  // namespace cylpack::io
