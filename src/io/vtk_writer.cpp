// VTK XML PolyData and .pvd writers: one buffered, atomically renamed stream
// per file.
#include "io/vtk_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "geometry/cylinder.hpp"

namespace cylpack::io {
namespace {

// Text is gathered in one buffer and handed to stdio in large blocks: a
// 10,000-particle surface frame is ~50 MB, and per-value stream insertion or
// string building would dominate the run. The file is "<path>.tmp" until
// commit() renames it; destruction without commit() removes it.
class AtomicTextFile {
  public:
    explicit AtomicTextFile(std::filesystem::path path)
        : path_(std::move(path)), temp_path_(path_.string() + ".tmp") {
        file_ = std::fopen(temp_path_.c_str(), "wb");
        if (file_ == nullptr) fail("cannot create", errno);
        buffer_.reserve(flush_threshold + 4096);
    }
    AtomicTextFile(const AtomicTextFile&) = delete;
    AtomicTextFile& operator=(const AtomicTextFile&) = delete;
    ~AtomicTextFile() {
        if (file_ != nullptr) std::fclose(file_);
        if (!committed_) {
            std::error_code ignored;
            std::filesystem::remove(temp_path_, ignored);
        }
    }

    const std::filesystem::path& path() const { return path_; }

    void text(std::string_view s) {
        buffer_.append(s);
        if (buffer_.size() >= flush_threshold) flush();
    }

    void integer(std::int64_t value) { append_chars(value); }

    // Shortest text that reads back to the same value; std::to_chars never
    // allocates. Negative zero is written as 0 (as io::format_number does), so
    // that files do not differ by "-0".
    void number(double value) { append_chars(value == 0.0 ? 0.0 : value); }
    void number(float value) { append_chars(value == 0.0f ? 0.0f : value); }

    void commit() {
        flush();
        std::FILE* file = std::exchange(file_, nullptr);
        if (std::fclose(file) != 0) fail("cannot write", errno);
        std::error_code error;
        std::filesystem::rename(temp_path_, path_, error);
        if (error) {
            throw std::runtime_error("cannot rename " + temp_path_.string() + " to " +
                                     path_.string() + ": " + error.message());
        }
        committed_ = true;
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
        if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
            fail("cannot write", errno);
        }
        buffer_.clear();
    }

    [[noreturn]] void fail(const char* what, int error_number) const {
        throw std::runtime_error(std::string(what) + " " + temp_path_.string() + " (for " +
                                 path_.string() + "): " + std::strerror(error_number));
    }

    std::filesystem::path path_;
    std::filesystem::path temp_path_;
    std::FILE* file_ = nullptr;
    std::string buffer_;
    bool committed_ = false;
};

// VTK's ASCII reader rejects "nan"/"inf" and with them the whole file, so
// refuse them here with enough context to find the culprit.
template <class T>
T finite(T value, const AtomicTextFile& out, std::string_view array, std::size_t tuple) {
    if (!std::isfinite(value)) {
        throw std::domain_error("non-finite value in array " + std::string(array) + " at tuple " +
                                std::to_string(tuple) + " of " + out.path().string());
    }
    return value;
}

void begin_array(AtomicTextFile& out, std::string_view type, std::string_view name,
                 int components) {
    out.text("        <DataArray type=\"");
    out.text(type);
    out.text("\" Name=\"");
    out.text(name);
    out.text("\"");
    if (components != 1) {
        out.text(" NumberOfComponents=\"");
        out.integer(components);
        out.text("\"");
    }
    out.text(" format=\"ascii\">\n");
}

void end_array(AtomicTextFile& out) {
    out.text("\n        </DataArray>\n");
}

// One tuple per line for vectors and a few values per line for scalars keep the
// file readable without costing more than one separator per value.
void separator(AtomicTextFile& out, std::size_t index, std::size_t per_line) {
    if (index == 0) return;
    out.text(index % per_line == 0 ? "\n" : " ");
}

template <class Get>
void write_scalar_float64(AtomicTextFile& out, std::string_view name, std::size_t count, Get get) {
    begin_array(out, "Float64", name, 1);
    for (std::size_t k = 0; k < count; ++k) {
        separator(out, k, 6);
        out.number(finite(static_cast<double>(get(k)), out, name, k));
    }
    end_array(out);
}

template <class Get>
void write_vector_float64(AtomicTextFile& out, std::string_view name, std::size_t count, Get get) {
    begin_array(out, "Float64", name, 3);
    for (std::size_t k = 0; k < count; ++k) {
        separator(out, k, 1);
        const Vec3 v = get(k);
        out.number(finite(v.x, out, name, k));
        out.text(" ");
        out.number(finite(v.y, out, name, k));
        out.text(" ");
        out.number(finite(v.z, out, name, k));
    }
    end_array(out);
}

template <class Get>
void write_integers(AtomicTextFile& out, std::string_view type, std::string_view name,
                    std::size_t count, Get get) {
    begin_array(out, type, name, 1);
    for (std::size_t k = 0; k < count; ++k) {
        separator(out, k, 12);
        out.integer(static_cast<std::int64_t>(get(k)));
    }
    end_array(out);
}

void write_xml_header(AtomicTextFile& out, std::string_view type) {
    out.text("<?xml version=\"1.0\"?>\n<VTKFile type=\"");
    out.text(type);
    out.text("\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
}

void write_time_value(AtomicTextFile& out, double time) {
    out.text(
        "        <DataArray type=\"Float64\" Name=\"TimeValue\" "
        "NumberOfTuples=\"1\" "
        "format=\"ascii\">");
    out.number(finite(time, out, "TimeValue", 0));
    out.text("</DataArray>\n");
}

// Opens <PolyData>, its field data, and the single <Piece> with the counts VTK
// expects.
void begin_poly_data(AtomicTextFile& out, std::optional<double> time, std::size_t points,
                     std::size_t verts, std::size_t lines, std::size_t polys, bool scenario_names) {
    write_xml_header(out, "PolyData");
    out.text("  <PolyData>\n");
    if (time || scenario_names) {
        out.text("    <FieldData>\n");
        if (time) write_time_value(out, *time);
        if (scenario_names) {
            // VTK writes ASCII string arrays as the byte values of each string, each
            // ended by 0.
            out.text(
                "        <DataArray type=\"String\" Name=\"scenario_names\" "
                "NumberOfTuples=\"");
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

void end_poly_data(AtomicTextFile& out) {
    out.text("    </Piece>\n  </PolyData>\n</VTKFile>\n");
}

// Connectivity and end offsets (VTK XML offsets are one past each cell, without
// a leading 0) of `cells` cells of `corners` consecutive points each.
void write_cells(AtomicTextFile& out, std::string_view element, std::size_t cells,
                 std::size_t corners) {
    out.text("      <");
    out.text(element);
    out.text(">\n");
    write_integers(out, "Int64", "connectivity", cells * corners, [](std::size_t k) { return k; });
    write_integers(out, "Int64", "offsets", cells,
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
// Normalised first, so that a quaternion that has drifted slightly off unit
// length still draws a cylinder of the right shape.
Quat particle_orientation(const ParticleFrameView& view, std::size_t k) {
    return normalized(view.orientation[k]);
}

void escape_xml_attribute(AtomicTextFile& out, std::string_view value) {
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

double axis_elevation_degrees(Vec3 axis) {
    const double a_z = std::clamp(normalized(axis).z, -1.0, 1.0);
    return std::asin(a_z) * (180.0 / std::numbers::pi);
}

double axis_angle_to_horizontal_degrees(Vec3 axis) {
    return std::fabs(axis_elevation_degrees(axis));
}

void write_particles_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                         double time) {
    check_view(view, path);
    const std::size_t n = view.size();
    AtomicTextFile out(path);
    begin_poly_data(out, time, n, n, 0, 0, false);

    out.text(
        "      <PointData Scalars=\"absolute_theta_z_deg\" "
        "Vectors=\"velocity\">\n");
    write_integers(out, "Int64", "id", n, [&](std::size_t k) { return particle_id(view, k); });
    write_vector_float64(out, "velocity", n,
                         [&](std::size_t k) { return particle_velocity(view, k); });
    write_vector_float64(out, "angular_velocity", n,
                         [&](std::size_t k) { return particle_angular_velocity(view, k); });
    write_vector_float64(out, "axis", n, [&](std::size_t k) {
        return normalized(body_z(particle_orientation(view, k)));
    });
    begin_array(out, "Float64", "orientation", 4);
    for (std::size_t k = 0; k < n; ++k) {
        separator(out, k, 1);
        const Quat q = particle_orientation(view, k);
        const double components[4] = {q.w, q.x, q.y, q.z};
        for (std::size_t c = 0; c < 4; ++c) {
            if (c != 0) out.text(" ");
            out.number(finite(components[c], out, "orientation", k));
        }
    }
    end_array(out);
    // Extents along body x, y, z: what a glyph of a unit cylinder along z is
    // scaled by.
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
    out.commit();
}

void write_particle_surfaces_vtp(const std::filesystem::path& path, const ParticleFrameView& view,
                                 int segments, std::optional<double> time) {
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

    AtomicTextFile out(path);
    begin_poly_data(out, time, n * points_per_particle, 0, 0, n * triangles_per_particle, false);

    // Per particle: bottom ring 0..s-1 (body z = -L/2), top ring s..2s-1, then
    // the bottom and top face centres; angles increase counter-clockwise seen
    // from +body z.
    out.text("      <Points>\n");
    begin_array(out, "Float32", "Points", 3);
    const auto point = [&](Vec3 p, std::size_t particle) {
        out.number(finite(static_cast<float>(p.x), out, "Points", particle));
        out.text(" ");
        out.number(finite(static_cast<float>(p.y), out, "Points", particle));
        out.text(" ");
        out.number(finite(static_cast<float>(p.z), out, "Points", particle));
        out.text("\n");
    };
    for (std::size_t i = 0; i < n; ++i) {
        const Quat q = particle_orientation(view, i);
        const Vec3 u = view.radius[i] * rotate(q, Vec3{1.0, 0.0, 0.0});
        const Vec3 v = view.radius[i] * rotate(q, Vec3{0.0, 1.0, 0.0});
        const Vec3 half_axis = 0.5 * view.length[i] * body_z(q);
        const Vec3 bottom = view.position[i] - half_axis;
        const Vec3 top = view.position[i] + half_axis;
        for (std::size_t k = 0; k < s; ++k) point(bottom + cosines[k] * u + sines[k] * v, i);
        for (std::size_t k = 0; k < s; ++k) point(top + cosines[k] * u + sines[k] * v, i);
        point(bottom, i);
        point(top, i);
    }
    out.text("        </DataArray>\n      </Points>\n");

    // Triangles wound counter-clockwise seen from outside, so their normals point
    // outward.
    out.text("      <Polys>\n");
    begin_array(out, "Int64", "connectivity", 1);
    const auto triangle = [&](std::size_t a, std::size_t b, std::size_t c) {
        out.integer(static_cast<std::int64_t>(a));
        out.text(" ");
        out.integer(static_cast<std::int64_t>(b));
        out.text(" ");
        out.integer(static_cast<std::int64_t>(c));
        out.text("\n");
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
    out.text("        </DataArray>\n");
    write_integers(out, "Int64", "offsets", n * triangles_per_particle,
                   [](std::size_t k) { return 3 * (k + 1); });
    out.text("      </Polys>\n");

    out.text("      <CellData Scalars=\"absolute_theta_z_deg\">\n");
    begin_array(out, "Int64", "id", 1);
    for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t id = particle_id(view, i);
        for (std::size_t k = 0; k < triangles_per_particle; ++k) {
            separator(out, k, 12);
            out.integer(id);
        }
        out.text("\n");
    }
    out.text("        </DataArray>\n");
    for (const bool absolute : {false, true}) {
        const char* name = absolute ? "absolute_theta_z_deg" : "theta_z_deg";
        begin_array(out, "Float32", name, 1);
        for (std::size_t i = 0; i < n; ++i) {
            // The shortest float text is short for this value; format it once, repeat
            // the bytes.
            char digits[32];
            const Vec3 axis = body_z(particle_orientation(view, i));
            const auto theta = static_cast<float>(absolute ? axis_angle_to_horizontal_degrees(axis)
                                                           : axis_elevation_degrees(axis));
            const auto end =
                std::to_chars(digits, digits + sizeof digits, finite(theta, out, name, i)).ptr;
            const std::string_view text(digits, static_cast<std::size_t>(end - digits));
            for (std::size_t k = 0; k < triangles_per_particle; ++k) {
                separator(out, k, 12);
                out.text(text);
            }
            out.text("\n");
        }
        out.text("        </DataArray>\n");
    }
    out.text("      </CellData>\n");
    end_poly_data(out);
    out.commit();
}

void write_contacts_vtp(const std::filesystem::path& path, const ContactFrameView& view,
                        double time) {
    check_view(view, path);
    const std::size_t m = view.size();
    AtomicTextFile out(path);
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
    write_integers(out, "Int32", "scenario", m,
                   [&](std::size_t k) { return static_cast<int>(view.scenario[k]); });
    write_integers(out, "Int64", "id_i", m, [&](std::size_t k) { return view.id_i[k]; });
    write_integers(out, "Int64", "id_j", m, [&](std::size_t k) { return view.id_j[k]; });
    out.text("      </CellData>\n");

    out.text("      <Points>\n");
    write_vector_float64(out, "Points", 2 * m, [&](std::size_t k) {
        return k % 2 == 0 ? view.start[k / 2] : view.end[k / 2];
    });
    out.text("      </Points>\n");
    write_cells(out, "Lines", m, 2);
    end_poly_data(out);
    out.commit();
}

void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries) {
    std::vector<const PvdEntry*> ordered;
    ordered.reserve(entries.size());
    for (const PvdEntry& entry : entries) ordered.push_back(&entry);
    std::stable_sort(ordered.begin(), ordered.end(),
                     [](const PvdEntry* a, const PvdEntry* b) { return a->time < b->time; });

    AtomicTextFile out(path);
    write_xml_header(out, "Collection");
    out.text("  <Collection>\n");
    for (std::size_t k = 0; k < ordered.size(); ++k) {
        out.text("    <DataSet timestep=\"");
        out.number(finite(ordered[k]->time, out, "timestep", k));
        out.text("\" group=\"\" part=\"0\" file=\"");
        escape_xml_attribute(out, ordered[k]->file);
        out.text("\"/>\n");
    }
    out.text("  </Collection>\n</VTKFile>\n");
    out.commit();
}

void PvdSeries::add(double time, std::string file) {
    entries_.push_back({time, std::move(file)});
    try {
        write_pvd(path_, entries_);
    } catch (...) {
        // Keep the list in step with the file on disk, so a retry does not list the
        // frame twice.
        entries_.pop_back();
        throw;
    }
}

}  // namespace cylpack::io
