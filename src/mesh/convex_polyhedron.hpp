// A convex polyhedron as vertices and polygon faces, its clip by a plane, and its triangulation.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/vec.hpp"

namespace cylpack::mesh {

// Faces are convex polygons of vertex indices, counter-clockwise seen from outside (right-hand
// rule: the normal of each face points out). Every edge is shared by exactly two faces, in opposite
// directions. An empty polyhedron has no faces.
struct ConvexPolyhedron {
    std::vector<Vec3> vertices;
    std::vector<std::vector<std::uint32_t>> faces;

    bool empty() const { return faces.empty(); }
};

// The half-space dot(normal, x) <= offset that a clip keeps (normal a unit vector).
struct HalfSpace {
    Vec3 normal;
    double offset = 0.0;
};

// The part of the polyhedron inside the half-space, closed by a cap polygon in the plane.
// Vertices within tolerance (m) of the plane count as on it and are moved onto it (a vertex of an
// axis-aligned plane then has that coordinate exactly), so that no sliver thinner than tolerance is
// made; an edge whose ends lie strictly on either side is cut at the plane, once for both faces
// that share it. The cap is the loop of edges left open by the clipped faces, reversed, so the
// result is closed whatever the plane passes through (vertices, edges, a whole face). Returns the
// polyhedron unchanged (but for the moved vertices) when no vertex lies beyond the plane, and an
// empty one when none lies strictly inside. Throws std::logic_error where the open edges do not
// form simple loops, which a convex input never gives.
ConvexPolyhedron clip(const ConvexPolyhedron& polyhedron, const HalfSpace& half_space,
                      double tolerance);

// A closed triangle shell: vertex positions and triangles of indices, counter-clockwise seen from
// outside.
struct TriangleShell {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Each face as triangles: a triangle as it is, a quadrilateral by the diagonal that gives the
// larger of the two smaller triangle areas, a polygon of five or more vertices as a fan around a
// new vertex at the mean of its vertices (the centre of an end face), which keeps the triangles of
// a many-sided face from becoming slivers. The shell keeps the polyhedron's orientation and edges.
TriangleShell triangulate(const ConvexPolyhedron& polyhedron);

// Enclosed volume by the divergence theorem, sum over triangles of a . (b x c) / 6 (m^3): positive
// for an outward-oriented closed shell, whatever the origin.
double signed_volume(const TriangleShell& shell);

}  // namespace cylpack::mesh
