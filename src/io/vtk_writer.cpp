// VTK XML PolyData and .pvd writers: one buffered, atomically renamed stream per file, its arrays
// as text or zlib-compressed appended binary.
#include "io/vtk_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "geometry/cylinder.hpp"
#include "io/atomic_file.hpp"

namespace cylpack::io {
namespace {

// Bytes are gathered in one buffer and handed to the file in large blocks: a 10,000-particle
// surface frame is ~50 MB of ASCII, and per-value stream insertion or string building would
// dominate the run. The file is an AtomicFile ("<path>.tmp" until commit() renames it).
class BufferedFile {
  public:
    explicit BufferedFile(std::filesystem::path path) : file_(std::move(path)) {
        buffer_.reserve(flush_threshold + 4096);
    }

    const std::filesystem::path& path() const { return file_.path(); }

    void text(std::string_view s) {
        buffer_.append(s);
        if (buffer_.size() >= flush_threshold) flush();
    }

    void integer(std::int64_t value) { append_chars(value); }

    // Shortest text that reads back to the same value; std::to_chars never allocates. Negative
    // zero is written as 0 (as io::format_number does), so that files do not differ by "-0".
    void number(double value) { append_chars(value == 0.0 ? 0.0 : value); }
    void number(float value) { append_chars(value == 0.0f ? 0.0f : value); }

    void commit() {
        flush();
        file_.commit();
    }

  private:
    static constexpr std::size_t flush_threshold = std::size_t{1} << 20;

    template <class T>
    void append_chars(T value) {
        char digits[32];
        const auto result = std::to_chars(digits, digits + sizeof digits, value);
        buffer_.append(digits, result.ptr);
        if (buffer_.size() >= flush_threshold) flush();
    }

    void flush() {
        if (buffer_.empty()) return;
        file_.write(buffer_);
        buffer_.clear();
    }

    AtomicFile file_;
    std::string buffer_;
};

// The VTK type name of each value type the writers store.
template <class T>
constexpr std::string_view vtk_type_name() {
    if constexpr (std::is_same_v<T, double>) return "Float64";
    if constexpr (std::is_same_v<T, float>) return "Float32";
    if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
    if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
}

// One VTK XML file being written: the markup streams to the file, and the data arrays either go
// into it as text (ascii) or, compressed, into the appended block that end_document_and_commit()
// writes after the markup (binary). Arrays are written one at a time: begin_array<T>, its values
// (of type T) in order, end_array.
class VtkXmlFile {
  public:
    VtkXmlFile(std::filesystem::path path, VtkEncoding encoding)
        : out_(std::move(path)), encoding_(encoding) {}

    const std::filesystem::path& path() const { return out_.path(); }

    // Markup.
    void text(std::string_view s) { out_.text(s); }
    void integer(std::int64_t value) { out_.integer(value); }
    void number(double value) { out_.number(value); }

    // Opens the document: <?xml?> and <VTKFile type="..."> with the attributes of the encoding.
    void begin_document(std::string_view type) {
        text("<?xml version=\"1.0\"?>\n<VTKFile type=\"");
        text(type);
        if (encoding_ == VtkEncoding::ascii) {
            text("\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
            return;
        }
        // Version 1.0 is what VTK writes for 64-bit headers (0.1 files have 32-bit ones).
        text("\" version=\"1.0\" byte_order=\"");
        text(std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
        text("\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n");
    }

    // A DataArray of value type T (double, float, std::int64_t, std::int32_t) and `components`
    // values per tuple; ascii puts `per_line` values on each line of text.
    template <class T>
    void begin_array(std::string_view name, int components, std::size_t per_line) {
        array_name_ = name;
        components_ = static_cast<std::size_t>(components);
        per_line_ = per_line;
        values_ = 0;
        word_size_ = sizeof(T);
        text("        <DataArray type=\"");
        text(vtk_type_name<T>());
        text("\" Name=\"");
        text(name);
        text("\"");
        if (components != 1) {
            text(" NumberOfComponents=\"");
            integer(components);
            text("\"");
        }
        if (encoding_ == VtkEncoding::ascii) {
            text(" format=\"ascii\">\n");
            return;
        }
        // The arrays before this one are complete, so its data start where theirs end.
        text(" format=\"appended\" offset=\"");
        integer(static_cast<std::int64_t>(appended_.size()));
        text("\"/>\n");
        block_.clear();
        blocks_.clear();
        block_sizes_.clear();
    }

    template <class T>
    void value(T v) {
        check_value(v);
        if (encoding_ == VtkEncoding::ascii) {
            separate();
            append_text(v);
        } else {
            append_bytes(v);
        }
        ++values_;
    }

    // The same value `count` times, formatted once (surface cell data repeat a particle's value
    // over its triangles).
    template <class T>
    void repeat(T v, std::size_t count) {
        check_value(v);
        if constexpr (std::is_floating_point_v<T>) v = v == T{0} ? T{0} : v;  // no "-0" text
        if (encoding_ == VtkEncoding::ascii) {
            char digits[32];
            const auto end = std::to_chars(digits, digits + sizeof digits, v).ptr;
            const std::string_view formatted(digits, static_cast<std::size_t>(end - digits));
            for (std::size_t k = 0; k < count; ++k, ++values_) {
                separate();
                text(formatted);
            }
        } else {
            for (std::size_t k = 0; k < count; ++k, ++values_) append_bytes(v);
        }
    }

    void end_array() {
        if (encoding_ == VtkEncoding::ascii) {
            text("\n        </DataArray>\n");
            return;
        }
        if (!block_.empty()) compress_block();
        // The compressed-block header, as vtkXMLWriter::CreateCompressionHeader lays it out.
        const std::uint64_t total = static_cast<std::uint64_t>(values_) * word_size_;
        append_header_word(block_sizes_.size());
        append_header_word(block_size);
        append_header_word(total % block_size);
        for (const std::uint64_t size : block_sizes_) append_header_word(size);
        appended_ += blocks_;
    }

    // Closes the document (appending the binary data) and renames the file into place.
    void end_document_and_commit() {
        if (encoding_ == VtkEncoding::binary) {
            // VTK's reader takes the data to start after the first "_" of the element's content.
            text("  <AppendedData encoding=\"raw\">\n   _");
            text(appended_);
            text("\n  </AppendedData>\n");
        }
        text("</VTKFile>\n");
        out_.commit();
    }

  private:
    // VTK's default block size; a multiple of every word size, so no value straddles two blocks.
    static constexpr std::size_t block_size = 32768;
    // zlib's fastest level: on 10,000 cylinders in random poses it makes files as small as the
    // default level 6 does (surfaces 10.5 MB against 10.6 MB: the positions' low bits do not
    // compress at any level, the connectivity does at every one) in about a third of the time.
    static constexpr int compression_level = Z_BEST_SPEED;

    // VTK's ASCII reader rejects "nan"/"inf" and with them the whole file, so refuse them here
    // with enough context to find the culprit. A value of another type than the array's would
    // shift every later byte of the binary data.
    template <class T>
    void check_value(T v) const {
        if (sizeof(T) != word_size_) {
            throw std::logic_error("a " + std::to_string(sizeof(T)) + "-byte value in array " +
                                   array_name_ + " of " + std::to_string(word_size_) +
                                   "-byte values");
        }
        if constexpr (std::is_floating_point_v<T>) {
            if (!std::isfinite(v)) {
                throw std::domain_error("non-finite value in array " + array_name_ + " at tuple " +
                                        std::to_string(values_ / components_) + " of " +
                                        path().string());
            }
        }
    }

    // One tuple per line for vectors and a few values per line for scalars keep the file
    // readable without costing more than one separator per value.
    void separate() {
        if (values_ == 0) return;
        text(values_ % per_line_ == 0 ? "\n" : " ");
    }

    template <class T>
    void append_text(T v) {
        if constexpr (std::is_floating_point_v<T>) {
            out_.number(v);
        } else {
            out_.integer(v);
        }
    }

    // Negative zero is stored as 0, as the text has it, so that both encodings hold the same bits.
    template <class T>
    void append_bytes(T v) {
        if constexpr (std::is_floating_point_v<T>) v = v == T{0} ? T{0} : v;
        char bytes[sizeof(T)];
        std::memcpy(bytes, &v, sizeof(T));
        block_.append(bytes, sizeof(T));
        if (block_.size() == block_size) compress_block();
    }

    void append_header_word(std::uint64_t word) {
        char bytes[sizeof word];
        std::memcpy(bytes, &word, sizeof word);
        appended_.append(bytes, sizeof word);
    }

    void compress_block() {
        uLongf compressed_size = compressBound(static_cast<uLong>(block_.size()));
        const std::size_t start = blocks_.size();
        blocks_.resize(start + compressed_size);
        const int status =
            compress2(reinterpret_cast<Bytef*>(blocks_.data() + start), &compressed_size,
                      reinterpret_cast<const Bytef*>(block_.data()),
                      static_cast<uLong>(block_.size()), compression_level);
        if (status != Z_OK) {
            throw std::runtime_error("zlib compress2 failed (" + std::to_string(status) +
                                     ") for array " + array_name_ + " of " + path().string());
        }
        blocks_.resize(start + compressed_size);
        block_sizes_.push_back(compressed_size);
        block_.clear();
    }

    BufferedFile out_;
    VtkEncoding encoding_;
    // The array being written.
    std::string array_name_;
    std::size_t components_ = 1;
    std::size_t per_line_ = 1;
    std::size_t values_ = 0;
    std::size_t word_size_ = 1;
    // binary: the uncompressed block being filled, the array's compressed blocks and their sizes,
    // and every finished array's header and blocks.
    std::string block_;
    std::string blocks_;
    std::vector<std::uint64_t> block_sizes_;
    std::string appended_;
};

template <class Get>
void write_scalar_float64(VtkXmlFile& out, std::string_view name, std::size_t count, Get get) {
    out.begin_array<double>(name, 1, 6);
    for (std::size_t k = 0; k < count; ++k) out.value(static_cast<double>(get(k)));
    out.end_array();
}

template <class Get>
void write_vector_float64(VtkXmlFile& out, std::string_view name, std::size_t count, Get get) {
    out.begin_array<double>(name, 3, 3);
    for (std::size_t k = 0; k < count; ++k) {
        const Vec3 v = get(k);
        out.value(v.x);
        out.value(v.y);
        out.value(v.z);
    }
    out.end_array();
}

template <class T, class Get>
void write_integers(VtkXmlFile& out, std::string_view name, std::size_t count, Get get) {
    out.begin_array<T>(name, 1, 12);
    for (std::size_t k = 0; k < count; ++k) out.value(static_cast<T>(get(k)));
    out.end_array();
}

// Field data stay ASCII in both encodings: one value and a short table, readable with `head`.
void write_time_value(VtkXmlFile& out, double time) {
    if (!std::isfinite(time)) {
        throw std::domain_error("non-finite value in array TimeValue at tuple 0 of " +
                                out.path().string());
    }
    out.text(
        "        <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
        "format=\"ascii\">");
    out.number(time);
    out.text("</DataArray>\n");
}

// Opens <PolyData>, its field data, and the single <Piece> with the counts VTK expects.
void begin_poly_data(VtkXmlFile& out, std::optional<double> time, std::size_t points,
                     std::size_t verts, std::size_t lines, std::size_t polys, bool scenario_names) {
    out.begin_document("PolyData");
    out.text("  <PolyData>\n");
    if (time || scenario_names) {
        out.text("    <FieldData>\n");
        if (time) write_time_value(out, *time);
        if (scenario_names) {
            // VTK writes ASCII string arrays as the byte values of each string, each ended by 0.
            out.text(
                "        <DataArray type=\"String\" Name=\"scenario_names\" NumberOfTuples=\"");
            out.integer(scenario_count);
            out.text("\" format=\"ascii\">\n");
            for (int code = 0; code < scenario_count; ++code) {
                for (const char c : scenario_name(static_cast<Scenario>(code))) {
                    out.integer(static_cast<unsigned char>(c));
                    out.text(" ");
                }
                out.text("0\n");
            }
            out.text("        </DataArray>\n");
        }
        out.text("    </FieldData>\n");
    }
    out.text("    <Piece NumberOfPoints=\"");
    out.integer(static_cast<std::int64_t>(points));
    out.text("\" NumberOfVerts=\"");
    out.integer(static_cast<std::int64_t>(verts));
    out.text("\" NumberOfLines=\"");
    out.integer(static_cast<std::int64_t>(lines));
    out.text("\" NumberOfStrips=\"0\" NumberOfPolys=\"");
    out.integer(static_cast<std::int64_t>(polys));
    out.text("\">\n");
}

void end_poly_data(VtkXmlFile& out) {
    out.text("    </Piece>\n  </PolyData>\n");
    out.end_document_and_commit();
}

// Connectivity and end offsets (VTK XML offsets are one past each cell, without a leading 0) of
// `cells` cells of `corners` consecutive points each.
void write_cells(VtkXmlFile& out, std::string_view element, std::size_t cells,
                 std::size_t corners) {
    out.text("      <");
    out.text(element);
    out.text(">\n");
    write_integers<std::int64_t>(out, "connectivity", cells * corners,
                                 [](std::size_t k) { return k; });
    write_integers<std::int64_t>(out, "offsets", cells,
                                 [corners](std::size_t k) { return (k + 1) * corners; });
    out.text("      </");
    out.text(element);
    out.text(">\n");
}

void require_size(std::size_t actual, std::size_t expected, bool may_be_empty,
                  std::string_view name, const std::filesystem::path& path) {
    if (actual == expected || (may_be_empty && actual == 0)) return;
    throw std::invalid_argument("view array " + std::string(name) + " has " +
                                std::to_string(actual) + " entries, expected " +
                                std::to_string(expected) + (may_be_empty ? " or 0" : "") +
                                " (writing " + path.string() + ")");
}

void check_view(const ParticleFrameView& view, const std::filesystem::path& path) {
    const std::size_t n = view.size();
    require_size(view.id.size(), n, true, "id", path);
    require_size(view.velocity.size(), n, true, "velocity", path);
    require_size(view.angular_velocity.size(), n, true, "angular_velocity", path);
    require_size(view.orientation.size(), n, false, "orientation", path);
    require_size(view.radius.size(), n, false, "radius", path);
    require_size(view.length.size(), n, false, "length", path);
}

void check_view(const ContactFrameView& view, const std::filesystem::path& path) {
    const std::size_t m = view.size();
    require_size(view.id_j.size(), m, false, "id_j", path);
    require_size(view.start.size(), m, false, "start", path);
    require_size(view.end.size(), m, false, "end", path);
    require_size(view.normal_force.size(), m, false, "normal_force", path);
    require_size(view.tangential_force.size(), m, false, "tangential_force", path);
    require_size(view.overlap.size(), m, false, "overlap", path);
    require_size(view.scenario.size(), m, false, "scenario", path);
}

std::int64_t particle_id(const ParticleFrameView& view, std::size_t k) {
    return view.id.empty() ? static_cast<std::int64_t>(k) : view.id[k];
}
Vec3 particle_velocity(const ParticleFrameView& view, std::size_t k) {
    return view.velocity.empty() ? Vec3{} : view.velocity[k];
}
Vec3 particle_angular_velocity(const ParticleFrameView& view, std::size_t k) {
    return view.angular_velocity.empty() ? Vec3{} : view.angular_velocity[k];
}
// Normalised first, so that a quaternion that has drifted slightly off unit length still draws a
// cylinder of the right shape.
Quat particle_orientation(const ParticleFrameView& view, std::size_t k) {
    return normalized(view.orientation[k]);
}

void escape_xml_attribute(VtkXmlFile& out, std::string_view value) {
    for (const char c : value) {
        switch (c) {
            case '&':
                out.text("&amp;");
                break;
            case '<':
                out.text("&lt;");
                break;
            case '>':
                out.text("&gt;");
                break;
            case '"':
                out.text("&quot;");
                break;
            case '\'':
                out.text("&apos;");
                break;
            default:
                out.text(std::string_view(&c, 1));
        }
    }
}

}  // namespace

std::string_view vtk_encoding_name(VtkEncoding encoding) {
    return encoding == VtkEncoding::ascii ? "ascii" : "binary";
}

std::optional<VtkEncoding> parse_vtk_encoding(std::string_view name) {
    for (const VtkEncoding encoding : {VtkEncoding::binary, VtkEncoding::ascii}) {
        if (name == vtk_encoding_name(encoding)) return encoding;
    }
    return std::nullopt;
}

double axis_elevation_degrees(Vec3 axis) {
    const double a_z = std::clamp(normalized(axis).z, -1.0, 1.0);
    return std::asin(a_z) * (180.0 / std::numbers::pi);
}

double axis_angle_to_horizontal_degrees(Vec3 axis) {
    return std::fabs(axis_elevation_degrees(axis));
}

void write_particles_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                         double time, VtkEncoding encoding) {
    check_view(view, path);
    const std::size_t n = view.size();
    VtkXmlFile out(path, encoding);
    begin_poly_data(out, time, n, n, 0, 0, false);

    out.text("      <PointData Scalars=\"absolute_theta_z_deg\" Vectors=\"velocity\">\n");
    write_integers<std::int64_t>(out, "id", n, [&](std::size_t k) { return particle_id(view, k); });
    write_vector_float64(out, "velocity", n,
                         [&](std::size_t k) { return particle_velocity(view, k); });
    write_vector_float64(out, "angular_velocity", n,
                         [&](std::size_t k) { return particle_angular_velocity(view, k); });
    write_vector_float64(out, "axis", n, [&](std::size_t k) {
        return normalized(body_z(particle_orientation(view, k)));
    });
    out.begin_array<double>("orientation", 4, 4);
    for (std::size_t k = 0; k < n; ++k) {
        const Quat q = particle_orientation(view, k);
        out.value(q.w);
        out.value(q.x);
        out.value(q.y);
        out.value(q.z);
    }
    out.end_array();
    // Extents along body x, y, z: what a glyph of a unit cylinder along z is scaled by.
    write_vector_float64(out, "size", n, [&](std::size_t k) {
        const double diameter = 2.0 * view.radius[k];
        return Vec3{diameter, diameter, view.length[k]};
    });
    write_scalar_float64(out, "radius", n, [&](std::size_t k) { return view.radius[k]; });
    write_scalar_float64(out, "length", n, [&](std::size_t k) { return view.length[k]; });
    write_scalar_float64(out, "speed", n,
                         [&](std::size_t k) { return norm(particle_velocity(view, k)); });
    write_scalar_float64(out, "theta_z_deg", n, [&](std::size_t k) {
        return axis_elevation_degrees(body_z(particle_orientation(view, k)));
    });
    write_scalar_float64(out, "absolute_theta_z_deg", n, [&](std::size_t k) {
        return axis_angle_to_horizontal_degrees(body_z(particle_orientation(view, k)));
    });
    out.text("      </PointData>\n");

    out.text("      <Points>\n");
    write_vector_float64(out, "Points", n, [&](std::size_t k) { return view.position[k]; });
    out.text("      </Points>\n");
    write_cells(out, "Verts", n, 1);
    end_poly_data(out);
}

void write_particle_surfaces_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                                 int segments, std::optional<double> time, VtkEncoding encoding) {
    check_view(view, path);
    if (segments < 3) {
        throw std::invalid_argument("surface segments must be >= 3, got " +
                                    std::to_string(segments) + " (writing " + path.string() + ")");
    }
    const std::size_t n = view.size();
    const auto s = static_cast<std::size_t>(segments);
    const std::size_t points_per_particle = 2 * s + 2;
    const std::size_t triangles_per_particle = 4 * s;

    // One table of the polygon's angles for all particles.
    std::vector<double> cosines(s), sines(s);
    for (std::size_t k = 0; k < s; ++k) {
        const double phi = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(s);
        cosines[k] = std::cos(phi);
        sines[k] = std::sin(phi);
    }

    VtkXmlFile out(path, encoding);
    begin_poly_data(out, time, n * points_per_particle, 0, 0, n * triangles_per_particle, false);

    // Per particle: bottom ring 0..s-1 (body z = -L/2), top ring s..2s-1, then the bottom and top
    // face centres; angles increase counter-clockwise seen from +body z.
    out.text("      <Points>\n");
    out.begin_array<float>("Points", 3, 3);
    const auto point = [&](Vec3 p) {
        out.value(static_cast<float>(p.x));
        out.value(static_cast<float>(p.y));
        out.value(static_cast<float>(p.z));
    };
    for (std::size_t i = 0; i < n; ++i) {
        const Quat q = particle_orientation(view, i);
        const Vec3 u = view.radius[i] * rotate(q, Vec3{1.0, 0.0, 0.0});
        const Vec3 v = view.radius[i] * rotate(q, Vec3{0.0, 1.0, 0.0});
        const Vec3 half_axis = 0.5 * view.length[i] * body_z(q);
        const Vec3 bottom = view.position[i] - half_axis;
        const Vec3 top = view.position[i] + half_axis;
        for (std::size_t k = 0; k < s; ++k) point(bottom + cosines[k] * u + sines[k] * v);
        for (std::size_t k = 0; k < s; ++k) point(top + cosines[k] * u + sines[k] * v);
        point(bottom);
        point(top);
    }
    out.end_array();
    out.text("      </Points>\n");

    // Triangles wound counter-clockwise seen from outside, so their normals point outward.
    out.text("      <Polys>\n");
    out.begin_array<std::int64_t>("connectivity", 1, 3);
    const auto triangle = [&](std::size_t a, std::size_t b, std::size_t c) {
        out.value(static_cast<std::int64_t>(a));
        out.value(static_cast<std::int64_t>(b));
        out.value(static_cast<std::int64_t>(c));
    };
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t base = i * points_per_particle;
        const std::size_t bottom_centre = base + 2 * s;
        const std::size_t top_centre = bottom_centre + 1;
        for (std::size_t k = 0; k < s; ++k) {
            const std::size_t next = (k + 1) % s;
            const std::size_t b0 = base + k, b1 = base + next;
            const std::size_t t0 = base + s + k, t1 = base + s + next;
            triangle(b0, b1, t1);
            triangle(b0, t1, t0);
            triangle(bottom_centre, b1, b0);
            triangle(top_centre, t0, t1);
        }
    }
    out.end_array();
    write_integers<std::int64_t>(out, "offsets", n * triangles_per_particle,
                                 [](std::size_t k) { return 3 * (k + 1); });
    out.text("      </Polys>\n");

    out.text("      <CellData Scalars=\"absolute_theta_z_deg\">\n");
    out.begin_array<std::int64_t>("id", 1, 12);
    for (std::size_t i = 0; i < n; ++i) out.repeat(particle_id(view, i), triangles_per_particle);
    out.end_array();
    for (const bool absolute : {false, true}) {
        out.begin_array<float>(absolute ? "absolute_theta_z_deg" : "theta_z_deg", 1, 12);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3 axis = body_z(particle_orientation(view, i));
            const double theta =
                absolute ? axis_angle_to_horizontal_degrees(axis) : axis_elevation_degrees(axis);
            out.repeat(static_cast<float>(theta), triangles_per_particle);
        }
        out.end_array();
    }
    out.text("      </CellData>\n");
    end_poly_data(out);
}

void write_contacts_vtp(const std::filesystem::path& path, const ContactFrameView& view,
                        double time, VtkEncoding encoding) {
    check_view(view, path);
    const std::size_t m = view.size();
    VtkXmlFile out(path, encoding);
    begin_poly_data(out, time, 2 * m, 0, m, 0, true);

    out.text("      <CellData Scalars=\"fn\" Vectors=\"tangential_force\">\n");
    write_scalar_float64(out, "fn", m, [&](std::size_t k) { return view.normal_force[k]; });
    write_vector_float64(out, "tangential_force", m,
                         [&](std::size_t k) { return view.tangential_force[k]; });
    write_scalar_float64(out, "force_magnitude", m, [&](std::size_t k) {
        const double fn = view.normal_force[k];
        return std::sqrt(fn * fn + norm_squared(view.tangential_force[k]));
    });
    write_scalar_float64(out, "overlap", m, [&](std::size_t k) { return view.overlap[k]; });
    write_integers<std::int32_t>(out, "scenario", m,
                                 [&](std::size_t k) { return static_cast<int>(view.scenario[k]); });
    write_integers<std::int64_t>(out, "id_i", m, [&](std::size_t k) { return view.id_i[k]; });
    write_integers<std::int64_t>(out, "id_j", m, [&](std::size_t k) { return view.id_j[k]; });
    out.text("      </CellData>\n");

    out.text("      <Points>\n");
    write_vector_float64(out, "Points", 2 * m, [&](std::size_t k) {
        return k % 2 == 0 ? view.start[k / 2] : view.end[k / 2];
    });
    out.text("      </Points>\n");
    write_cells(out, "Lines", m, 2);
    end_poly_data(out);
}

void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries) {
    std::vector<const PvdEntry*> ordered;
    ordered.reserve(entries.size());
    for (const PvdEntry& entry : entries) ordered.push_back(&entry);
    std::stable_sort(ordered.begin(), ordered.end(),
                     [](const PvdEntry* a, const PvdEntry* b) { return a->time < b->time; });

    // Markup only, the same in either encoding.
    VtkXmlFile out(path, VtkEncoding::ascii);
    out.begin_document("Collection");
    out.text("  <Collection>\n");
    for (std::size_t k = 0; k < ordered.size(); ++k) {
        if (!std::isfinite(ordered[k]->time)) {
            throw std::domain_error("non-finite timestep of data set " + std::to_string(k) +
                                    " of " + path.string());
        }
        out.text("    <DataSet timestep=\"");
        out.number(ordered[k]->time);
        out.text("\" group=\"\" part=\"0\" file=\"");
        escape_xml_attribute(out, ordered[k]->file);
        out.text("\"/>\n");
    }
    out.text("  </Collection>\n");
    out.end_document_and_commit();
}

void PvdSeries::add(double time, std::string file) {
    entries_.push_back({time, std::move(file)});
    try {
        write_pvd(path_, entries_);
    } catch (...) {
        // Keep the list in step with the file on disk, so a retry does not list the frame twice.
        entries_.pop_back();
        throw;
    }
}

}  // namespace cylpack::io
