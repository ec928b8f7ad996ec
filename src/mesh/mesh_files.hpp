// The bed's shells as file contents: binary STL and Wavefront OBJ.
#pragma once

#include <string>
#include <string_view>

#include "mesh/bed_mesh.hpp"

namespace cylpack::mesh {

// Binary STL: an 80-byte header (header_text, cut to 80 bytes and padded with spaces; a text that
// starts with "solid" gets "binary " in front, since readers take such a file for ASCII STL), the
// triangle count as a little-endian uint32, then per triangle the unit facet normal (computed from
// the vertices in double, zero for a triangle of no area) and its three vertices as little-endian
// float32, counter-clockwise seen from outside, and a zero uint16 attribute: 50 bytes. Vertices are
// rounded to float once each, so triangles that share a vertex share its bits. Throws
// std::length_error past 2^32 - 1 triangles.
std::string binary_stl(const BedMesh& mesh, std::string_view header_text);

// Wavefront OBJ: comment_lines as "# " lines, then per shell an object
// "o particle_<id>_image_<ix>_<iy>", its vertices ("v x y z", m, 12 significant digits) and its
// triangles ("f a b c", 1-based indices into the whole file's vertices, counter-clockwise seen
// from outside). Unlike STL, the file keeps which shell each triangle belongs to.
std::string wavefront_obj(const BedMesh& mesh, std::string_view comment_lines);

}  // namespace cylpack::mesh
