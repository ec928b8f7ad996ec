// Binary STL and Wavefront OBJ of the bed's shells (mesh_files.hpp).
#include "mesh/mesh_files.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace cylpack::mesh {
namespace {

constexpr std::size_t stl_header_size = 80;
constexpr std::size_t stl_record_size = 50;

// Little-endian bytes whatever the machine's order.
void append_uint32(std::string& out, std::uint32_t value) {
    for (int byte = 0; byte < 4; ++byte) out += static_cast<char>((value >> (8 * byte)) & 0xffu);
}
void append_float(std::string& out, double value) {
    append_uint32(out, std::bit_cast<std::uint32_t>(static_cast<float>(value)));
}
void append_vec3(std::string& out, Vec3 v) {
    append_float(out, v.x);
    append_float(out, v.y);
    append_float(out, v.z);
}

}  // namespace

std::string binary_stl(const BedMesh& mesh, std::string_view header_text) {
    const std::size_t count = mesh.triangle_count();
    if (count > std::numeric_limits<std::uint32_t>::max()) {
        throw std::length_error("binary STL holds at most 2^32 - 1 triangles, the bed has " +
                                std::to_string(count));
    }
    std::string header(header_text);
    if (header.starts_with("solid")) header = "binary " + header;
    header.resize(stl_header_size, ' ');
    std::string out = header;
    out.reserve(stl_header_size + 4 + stl_record_size * count);
    append_uint32(out, static_cast<std::uint32_t>(count));
    for (const auto& piece : mesh.shells) {
        // Each vertex rounded to float once, then shared by every triangle that uses it.
        std::vector<Vec3> rounded;
        rounded.reserve(piece.shell.vertices.size());
        for (const Vec3& v : piece.shell.vertices) {
            rounded.push_back(
                {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)});
        }
        for (const auto& t : piece.shell.triangles) {
            const Vec3 a = piece.shell.vertices[t[0]], b = piece.shell.vertices[t[1]],
                       c = piece.shell.vertices[t[2]];
            append_vec3(out, normalized(cross(b - a, c - a)));
            for (const auto v : t) append_vec3(out, rounded[v]);
            out += '\0';
            out += '\0';
        }
    }
    return out;
}

std::string wavefront_obj(const BedMesh& mesh, std::string_view comment_lines) {
    std::string out;
    std::size_t start = 0;
    while (start < comment_lines.size()) {
        const std::size_t end = std::min(comment_lines.find('\n', start), comment_lines.size());
        out.append("# ").append(comment_lines.substr(start, end - start)).append("\n");
        start = end + 1;
    }
    std::size_t first_vertex = 1;  // OBJ counts from 1
    char line[128];
    for (const auto& piece : mesh.shells) {
        std::snprintf(line, sizeof line, "o particle_%lld_image_%d_%d\n",
                      static_cast<long long>(piece.particle_id), piece.image_x, piece.image_y);
        out += line;
        for (const Vec3& v : piece.shell.vertices) {
            std::snprintf(line, sizeof line, "v %.12g %.12g %.12g\n", v.x, v.y, v.z);
            out += line;
        }
        for (const auto& t : piece.shell.triangles) {
            std::snprintf(line, sizeof line, "f %zu %zu %zu\n", first_vertex + t[0],
                          first_vertex + t[1], first_vertex + t[2]);
            out += line;
        }
        first_vertex += piece.shell.vertices.size();
    }
    return out;
}

}  // namespace cylpack::mesh
