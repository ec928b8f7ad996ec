// Clip of a convex polyhedron by a half-space, triangulation and volume (convex_polyhedron.hpp).
#include "mesh/convex_polyhedron.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace cylpack::mesh {
namespace {

constexpr std::uint32_t unused = 0xffffffffu;

double triangle_area(Vec3 a, Vec3 b, Vec3 c) {
    return 0.5 * norm(cross(b - a, c - a));
}

}  // namespace

ConvexPolyhedron clip(const ConvexPolyhedron& polyhedron, const HalfSpace& half_space,
                      double tolerance) {
    const std::size_t n = polyhedron.vertices.size();
    // Signed distance beyond the plane, and the side: -1 inside, 0 on the plane, +1 beyond.
    std::vector<double> distance(n);
    std::vector<int> side(n);
    bool any_inside = false, any_beyond = false;
    for (std::size_t i = 0; i < n; ++i) {
        distance[i] = dot(half_space.normal, polyhedron.vertices[i]) - half_space.offset;
        side[i] = distance[i] < -tolerance ? -1 : (distance[i] > tolerance ? 1 : 0);
        any_inside = any_inside || side[i] < 0;
        any_beyond = any_beyond || side[i] > 0;
    }
    if (!any_inside) return {};
    // Moved along the normal onto the plane. For a point within rounding of an axis-aligned plane
    // the coordinate comes out exactly the plane's (x - (x - c) is exact when x is near c).
    const auto onto_plane = [&](Vec3 v) {
        return v - (dot(half_space.normal, v) - half_space.offset) * half_space.normal;
    };

    ConvexPolyhedron result;
    std::vector<std::uint32_t> index(n, unused);
    for (std::size_t i = 0; i < n; ++i) {
        if (side[i] > 0) continue;
        index[i] = static_cast<std::uint32_t>(result.vertices.size());
        result.vertices.push_back(side[i] == 0 ? onto_plane(polyhedron.vertices[i])
                                               : polyhedron.vertices[i]);
    }
    if (!any_beyond) {
        result.faces = polyhedron.faces;
        return result;
    }

    // One cut point per crossing edge, shared by the two faces of that edge.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> cut_of_edge;
    const auto cut = [&](std::uint32_t a, std::uint32_t b) {
        const std::pair<std::uint32_t, std::uint32_t> key{std::min(a, b), std::max(a, b)};
        const auto found = cut_of_edge.find(key);
        if (found != cut_of_edge.end()) return found->second;
        // From the lower index, so the point does not depend on which face asks first.
        const std::uint32_t from = key.first, to = key.second;
        const double t = distance[from] / (distance[from] - distance[to]);
        const Vec3 p =
            polyhedron.vertices[from] + t * (polyhedron.vertices[to] - polyhedron.vertices[from]);
        const auto k = static_cast<std::uint32_t>(result.vertices.size());
        result.vertices.push_back(onto_plane(p));
        cut_of_edge.emplace(key, k);
        return k;
    };
    for (const auto& face : polyhedron.faces) {
        std::vector<std::uint32_t> kept;
        for (std::size_t k = 0; k < face.size(); ++k) {
            const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
            if (side[a] <= 0) kept.push_back(index[a]);
            if (side[a] * side[b] < 0) kept.push_back(cut(a, b));
        }
        // A face left with an edge or a point in the plane is gone; the cap covers that edge.
        if (kept.size() >= 3) result.faces.push_back(std::move(kept));
    }

    // The edges that only one kept face uses bound the hole; the cap runs along them backwards.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& face : result.faces)
        for (std::size_t k = 0; k < face.size(); ++k)
            ++directed[{face[k], face[(k + 1) % face.size()]}];
    std::map<std::uint32_t, std::uint32_t> cap_next;
    for (const auto& [edge, count] : directed) {
        if (directed.contains({edge.second, edge.first})) continue;
        if (!cap_next.emplace(edge.second, edge.first).second) {
            throw std::logic_error("clip: the open edges meet twice at vertex " +
                                   std::to_string(edge.second) + " (not a convex polyhedron)");
        }
    }
    while (!cap_next.empty()) {
        std::vector<std::uint32_t> cap;
        std::uint32_t v = cap_next.begin()->first;
        while (true) {
            const auto next = cap_next.find(v);
            if (next == cap_next.end()) break;
            cap.push_back(v);
            v = next->second;
            cap_next.erase(next);
        }
        if (v != cap.front() || cap.size() < 3) {
            throw std::logic_error("clip: the open edges do not close into a loop");
        }
        result.faces.push_back(std::move(cap));
    }

    // Vertices that no face uses any more (on the plane, with every face of theirs gone).
    std::vector<std::uint32_t> renumber(result.vertices.size(), unused);
    std::vector<Vec3> used;
    for (auto& face : result.faces) {
        for (auto& v : face) {
            if (renumber[v] == unused) {
                renumber[v] = static_cast<std::uint32_t>(used.size());
                used.push_back(result.vertices[v]);
            }
            v = renumber[v];
        }
    }
    result.vertices = std::move(used);
    return result;
}

TriangleShell triangulate(const ConvexPolyhedron& polyhedron) {
    TriangleShell shell;
    shell.vertices = polyhedron.vertices;
    const auto& p = shell.vertices;
    for (const auto& f : polyhedron.faces) {
        if (f.size() == 3) {
            shell.triangles.push_back({f[0], f[1], f[2]});
        } else if (f.size() == 4) {
            const double by_02 = std::min(triangle_area(p[f[0]], p[f[1]], p[f[2]]),
                                          triangle_area(p[f[0]], p[f[2]], p[f[3]]));
            const double by_13 = std::min(triangle_area(p[f[1]], p[f[2]], p[f[3]]),
                                          triangle_area(p[f[1]], p[f[3]], p[f[0]]));
            if (by_02 >= by_13) {
                shell.triangles.push_back({f[0], f[1], f[2]});
                shell.triangles.push_back({f[0], f[2], f[3]});
            } else {
                shell.triangles.push_back({f[1], f[2], f[3]});
                shell.triangles.push_back({f[1], f[3], f[0]});
            }
        } else if (f.size() >= 5) {
            // The mean as offsets from the first vertex: a cap's centre then lies on the cap's
            // axis-aligned plane exactly, as its vertices do.
            Vec3 offset;
            for (const auto v : f) offset += p[v] - p[f[0]];
            const Vec3 centre = p[f[0]] + offset / static_cast<double>(f.size());
            const auto c = static_cast<std::uint32_t>(shell.vertices.size());
            shell.vertices.push_back(centre);
            for (std::size_t k = 0; k < f.size(); ++k)
                shell.triangles.push_back({c, f[k], f[(k + 1) % f.size()]});
        }
    }
    return shell;
}

double signed_volume(const TriangleShell& shell) {
    if (shell.triangles.empty()) return 0.0;
    // About a vertex of the shell rather than the world origin: the same value for a closed shell,
    // without the cancellation of terms of size |x|^3 for a small shell far from the origin.
    const Vec3 origin = shell.vertices[shell.triangles.front()[0]];
    double six_volume = 0.0;
    for (const auto& t : shell.triangles) {
        const Vec3 a = shell.vertices[t[0]] - origin, b = shell.vertices[t[1]] - origin,
                   c = shell.vertices[t[2]] - origin;
        six_volume += dot(a, cross(b, c));
    }
    return six_volume / 6.0;
}

}  // namespace cylpack::mesh
