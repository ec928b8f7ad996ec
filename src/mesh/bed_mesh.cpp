// The bed as closed shells: inscribed prisms, their periodic images, clipped to the box
// (bed_mesh.hpp).
#include "mesh/bed_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cylpack::mesh {
namespace {

constexpr int max_segments = 10000;
// Of the largest coordinate of a shell: about 8 float ulps, so that no vertex that the clip makes
// lies closer to another than a binary STL can tell apart, and far below any CFD cell.
constexpr double relative_clip_tolerance = 1e-6;

// Half the extent of a cylinder along a unit world direction e: (L/2)|e.a| + R sqrt(1 - (e.a)^2).
double half_extent(const Cylinder& c, Vec3 axis, Vec3 e) {
    const double cosine = dot(axis, e);
    return 0.5 * c.length * std::fabs(cosine) +
           c.radius * std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
}

// The images s (whole periods) whose interval [centre + s width - half, centre + s width + half]
// reaches into the open interval (low, high).
std::pair<int, int> image_range(double centre, double half, double low, double high) {
    const double width = high - low;
    const int first = static_cast<int>(std::floor((low - centre - half) / width)) + 1;
    const int last = static_cast<int>(std::ceil((high - centre + half) / width)) - 1;
    return {first, last};
}

}  // namespace

double prism_volume_fraction(int segments) {
    const double angle = 2.0 * std::numbers::pi / segments;
    return std::sin(angle) / angle;
}

int default_segments(double volume_tolerance) {
    int segments = 3;
    while (1.0 - prism_volume_fraction(segments) > volume_tolerance && segments < max_segments)
        ++segments;
    return segments;
}

ConvexPolyhedron cylinder_prism(const Cylinder& cylinder, const Pose& pose, int segments) {
    const auto k_count = static_cast<std::uint32_t>(segments);
    ConvexPolyhedron prism;
    prism.vertices.reserve(2 * k_count);
    for (const double z : {-0.5 * cylinder.length, 0.5 * cylinder.length}) {
        for (std::uint32_t k = 0; k < k_count; ++k) {
            const double angle = 2.0 * std::numbers::pi * k / segments;
            prism.vertices.push_back(body_to_world(
                pose, {cylinder.radius * std::cos(angle), cylinder.radius * std::sin(angle), z}));
        }
    }
    // Bottom ring 0..K-1 (body z = -L/2), top ring K..2K-1; counter-clockwise seen from outside.
    std::vector<std::uint32_t> bottom, top;
    for (std::uint32_t k = 0; k < k_count; ++k) {
        bottom.push_back(k_count - 1 - k);
        top.push_back(k_count + k);
    }
    prism.faces.push_back(std::move(bottom));
    prism.faces.push_back(std::move(top));
    for (std::uint32_t k = 0; k < k_count; ++k) {
        const std::uint32_t next = (k + 1) % k_count;
        prism.faces.push_back({k, next, k_count + next, k_count + k});
    }
    return prism;
}

std::size_t BedMesh::triangle_count() const {
    std::size_t count = 0;
    for (const auto& s : shells) count += s.shell.triangles.size();
    return count;
}

double BedMesh::volume() const {
    double total = 0.0;
    for (const auto& s : shells) total += signed_volume(s.shell);
    return total;
}

int check_settings(const BedMeshSettings& settings) {
    if (!(settings.shrink > 0.0 && settings.shrink <= 1.0)) {
        throw std::invalid_argument("shrink must be in (0, 1], got " +
                                    std::to_string(settings.shrink));
    }
    const int segments = settings.segments == 0 ? default_segments() : settings.segments;
    if (segments < 3 || segments > max_segments) {
        throw std::invalid_argument("resolution must be 3 to " + std::to_string(max_segments) +
                                    " segments, got " + std::to_string(segments));
    }
    return segments;
}

BedMesh bed_mesh(std::span<const Pose> poses, std::span<const Cylinder> shapes,
                 const PeriodicBox& box, const BedMeshSettings& settings) {
    const int segments = check_settings(settings);
    if (poses.size() != shapes.size()) {
        throw std::invalid_argument("bed_mesh: " + std::to_string(poses.size()) + " poses but " +
                                    std::to_string(shapes.size()) + " shapes");
    }
    const Vec3 width = box.size();
    BedMesh mesh;
    mesh.segments = segments;
    mesh.shrink = settings.shrink;
    for (std::size_t p = 0; p < poses.size(); ++p) {
        const Cylinder shape{settings.shrink * shapes[p].radius,
                             settings.shrink * shapes[p].length};
        const Vec3 centre = box.wrap(poses[p].position);
        const Vec3 axis_world = axis(poses[p]);
        const double half_x = half_extent(shape, axis_world, {1.0, 0.0, 0.0});
        const double half_y = half_extent(shape, axis_world, {0.0, 1.0, 0.0});
        const double half_z = half_extent(shape, axis_world, {0.0, 0.0, 1.0});
        const auto [first_x, last_x] =
            box.periodic_x ? image_range(centre.x, half_x, box.low.x, box.high.x) : std::pair{0, 0};
        const auto [first_y, last_y] =
            box.periodic_y ? image_range(centre.y, half_y, box.low.y, box.high.y) : std::pair{0, 0};
        for (int sx = first_x; sx <= last_x; ++sx) {
            for (int sy = first_y; sy <= last_y; ++sy) {
                const Vec3 image{centre.x + sx * width.x, centre.y + sy * width.y, centre.z};
                ConvexPolyhedron piece =
                    cylinder_prism(shape, {image, poses[p].orientation}, segments);
                const double scale =
                    std::max({std::fabs(image.x) + half_x, std::fabs(image.y) + half_y,
                              std::fabs(image.z) + half_z});
                const double tolerance = relative_clip_tolerance * scale;
                // Only the planes some vertex lies beyond; one within tolerance is only moved
                // onto the plane, which leaves the particle whole.
                bool clipped = false;
                const auto clip_at = [&](Vec3 normal, double offset) {
                    if (piece.empty()) return;
                    double beyond = -std::numeric_limits<double>::infinity();
                    for (const Vec3& v : piece.vertices)
                        beyond = std::max(beyond, dot(normal, v) - offset);
                    if (beyond <= 0.0) return;
                    clipped = clipped || beyond > tolerance;
                    piece = clip(piece, {normal, offset}, tolerance);
                };
                if (box.periodic_x) {
                    clip_at({-1.0, 0.0, 0.0}, -box.low.x);
                    clip_at({1.0, 0.0, 0.0}, box.high.x);
                }
                if (box.periodic_y) {
                    clip_at({0.0, -1.0, 0.0}, -box.low.y);
                    clip_at({0.0, 1.0, 0.0}, box.high.y);
                }
                clip_at({0.0, 0.0, -1.0}, -box.low.z);
                if (piece.empty()) continue;
                mesh.shells.push_back(
                    {static_cast<std::int64_t>(p), sx, sy, clipped, triangulate(piece)});
            }
        }
    }
    return mesh;
}

}  // namespace cylpack::mesh
