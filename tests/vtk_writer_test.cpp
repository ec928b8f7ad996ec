// VTK writer: files in both encodings parse and decode back (zlib alone) to the values written,
// with consistent counts; cylinder surfaces are exact; pvd is ordered.
#include "io/vtk_writer.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/cylinder.hpp"
#include "support/vtk_xml_reader.hpp"

namespace cylpack::io {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

using reference::array_components;
using reference::VtkXmlDocument;
using reference::XmlElement;

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

const std::array encodings{VtkEncoding::binary, VtkEncoding::ascii};

// Every value of a DataArray of `document`, ascii or appended (decoded with zlib alone).
std::vector<double> values(const VtkXmlDocument& document, const XmlElement& array) {
    return reference::array_values(document, array);
}

// The binary layout beyond what decoding a single array checks: the root states the 64-bit
// header and zlib, every point and cell array is appended, and the arrays' encoded data tile the
// appended block in the order of their elements, from offset 0 with nothing but the closing
// whitespace after the last one. Each array's header agrees with its length: blocks of the
// stated size, the last one's size the remainder (0 when full).
void check_appended_layout(const VtkXmlDocument& document) {
    const XmlElement& root = document.root;
    EXPECT_EQ(root.attribute("version"), "1.0");
    EXPECT_EQ(root.attribute("header_type"), "UInt64");
    EXPECT_EQ(root.attribute("compressor"), "vtkZLibDataCompressor");
    ASSERT_TRUE(document.has_appended_data);
    EXPECT_EQ(root.child("AppendedData").attribute("encoding"), "raw");
    std::vector<const XmlElement*> arrays;
    const XmlElement& piece = root.child("PolyData").child("Piece");
    for (const XmlElement& section : piece.children) {
        for (const XmlElement& array : section.children) arrays.push_back(&array);
    }
    std::uint64_t next = 0;
    for (const XmlElement* array : arrays) {
        const std::string& name = array->attribute("Name");
        ASSERT_EQ(array->attribute("format"), "appended") << name;
        const reference::AppendedArray decoded = reference::decode_appended(document, *array);
        EXPECT_EQ(decoded.offset, next) << name;
        next = decoded.offset + decoded.encoded_size;
        const std::uint64_t length = decoded.bytes.size();
        EXPECT_EQ(decoded.block_size, 32768u) << name;
        EXPECT_EQ(decoded.block_count, (length + decoded.block_size - 1) / decoded.block_size)
            << name;
        EXPECT_EQ(decoded.last_block_size, length % decoded.block_size) << name;
    }
    ASSERT_LE(next, document.appended.size());
    for (std::size_t k = next; k < document.appended.size(); ++k) {
        EXPECT_TRUE(std::isspace(static_cast<unsigned char>(document.appended[k])))
            << "byte " << k << " of the appended block after the last array";
    }
}

// Checks one PolyData file against VTK's rules: every point array has NumberOfPoints tuples and
// every cell array one tuple per cell (verts, lines, strips, polys in total); offsets increase and
// end at the connectivity's length; connectivity indexes existing points; each array's value
// count is components x tuples; and the encoding's layout (ascii arrays, or the appended block as
// check_appended_layout states it). Returns the document for further checks.
VtkXmlDocument check_poly_data(const fs::path& path, VtkEncoding encoding) {
    VtkXmlDocument document = reference::read_vtk_xml(path);
    const XmlElement& root = document.root;
    EXPECT_EQ(root.name, "VTKFile");
    EXPECT_EQ(root.attribute("type"), "PolyData");
    const XmlElement& piece = root.child("PolyData").child("Piece");
    if (encoding == VtkEncoding::binary) {
        check_appended_layout(document);
    } else {
        EXPECT_EQ(root.attribute("version"), "0.1");
        EXPECT_FALSE(document.has_appended_data);
        EXPECT_EQ(root.attributes.count("compressor"), 0u);
        for (const XmlElement& section : piece.children) {
            for (const XmlElement& array : section.children) {
                EXPECT_EQ(array.attribute("format"), "ascii") << array.attribute("Name");
            }
        }
    }
    const long long points = piece.integer_attribute("NumberOfPoints");
    long long cells = 0;
    for (const char* kind : {"Verts", "Lines", "Strips", "Polys"}) {
        const long long count = piece.integer_attribute(std::string("NumberOf") + kind);
        cells += count;
        const auto elements = piece.children_named(kind);
        if (count == 0 && elements.empty()) continue;
        EXPECT_EQ(elements.size(), 1u) << kind;
        if (elements.size() != 1) continue;
        const std::vector<double> offsets = values(document, elements[0]->array("offsets"));
        const std::vector<double> connectivity =
            values(document, elements[0]->array("connectivity"));
        EXPECT_EQ(static_cast<long long>(offsets.size()), count) << kind;
        EXPECT_TRUE(std::is_sorted(offsets.begin(), offsets.end())) << kind;
        EXPECT_EQ(offsets.empty() ? 0.0 : offsets.back(), static_cast<double>(connectivity.size()))
            << kind;
        for (const double index : connectivity) {
            EXPECT_GE(index, 0.0);
            EXPECT_LT(index, static_cast<double>(points));
        }
    }
    const XmlElement& point_array = piece.child("Points").child("DataArray");
    EXPECT_EQ(array_components(point_array), 3);
    EXPECT_EQ(static_cast<long long>(values(document, point_array).size()), 3 * points);
    for (const auto& [section, tuples] : {std::pair{"PointData", points}, {"CellData", cells}}) {
        for (const XmlElement* data : piece.children_named(section)) {
            for (const XmlElement& array : data->children) {
                EXPECT_EQ(array.name, "DataArray");
                EXPECT_EQ(static_cast<long long>(values(document, array).size()),
                          array_components(array) * tuples)
                    << section << " " << array.attribute("Name");
            }
            // The active scalars and vectors named on the section must exist.
            for (const char* active : {"Scalars", "Vectors"}) {
                const auto named = data->attributes.find(active);
                if (named != data->attributes.end()) {
                    EXPECT_NO_THROW(data->array(named->second));
                }
            }
        }
    }
    return document;
}

class VtkWriterTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "_" + info->name();
        std::replace(name.begin(), name.end(), '/', '_');
        dir_ =
            fs::temp_directory_path() / ("cylpack_vtk_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        fs::remove_all(dir_, ignored);
    }
    fs::path dir_;
};

// The tests that hold for either encoding run once for each.
class VtkEncodingTest : public VtkWriterTest, public ::testing::WithParamInterface<VtkEncoding> {
  protected:
    VtkEncoding encoding() const { return GetParam(); }
};

INSTANTIATE_TEST_SUITE_P(Encodings, VtkEncodingTest, ::testing::ValuesIn(encodings),
                         [](const ::testing::TestParamInfo<VtkEncoding>& encoding_info) {
                             return std::string(vtk_encoding_name(encoding_info.param));
                         });

// A few particles in general poses, stored as the engine would: one array per field.
struct ParticleArrays {
    std::vector<std::int64_t> id{7, 11, 42};
    std::vector<Vec3> position{{0.1, 0.2, 0.3}, {-0.05, 1.0 / 3.0, 0.0125}, {1e-9, -2.5, 7.0}};
    std::vector<Vec3> velocity{{0.5, -0.25, 1.0}, {0.0, 0.0, -9.81}, {1e-17, 2.0, 3.0}};
    std::vector<Vec3> angular_velocity{{1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}, {-4.0, 0.1, 0.7}};
    std::vector<Quat> orientation{quat_from_z_to(normalized(Vec3{1.0, 0.0, 0.0})),
                                  quat_from_z_to(normalized(Vec3{0.3, -0.4, 0.866})),
                                  quat_from_z_to(normalized(Vec3{0.0, 0.0, -1.0}))};
    std::vector<double> radius{0.005, 0.004, 0.0025};
    std::vector<double> length{0.01, 0.002, 0.03};

    ParticleFrameView view() const {
        return {id, position, velocity, angular_velocity, orientation, radius, length};
    }
};

TEST(AxisElevation, HorizontalIsZeroVerticalIsPlusMinusNinety) {
    EXPECT_NEAR(axis_elevation_degrees({1.0, 0.0, 0.0}), 0.0, 1e-12);
    EXPECT_NEAR(axis_elevation_degrees({0.0, -1.0, 0.0}), 0.0, 1e-12);
    EXPECT_NEAR(axis_elevation_degrees({0.0, 0.0, 1.0}), 90.0, 1e-12);
    EXPECT_NEAR(axis_elevation_degrees({0.0, 0.0, -1.0}), -90.0, 1e-12);
    EXPECT_NEAR(axis_elevation_degrees(normalized(Vec3{1.0, 1.0, std::sqrt(2.0)})), 45.0, 1e-12);
    EXPECT_NEAR(axis_elevation_degrees(normalized(Vec3{0.0, 1.0, -std::sqrt(3.0)})), -60.0, 1e-12);
    // Rounding that pushes |a_z| past 1 must not produce NaN.
    EXPECT_EQ(axis_elevation_degrees({0.0, 0.0, 1.0 + 1e-16}), 90.0);
}

TEST(AxisElevation, AngleToHorizontalIsTheSameForEitherEndOfTheAxis) {
    EXPECT_NEAR(axis_angle_to_horizontal_degrees({0.0, 0.0, -1.0}), 90.0, 1e-12);
    EXPECT_NEAR(axis_angle_to_horizontal_degrees({0.0, 0.0, 1.0}), 90.0, 1e-12);
    EXPECT_NEAR(axis_angle_to_horizontal_degrees({0.0, 1.0, 0.0}), 0.0, 1e-12);
    const Vec3 tilted = normalized(Vec3{0.0, 1.0, -std::sqrt(3.0)});
    EXPECT_NEAR(axis_angle_to_horizontal_degrees(tilted), 60.0, 1e-12);
    EXPECT_EQ(axis_angle_to_horizontal_degrees(tilted), axis_angle_to_horizontal_degrees(-tilted));
}

TEST(VtkEncodingNames, ParseBackAndRejectOthers) {
    for (const VtkEncoding encoding : encodings) {
        EXPECT_EQ(parse_vtk_encoding(vtk_encoding_name(encoding)), encoding);
    }
    EXPECT_EQ(vtk_encoding_name(VtkEncoding::binary), "binary");
    EXPECT_EQ(vtk_encoding_name(VtkEncoding::ascii), "ascii");
    EXPECT_EQ(parse_vtk_encoding("Binary"), std::nullopt);
    EXPECT_EQ(parse_vtk_encoding(""), std::nullopt);
}

// ---- Particles

// A small hand-made packing whose every written value the test knows exactly: unit quaternions
// whose norm is 1.0 in floating point (so that normalising leaves them as they are) for a
// standing, a lying, a tilted and an upside-down cylinder, and speeds 5, 2, 3 and 0.
struct HandMadePacking {
    std::vector<std::int64_t> id{3, 1, 4, 159};
    std::vector<Vec3> position{
        {0.01, 0.02, 0.005}, {-0.25, 1.0 / 3.0, 0.0125}, {1e-9, 2.5, 7.0}, {0.1, 0.2, 0.3}};
    std::vector<Vec3> velocity{{3.0, 4.0, 0.0}, {0.0, 0.0, -2.0}, {1.0, 2.0, 2.0}, {0.0, 0.0, 0.0}};
    std::vector<Vec3> angular_velocity{
        {1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}, {-4.0, 0.1, 0.7}, {0.5, -0.5, 1e-300}};
    std::vector<Quat> orientation{{1.0, 0.0, 0.0, 0.0},   // axis +z
                                  {0.5, 0.5, 0.5, 0.5},   // axis +x (a third of a turn)
                                  {0.6, 0.8, 0.0, 0.0},   // axis (0, -0.96, -0.28)
                                  {0.0, 1.0, 0.0, 0.0}};  // axis -z
    std::vector<double> radius{0.005, 0.004, 0.0025, 0.001};
    std::vector<double> length{0.01, 0.002, 0.03, 0.0111};
    std::vector<double> speed{5.0, 2.0, 3.0, 0.0};

    ParticleFrameView view() const {
        return {id, position, velocity, angular_velocity, orientation, radius, length};
    }
    // The rotated body z axis, the third column of the rotation matrix of q.
    static Vec3 axis_of(Quat q) {
        return {2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
                q.w * q.w - q.x * q.x - q.y * q.y + q.z * q.z};
    }
};

std::vector<double> flatten(const std::vector<Vec3>& vectors) {
    std::vector<double> out;
    for (const Vec3& v : vectors) out.insert(out.end(), {v.x, v.y, v.z});
    return out;
}

// Every point array of a particle frame decodes to what the test wrote: ids, positions,
// velocities, orientations, sizes and radii bit for bit; the derived axis, speed and angles to
// the values the test derives from its own input.
TEST_P(VtkEncodingTest, ParticleArraysDecodeToTheValuesWritten) {
    const HandMadePacking p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.125, encoding());
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

    const VtkXmlDocument document = check_poly_data(file, encoding());
    const XmlElement& poly = document.root.child("PolyData");
    EXPECT_EQ(values(document, poly.child("FieldData").array("TimeValue")),
              std::vector<double>{0.125});
    const XmlElement& piece = poly.child("Piece");
    EXPECT_EQ(piece.integer_attribute("NumberOfPoints"), 4);
    EXPECT_EQ(piece.integer_attribute("NumberOfVerts"), 4);
    const XmlElement& data = piece.child("PointData");
    EXPECT_EQ(data.attribute("Scalars"), "absolute_theta_z_deg");
    EXPECT_EQ(data.attribute("Vectors"), "velocity");
    EXPECT_EQ(data.array("id").attribute("type"), "Int64");
    for (const char* name : {"velocity", "angular_velocity", "axis", "orientation", "size",
                             "radius", "length", "speed", "theta_z_deg", "absolute_theta_z_deg"}) {
        EXPECT_EQ(data.array(name).attribute("type"), "Float64") << name;
    }
    EXPECT_EQ(array_components(data.array("orientation")), 4);
    EXPECT_EQ(array_components(data.array("size")), 3);

    const auto decoded = [&](const char* name) { return values(document, data.array(name)); };
    EXPECT_EQ(values(document, piece.child("Points").child("DataArray")), flatten(p.position));
    EXPECT_EQ(decoded("id"), (std::vector<double>{3, 1, 4, 159}));
    EXPECT_EQ(decoded("velocity"), flatten(p.velocity));
    EXPECT_EQ(decoded("angular_velocity"), flatten(p.angular_velocity));
    std::vector<double> orientation, size;
    for (std::size_t k = 0; k < 4; ++k) {
        const Quat q = p.orientation[k];
        orientation.insert(orientation.end(), {q.w, q.x, q.y, q.z});
        size.insert(size.end(), {2.0 * p.radius[k], 2.0 * p.radius[k], p.length[k]});
    }
    EXPECT_EQ(decoded("orientation"), orientation);
    EXPECT_EQ(decoded("size"), size);
    EXPECT_EQ(decoded("radius"), p.radius);
    EXPECT_EQ(decoded("length"), p.length);
    EXPECT_EQ(decoded("speed"), p.speed);

    const std::vector<double> axis = decoded("axis");
    const std::vector<double> theta = decoded("theta_z_deg");
    const std::vector<double> absolute_theta = decoded("absolute_theta_z_deg");
    ASSERT_EQ(axis.size(), 12u);
    ASSERT_EQ(theta.size(), 4u);
    ASSERT_EQ(absolute_theta.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        const Vec3 a = HandMadePacking::axis_of(p.orientation[k]);
        EXPECT_NEAR(axis[3 * k + 0], a.x, 1e-15) << k;
        EXPECT_NEAR(axis[3 * k + 1], a.y, 1e-15) << k;
        EXPECT_NEAR(axis[3 * k + 2], a.z, 1e-15) << k;
        const double elevation = std::asin(a.z) * 180.0 / pi;
        EXPECT_NEAR(theta[k], elevation, 1e-12) << k;
        EXPECT_NEAR(absolute_theta[k], std::fabs(elevation), 1e-12) << k;
    }
    EXPECT_NEAR(theta[0], 90.0, 1e-12);
    EXPECT_NEAR(theta[1], 0.0, 1e-12);
    EXPECT_NEAR(theta[2], std::asin(-0.28) * 180.0 / pi, 1e-12);  // -16.26 degrees
    EXPECT_NEAR(absolute_theta[2], std::asin(0.28) * 180.0 / pi, 1e-12);
    EXPECT_NEAR(theta[3], -90.0, 1e-12);
    EXPECT_NEAR(absolute_theta[3], 90.0, 1e-12);
}

// Normalised quaternions of general poses: Float64 reads back to the same bits in both encodings.
TEST_P(VtkEncodingTest, ParticlesRoundTripWithConsistentCounts) {
    const ParticleArrays p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.125, encoding());
    const VtkXmlDocument document = check_poly_data(file, encoding());
    const XmlElement& piece = document.root.child("PolyData").child("Piece");
    const XmlElement& data = piece.child("PointData");
    const auto decoded = [&](const char* name) { return values(document, data.array(name)); };
    const std::vector<double> points = values(document, piece.child("Points").child("DataArray"));
    const std::vector<double> velocity = decoded("velocity");
    const std::vector<double> orientation = decoded("orientation");
    const std::vector<double> theta = decoded("theta_z_deg");
    const std::vector<double> axis = decoded("axis");
    ASSERT_EQ(points.size(), 9u);
    ASSERT_EQ(velocity.size(), 9u);
    ASSERT_EQ(orientation.size(), 12u);
    ASSERT_EQ(theta.size(), 3u);
    ASSERT_EQ(axis.size(), 9u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(points[3 * k + 0], p.position[k].x);
        EXPECT_EQ(points[3 * k + 1], p.position[k].y);
        EXPECT_EQ(points[3 * k + 2], p.position[k].z);
        EXPECT_EQ(velocity[3 * k + 1], p.velocity[k].y);
        const Quat q = p.orientation[k];
        const Vec3 a = HandMadePacking::axis_of(q);
        EXPECT_NEAR(orientation[4 * k + 0], q.w, 1e-15);
        EXPECT_NEAR(orientation[4 * k + 3], q.z, 1e-15);
        EXPECT_NEAR(axis[3 * k + 2], a.z, 1e-15);
        EXPECT_NEAR(norm(Vec3{axis[3 * k], axis[3 * k + 1], axis[3 * k + 2]}), 1.0, 1e-15);
    }
    EXPECT_NEAR(theta[0], 0.0, 1e-12);
    EXPECT_NEAR(theta[1], std::asin(0.866 / norm(Vec3{0.3, -0.4, 0.866})) * 180.0 / pi, 1e-9);
    EXPECT_NEAR(theta[2], -90.0, 1e-12);
}

TEST_P(VtkEncodingTest, ParticlesWithoutIdsOrVelocitiesUseIndexAndZero) {
    const ParticleArrays p;
    ParticleFrameView view = p.view();
    view.id = {};
    view.velocity = {};
    view.angular_velocity = {};
    const fs::path file = dir_ / "bare.vtp";
    write_particles_vtp(file, view, 0.0, encoding());
    const VtkXmlDocument document = check_poly_data(file, encoding());
    const XmlElement& data = document.root.child("PolyData").child("Piece").child("PointData");
    EXPECT_EQ(values(document, data.array("id")), (std::vector<double>{0, 1, 2}));
    EXPECT_EQ(values(document, data.array("speed")), (std::vector<double>{0, 0, 0}));
    EXPECT_EQ(values(document, data.array("velocity")), std::vector<double>(9, 0.0));
}

TEST_P(VtkEncodingTest, EmptyFrameIsStillAValidFile) {
    const ParticleFrameView empty{};
    write_particles_vtp(dir_ / "p.vtp", empty, 1.0, encoding());
    write_particle_surfaces_vtp(dir_ / "s.vtp", empty, default_surface_segments, std::nullopt,
                                encoding());
    write_contacts_vtp(dir_ / "c.vtp", ContactFrameView{}, 1.0, encoding());
    for (const char* name : {"p.vtp", "s.vtp", "c.vtp"}) {
        const VtkXmlDocument document = check_poly_data(dir_ / name, encoding());
        EXPECT_EQ(
            document.root.child("PolyData").child("Piece").integer_attribute("NumberOfPoints"), 0);
    }
}

// Arrays longer than one 32 KiB block: 4096 particles make the ids and connectivity exactly one
// full block (last block size 0) and the positions three; one more particle adds a partial block.
// Every value decodes back in order across the block boundaries.
TEST_F(VtkWriterTest, ArraysSpanningSeveralBlocksDecodeInOrder) {
    for (const std::size_t n : {std::size_t{4096}, std::size_t{4097}}) {
        std::vector<std::int64_t> id(n);
        std::vector<Vec3> position(n);
        std::vector<Quat> orientation(n);
        std::vector<double> radius(n), length(n);
        for (std::size_t k = 0; k < n; ++k) {
            id[k] = static_cast<std::int64_t>(1000 + 3 * k);
            position[k] = {0.001 * static_cast<double>(k), -1.0 / static_cast<double>(k + 1),
                           std::sqrt(static_cast<double>(k))};
            radius[k] = 0.001 + 1e-7 * static_cast<double>(k);
            length[k] = 0.002 + 3e-7 * static_cast<double>(k);
        }
        ParticleFrameView view;
        view.id = id;
        view.position = position;
        view.orientation = orientation;
        view.radius = radius;
        view.length = length;
        const fs::path file = dir_ / ("many_" + std::to_string(n) + ".vtp");
        write_particles_vtp(file, view, 0.0, VtkEncoding::binary);
        const VtkXmlDocument document = check_poly_data(file, VtkEncoding::binary);
        const XmlElement& piece = document.root.child("PolyData").child("Piece");
        const reference::AppendedArray ids =
            reference::decode_appended(document, piece.child("PointData").array("id"));
        EXPECT_EQ(ids.block_count, n == 4096 ? 1u : 2u);
        EXPECT_EQ(ids.last_block_size, n == 4096 ? 0u : 8u);
        const reference::AppendedArray points =
            reference::decode_appended(document, piece.child("Points").child("DataArray"));
        EXPECT_EQ(points.block_count, n == 4096 ? 3u : 4u);
        EXPECT_EQ(values(document, piece.child("Points").child("DataArray")), flatten(position));
        std::vector<double> expected_id(id.begin(), id.end());
        EXPECT_EQ(values(document, piece.child("PointData").array("id")), expected_id);
        EXPECT_EQ(values(document, piece.child("PointData").array("length")), length);
        // Small beside its ASCII text: the point of the binary encoding.
        const fs::path text = dir_ / ("many_" + std::to_string(n) + "_ascii.vtp");
        write_particles_vtp(text, view, 0.0, VtkEncoding::ascii);
        EXPECT_LT(2 * fs::file_size(file), fs::file_size(text)) << n;
    }
}

TEST_F(VtkWriterTest, MismatchedViewSizesAreRefused) {
    const ParticleArrays p;
    ParticleFrameView view = p.view();
    view.radius = std::span<const double>(p.radius).first(2);
    EXPECT_THROW(write_particles_vtp(dir_ / "bad.vtp", view, 0.0), std::invalid_argument);
    EXPECT_THROW(write_particle_surfaces_vtp(dir_ / "bad.vtp", view), std::invalid_argument);
    EXPECT_THROW(write_particle_surfaces_vtp(dir_ / "bad.vtp", p.view(), 2), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir_ / "bad.vtp"));
}

TEST_F(VtkWriterTest, UnwritablePathThrowsNamingThePath) {
    const ParticleArrays p;
    const fs::path missing = dir_ / "no_such_folder" / "particles.vtp";
    try {
        write_particles_vtp(missing, p.view(), 0.0);
        FAIL() << "no exception";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos)
            << error.what();
    }
    // A regular file where a folder should be (fails as root too, unlike a read-only folder).
    std::ofstream(dir_ / "plain_file") << "x";
    EXPECT_THROW(write_pvd(dir_ / "plain_file" / "series.pvd", {}), std::runtime_error);
}

TEST_P(VtkEncodingTest, NonFiniteValueIsRefusedAndLeavesThePreviousFrame) {
    ParticleArrays p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.0, encoding());
    const std::string before = read_text(file);
    p.velocity[1].x = std::nan("");
    try {
        write_particles_vtp(file, p.view(), 1.0, encoding());
        ADD_FAILURE() << "no exception";
    } catch (const std::domain_error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find("array velocity at tuple 1 of " + file.string()), std::string::npos)
            << what;
    }
    EXPECT_EQ(read_text(file), before);
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

// ---- Surfaces

struct Surface {
    std::vector<Vec3> points;
    std::vector<std::array<std::size_t, 3>> triangles;
    std::vector<double> cell_id, cell_theta, cell_absolute_theta;
};

Surface read_surface(const fs::path& path, VtkEncoding encoding) {
    const VtkXmlDocument document = check_poly_data(path, encoding);
    const XmlElement& piece = document.root.child("PolyData").child("Piece");
    Surface s;
    const XmlElement& point_array = piece.child("Points").child("DataArray");
    EXPECT_EQ(point_array.attribute("type"), "Float32");
    const std::vector<double> p = values(document, point_array);
    for (std::size_t k = 0; k + 2 < p.size(); k += 3)
        s.points.push_back({p[k], p[k + 1], p[k + 2]});
    const std::vector<double> offsets = values(document, piece.child("Polys").array("offsets"));
    const std::vector<double> connectivity =
        values(document, piece.child("Polys").array("connectivity"));
    for (std::size_t k = 0; k < offsets.size(); ++k) {
        EXPECT_EQ(offsets[k], static_cast<double>(3 * (k + 1)));  // triangles only
    }
    for (std::size_t k = 0; k + 2 < connectivity.size(); k += 3) {
        const std::array<std::size_t, 3> triangle{static_cast<std::size_t>(connectivity[k]),
                                                  static_cast<std::size_t>(connectivity[k + 1]),
                                                  static_cast<std::size_t>(connectivity[k + 2])};
        // A broken file must fail the test, not index past the points.
        if (std::any_of(triangle.begin(), triangle.end(),
                        [&](std::size_t corner) { return corner >= s.points.size(); })) {
            ADD_FAILURE() << "triangle " << k / 3 << " indexes a missing point";
            continue;
        }
        s.triangles.push_back(triangle);
    }
    const XmlElement& cells = piece.child("CellData");
    EXPECT_EQ(cells.attribute("Scalars"), "absolute_theta_z_deg");
    s.cell_id = values(document, cells.array("id"));
    s.cell_theta = values(document, cells.array("theta_z_deg"));
    s.cell_absolute_theta = values(document, cells.array("absolute_theta_z_deg"));
    EXPECT_EQ(cells.array("absolute_theta_z_deg").attribute("type"), "Float32");
    return s;
}

// Divergence theorem: V = sum over triangles of (a . (b x c)) / 6, taken about `origin` to keep
// float32 rounding of far-away points out of the sum.
double enclosed_volume(const Surface& s, Vec3 origin) {
    double v = 0.0;
    for (const auto& t : s.triangles) {
        v += dot(s.points[t[0]] - origin, cross(s.points[t[1]] - origin, s.points[t[2]] - origin));
    }
    return v / 6.0;
}

TEST_P(VtkEncodingTest, SurfaceVerticesLieOnTheCylinder) {
    const Vec3 centre{0.3, -0.2, 0.5};
    const Vec3 axis = normalized(Vec3{0.2, 0.5, -0.7});
    const double radius = 0.4, length = 1.5;
    const std::vector<std::int64_t> id{5};
    const std::vector<Vec3> position{centre};
    const std::vector<Quat> orientation{quat_from_z_to(axis)};
    const std::vector<double> radii{radius}, lengths{length};
    ParticleFrameView view;
    view.id = id;
    view.position = position;
    view.orientation = orientation;
    view.radius = radii;
    view.length = lengths;

    const int segments = 24;
    const fs::path file = dir_ / "surface.vtp";
    write_particle_surfaces_vtp(file, view, segments, 2.5, encoding());
    const Surface s = read_surface(file, encoding());
    ASSERT_EQ(s.points.size(), 2u * segments + 2u);
    ASSERT_EQ(s.triangles.size(), 4u * segments);
    const double tolerance = 1e-6;  // float32 points
    for (std::size_t k = 0; k < 2u * segments; ++k) {
        const Vec3 r = s.points[k] - centre;
        const double along = dot(r, axis);
        EXPECT_NEAR(norm(reject(r, axis)), radius, tolerance) << k;
        EXPECT_NEAR(along, k < static_cast<std::size_t>(segments) ? -0.5 * length : 0.5 * length,
                    tolerance)
            << k;
    }
    EXPECT_NEAR(norm(s.points[2 * segments] - (centre - 0.5 * length * axis)), 0.0, tolerance);
    EXPECT_NEAR(norm(s.points[2 * segments + 1] - (centre + 0.5 * length * axis)), 0.0, tolerance);
    ASSERT_EQ(s.cell_id.size(), 4u * segments);
    ASSERT_EQ(s.cell_absolute_theta.size(), 4u * segments);
    for (const double id_value : s.cell_id) EXPECT_EQ(id_value, 5.0);
    const double elevation = std::asin(axis.z) * 180.0 / pi;  // negative: the axis points down
    for (const double theta : s.cell_theta) EXPECT_NEAR(theta, elevation, 1e-5);
    for (const double theta : s.cell_absolute_theta) EXPECT_NEAR(theta, -elevation, 1e-5);
}

TEST_P(VtkEncodingTest, SurfaceIsClosedAndOutward) {
    const ParticleArrays p;
    const fs::path file = dir_ / "surfaces.vtp";
    write_particle_surfaces_vtp(file, p.view(), 10, std::nullopt, encoding());
    const Surface s = read_surface(file, encoding());
    ASSERT_EQ(s.points.size(), 3u * 22u);
    ASSERT_EQ(s.triangles.size(), 3u * 40u);
    ASSERT_EQ(s.cell_id.size(), 3u * 40u);

    // Closed and consistently wound: every directed edge occurs once and its reverse once.
    std::map<std::pair<std::size_t, std::size_t>, int> edges;
    for (const auto& t : s.triangles) {
        for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    }
    for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    // Outward: each triangle's signed volume about its particle's centre is positive (the
    // cylinder is convex and the centre inside).
    for (std::size_t k = 0; k < s.triangles.size(); ++k) {
        const Vec3 centre = p.position[k / 40];
        const auto& t = s.triangles[k];
        EXPECT_GT(
            dot(s.points[t[0]] - centre, cross(s.points[t[1]] - centre, s.points[t[2]] - centre)),
            0.0)
            << k;
        EXPECT_EQ(s.cell_id[k], static_cast<double>(p.id[k / 40]));
    }
}

TEST_P(VtkEncodingTest, SurfaceVolumeIsThePolygonPrismAndApproachesTheCylinder) {
    const Cylinder shape{0.5, 2.0};
    const std::vector<Vec3> position{{0.2, 0.1, -0.3}};
    const std::vector<Quat> orientation{quat_from_z_to(normalized(Vec3{1.0, -2.0, 0.5}))};
    const std::vector<double> radii{shape.radius}, lengths{shape.length};
    ParticleFrameView view;
    view.position = position;
    view.orientation = orientation;
    view.radius = radii;
    view.length = lengths;

    double previous_error = 1.0;
    for (const int n : {3, 6, 24, 96, 384}) {
        const fs::path file = dir_ / ("volume_" + std::to_string(n) + ".vtp");
        write_particle_surfaces_vtp(file, view, n, std::nullopt, encoding());
        const double v = enclosed_volume(read_surface(file, encoding()), position[0]);
        const double prism =
            0.5 * n * shape.radius * shape.radius * std::sin(2.0 * pi / n) * shape.length;
        EXPECT_NEAR(v, prism, 1e-6 * prism) << n;
        const double error = std::fabs(v - volume(shape)) / volume(shape);
        EXPECT_LT(error, previous_error) << n;
        previous_error = error;
    }
    EXPECT_LT(previous_error, 1e-4);  // 2 pi^2 / (3 n^2) at n = 384
}

// ---- Contacts

TEST_P(VtkEncodingTest, ContactsCarryForcesScenarioAndWallIds) {
    const std::vector<std::int64_t> id_i{3, 4};
    const std::vector<std::int64_t> id_j{4, wall_id};
    const std::vector<Vec3> start{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
    const std::vector<Vec3> end{{0.01, 0.0, 0.0}, {1.0, 1.0, 0.995}};
    const std::vector<double> fn{2.5, 0.125};
    const std::vector<Vec3> ft{{0.0, 0.3, 0.4}, {0.0, 0.0, 0.0}};
    const std::vector<double> overlap{1e-6, 3.5e-7};
    const std::vector<Scenario> scenario{Scenario::band_band_skewed, Scenario::edge_plane};
    const ContactFrameView view{id_i, id_j, start, end, fn, ft, overlap, scenario};

    const fs::path file = dir_ / "contacts.vtp";
    write_contacts_vtp(file, view, 0.5, encoding());
    const VtkXmlDocument document = check_poly_data(file, encoding());
    const XmlElement& poly = document.root.child("PolyData");
    const XmlElement& piece = poly.child("Piece");
    EXPECT_EQ(piece.integer_attribute("NumberOfLines"), 2);
    EXPECT_EQ(piece.integer_attribute("NumberOfPoints"), 4);
    EXPECT_EQ(values(document, piece.child("Lines").array("connectivity")),
              (std::vector<double>{0, 1, 2, 3}));
    EXPECT_EQ(values(document, piece.child("Points").child("DataArray")),
              (std::vector<double>{0, 0, 0, 0.01, 0, 0, 1, 1, 1, 1, 1, 0.995}));
    const XmlElement& data = piece.child("CellData");
    const auto decoded = [&](const char* name) { return values(document, data.array(name)); };
    EXPECT_EQ(decoded("fn"), fn);
    EXPECT_EQ(decoded("tangential_force"), (std::vector<double>{0, 0.3, 0.4, 0, 0, 0}));
    const std::vector<double> total = decoded("force_magnitude");
    ASSERT_EQ(total.size(), 2u);
    EXPECT_DOUBLE_EQ(total[0], std::sqrt(2.5 * 2.5 + 0.25));
    EXPECT_DOUBLE_EQ(total[1], 0.125);
    EXPECT_EQ(decoded("overlap"), overlap);
    EXPECT_EQ(data.array("scenario").attribute("type"), "Int32");
    EXPECT_EQ(decoded("scenario"),
              (std::vector<double>{static_cast<double>(Scenario::band_band_skewed),
                                   static_cast<double>(Scenario::edge_plane)}));
    EXPECT_EQ(decoded("id_i"), (std::vector<double>{3, 4}));
    EXPECT_EQ(decoded("id_j"), (std::vector<double>{4, -1}));

    // The code -> name table: VTK's ASCII strings are byte values, each string ended by 0. It
    // stays ASCII in a binary file.
    const XmlElement& names = poly.child("FieldData").array("scenario_names");
    EXPECT_EQ(names.attribute("type"), "String");
    EXPECT_EQ(names.attribute("format"), "ascii");
    EXPECT_EQ(names.integer_attribute("NumberOfTuples"), scenario_count);
    std::vector<std::string> strings(1);
    for (const double byte : values(document, names)) {
        if (byte == 0.0) {
            strings.emplace_back();
        } else {
            strings.back() += static_cast<char>(byte);
        }
    }
    strings.pop_back();
    ASSERT_EQ(strings.size(), static_cast<std::size_t>(scenario_count));
    for (int code = 0; code < scenario_count; ++code) {
        EXPECT_EQ(strings[code], scenario_name(static_cast<Scenario>(code)));
    }
    EXPECT_EQ(values(document, poly.child("FieldData").array("TimeValue")),
              std::vector<double>{0.5});
}

// ---- Time series

TEST_F(VtkWriterTest, PvdListsFramesInTimeOrder) {
    const std::vector<PvdEntry> entries{
        {0.2, "frames/p_0002.vtp"}, {0.0, "frames/p_0000.vtp"}, {0.1, "frames/p&<0001>.vtp"}};
    const fs::path file = dir_ / "particles.pvd";
    write_pvd(file, entries);
    const XmlElement root = reference::parse_xml(read_text(file));
    EXPECT_EQ(root.attribute("type"), "Collection");
    const auto sets = root.child("Collection").children_named("DataSet");
    ASSERT_EQ(sets.size(), 3u);
    EXPECT_EQ(sets[0]->attribute("file"), "frames/p_0000.vtp");
    EXPECT_EQ(sets[1]->attribute("file"), "frames/p&<0001>.vtp");
    EXPECT_EQ(sets[2]->attribute("file"), "frames/p_0002.vtp");
    EXPECT_EQ(std::stod(sets[1]->attribute("timestep")), 0.1);
}

TEST_F(VtkWriterTest, PvdSeriesIsRewrittenAfterEachFrame) {
    PvdSeries series(dir_ / "series.pvd");
    const ParticleArrays p;
    for (int frame = 0; frame < 4; ++frame) {
        const std::string name = "particles_" + std::to_string(frame) + ".vtp";
        write_particles_vtp(dir_ / name, p.view(), 0.01 * frame);
        series.add(0.01 * frame, name);
        const XmlElement root = reference::parse_xml(read_text(series.path()));
        const auto sets = root.child("Collection").children_named("DataSet");
        ASSERT_EQ(sets.size(), static_cast<std::size_t>(frame + 1));
        EXPECT_EQ(sets.back()->attribute("file"), name);
        EXPECT_TRUE(fs::exists(dir_ / sets.back()->attribute("file")));
    }
    for (const auto& entry : fs::directory_iterator(dir_)) {
        EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
    }
}

// ---- Independent readers, where the machine has them (none is needed for the tests above).

int run_python(const std::string& interpreter, const fs::path& script, const fs::path& dir) {
    const std::string command =
        interpreter + " " + script.string() + " " + dir.string() + " > /dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The same frames in each encoding, in dir/binary and dir/ascii.
void write_sample_frames(const fs::path& dir) {
    for (const VtkEncoding encoding : encodings) {
        const fs::path sub = dir / vtk_encoding_name(encoding);
        fs::create_directories(sub);
        const ParticleArrays p;
        write_particles_vtp(sub / "particles.vtp", p.view(), 0.25, encoding);
        write_particle_surfaces_vtp(sub / "surfaces.vtp", p.view(), 8, 0.25, encoding);
        const std::vector<std::int64_t> id_i{7}, id_j{wall_id};
        const std::vector<Vec3> start{p.position[0]}, end{p.position[0] + Vec3{0.0, 0.0, -0.005}};
        const std::vector<double> fn{1.5}, overlap{1e-6};
        const std::vector<Vec3> ft{{0.1, 0.0, 0.0}};
        const std::vector<Scenario> scenario{Scenario::band_plane};
        write_contacts_vtp(sub / "contacts.vtp",
                           {id_i, id_j, start, end, fn, ft, overlap, scenario}, 0.25, encoding);
        write_pvd(sub / "particles.pvd", std::vector<PvdEntry>{{0.25, "particles.vtp"}});
    }
}

// Python's XML parser on the markup: whole ASCII files, and binary files up to <AppendedData
// (closed there, as VTK's own reader does; raw bytes follow it).
TEST_F(VtkWriterTest, PythonXmlParserAcceptsEveryFile) {
    if (run_python("python3", "-c 'import xml.etree.ElementTree'", "") != 0) {
        GTEST_SKIP() << "python3 with xml.etree is not available";
    }
    write_sample_frames(dir_);
    const fs::path script = dir_ / "check.py";
    std::ofstream(script)
        << "import sys, pathlib, xml.etree.ElementTree as ET\n"
           "root = pathlib.Path(sys.argv[1])\n"
           "for encoding in ('binary', 'ascii'):\n"
           "    for f in (root / encoding).glob('*.vtp'):\n"
           "        data = f.read_bytes()\n"
           "        cut = data.find(b'<AppendedData')\n"
           "        assert (cut >= 0) == (encoding == 'binary'), f\n"
           "        if cut >= 0:\n"
           "            data = data[:data.index(b'>', cut)] + b'/></VTKFile>'\n"
           "        assert ET.fromstring(data).tag == 'VTKFile', f\n"
           "    for f in (root / encoding).glob('*.pvd'):\n"
           "        assert ET.parse(f).getroot().get('type') == 'Collection', f\n";
    EXPECT_EQ(run_python("python3", script, dir_), 0);
}

// VTK's own XML reader (the one ParaView uses), through its Python bindings when installed
// (Debian: python3-vtk9; only its IO and filter modules are needed). Reads each file in both
// encodings, checks counts, the named arrays and some values, and that the reader raised no error.
TEST_F(VtkWriterTest, VtkReaderAcceptsEveryFileWhereInstalled) {
    std::string interpreter;
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
        if (run_python(candidate, "-c 'import vtkmodules.vtkIOXML, vtkmodules.vtkFiltersCore'",
                       "") == 0) {
            interpreter = candidate;
            break;
        }
    }
    if (interpreter.empty()) GTEST_SKIP() << "no Python with the vtk module";
    write_sample_frames(dir_);
    const fs::path script = dir_ / "check_vtk.py";
    std::ofstream(script)
        << "import sys\n"
           "from vtkmodules.vtkIOXML import vtkXMLPolyDataReader\n"
           "from vtkmodules.vtkFiltersCore import vtkMassProperties\n"
           "errors = []\n"
           "def read(name):\n"
           "    r = vtkXMLPolyDataReader()\n"
           "    r.AddObserver('ErrorEvent', lambda o, e: errors.append(name))\n"
           "    r.AddObserver('WarningEvent', lambda o, e: errors.append(name))\n"
           "    r.GetExecutive().AddObserver('ErrorEvent', lambda o, e: errors.append(name))\n"
           "    r.SetFileName(name)\n"
           "    r.Update()\n"
           "    return r.GetOutput()\n"
           "for encoding in ('binary', 'ascii'):\n"
           "    d = sys.argv[1] + '/' + encoding + '/'\n"
           "    p = read(d + 'particles.vtp')\n"
           "    assert p.GetNumberOfPoints() == 3 and p.GetNumberOfVerts() == 3\n"
           "    pd = p.GetPointData()\n"
           "    for a in "
           "('id','velocity','angular_velocity','axis','orientation','size','radius',\n"
           "              'length','speed','theta_z_deg','absolute_theta_z_deg'):\n"
           "        assert pd.GetArray(a) is not None and pd.GetArray(a).GetNumberOfTuples() == 3, "
           "a\n"
           "    assert pd.GetScalars().GetName() == 'absolute_theta_z_deg'\n"
           "    assert abs(pd.GetArray('theta_z_deg').GetValue(2) + 90) < 1e-9\n"
           "    assert abs(pd.GetArray('absolute_theta_z_deg').GetValue(2) - 90) < 1e-9\n"
           "    assert pd.GetArray('size').GetTuple3(1) == (0.008, 0.008, 0.002)\n"
           "    assert pd.GetArray('id').GetValue(2) == 42\n"
           "    assert p.GetPoint(1) == (-0.05, 1.0 / 3.0, 0.0125)\n"
           "    assert p.GetFieldData().GetArray('TimeValue').GetValue(0) == 0.25\n"
           "    s = read(d + 'surfaces.vtp')\n"
           "    assert s.GetNumberOfPoints() == 3 * 18 and s.GetNumberOfPolys() == 3 * 32\n"
           "    assert s.GetCellData().GetArray('id').GetValue(32) == 11\n"
           "    assert s.GetCellData().GetScalars().GetName() == 'absolute_theta_z_deg'\n"
           "    m = vtkMassProperties()\n"
           "    m.SetInputData(s)\n"
           "    m.Update()\n"
           "    assert m.GetVolume() > 0\n"
           "    c = read(d + 'contacts.vtp')\n"
           "    assert c.GetNumberOfLines() == 1 and c.GetNumberOfPoints() == 2\n"
           "    cd = c.GetCellData()\n"
           "    assert cd.GetArray('id_j').GetValue(0) == -1\n"
           "    assert cd.GetArray('fn').GetValue(0) == 1.5\n"
           "    names = c.GetFieldData().GetAbstractArray('scenario_names')\n"
           "    assert names.GetNumberOfValues() == 11, names.GetNumberOfValues()\n"
           "    assert names.GetValue(int(cd.GetArray('scenario').GetValue(0))) == 'band-plane'\n"
           "assert not errors, errors\n";
    EXPECT_EQ(run_python(interpreter, script, dir_), 0)
        << "rerun: " << interpreter << " " << script << " " << dir_;
}

}  // namespace
}  // namespace cylpack::io
