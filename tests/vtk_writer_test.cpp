// VTK writer: files parse back with consistent counts, cylinder surfaces are
// exact, pvd is ordered.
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

namespace cylpack::io {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

// ---- A minimal XML reader: enough of XML 1.0 for what the writers emit
// (elements, attributes, character data, the prolog), strict about nesting, so
// that a malformed file fails the test.

struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::string text;
    std::vector<XmlElement> children;

    const std::string& attribute(const std::string& key) const {
        const auto found = attributes.find(key);
        if (found == attributes.end()) throw std::runtime_error(name + " has no " + key);
        return found->second;
    }
    long long integer_attribute(const std::string& key) const { return std::stoll(attribute(key)); }
    std::vector<const XmlElement*> children_named(const std::string& child) const {
        std::vector<const XmlElement*> found;
        for (const XmlElement& c : children) {
            if (c.name == child) found.push_back(&c);
        }
        return found;
    }
    const XmlElement& child(const std::string& child_name) const {
        const auto found = children_named(child_name);
        if (found.size() != 1) {
            throw std::runtime_error(name + " has " + std::to_string(found.size()) + " " +
                                     child_name);
        }
        return *found.front();
    }
    const XmlElement& array(const std::string& array_name) const {
        for (const XmlElement& c : children) {
            if (c.name == "DataArray" && c.attribute("Name") == array_name) return c;
        }
        throw std::runtime_error(name + " has no DataArray " + array_name);
    }
};

class XmlParser {
  public:
    explicit XmlParser(std::string text) : s_(std::move(text)) {}

    XmlElement parse_document() {
        skip_space();
        if (s_.compare(pos_, 5, "<?xml") == 0) {
            pos_ = s_.find("?>", pos_);
            if (pos_ == std::string::npos) fail("unterminated prolog");
            pos_ += 2;
        }
        skip_space();
        XmlElement root = parse_element();
        skip_space();
        if (pos_ != s_.size()) fail("text after the root element");
        return root;
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("XML error at byte " + std::to_string(pos_) + ": " + what);
    }
    void skip_space() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    void expect(char c) {
        if (pos_ >= s_.size() || s_[pos_] != c) fail(std::string("expected '") + c + "'");
        ++pos_;
    }
    std::string parse_name() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                    s_[pos_] == '_' || s_[pos_] == ':' || s_[pos_] == '-')) {
            ++pos_;
        }
        if (pos_ == start) fail("expected a name");
        return s_.substr(start, pos_ - start);
    }
    std::string decode(const std::string& raw) const {
        static const std::pair<const char*, char> entities[] = {
            {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
        std::string out;
        for (std::size_t k = 0; k < raw.size();) {
            if (raw[k] == '<') fail("'<' in text or attribute");
            if (raw[k] != '&') {
                out += raw[k++];
                continue;
            }
            bool matched = false;
            for (const auto& [entity, c] : entities) {
                const std::string_view e(entity);
                if (raw.compare(k, e.size(), e) == 0) {
                    out += c;
                    k += e.size();
                    matched = true;
                    break;
                }
            }
            if (!matched) fail("unknown entity");
        }
        return out;
    }
    XmlElement parse_element() {
        expect('<');
        XmlElement element;
        element.name = parse_name();
        for (;;) {
            skip_space();
            if (pos_ >= s_.size()) fail("unterminated start tag");
            if (s_[pos_] == '/') {
                ++pos_;
                expect('>');
                return element;
            }
            if (s_[pos_] == '>') {
                ++pos_;
                break;
            }
            const std::string key = parse_name();
            skip_space();
            expect('=');
            skip_space();
            const char quote = s_[pos_];
            if (quote != '"' && quote != '\'') fail("unquoted attribute");
            const std::size_t end = s_.find(quote, ++pos_);
            if (end == std::string::npos) fail("unterminated attribute");
            if (!element.attributes.emplace(key, decode(s_.substr(pos_, end - pos_))).second) {
                fail("duplicate attribute " + key);
            }
            pos_ = end + 1;
        }
        for (;;) {
            const std::size_t lt = s_.find('<', pos_);
            if (lt == std::string::npos) fail("unterminated element " + element.name);
            element.text += decode(s_.substr(pos_, lt - pos_));
            pos_ = lt;
            if (s_.compare(pos_, 2, "</") == 0) {
                pos_ += 2;
                if (parse_name() != element.name) fail("mismatched end tag of " + element.name);
                skip_space();
                expect('>');
                return element;
            }
            element.children.push_back(parse_element());
        }
    }

    std::string s_;
    std::size_t pos_ = 0;
};

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

XmlElement read_xml(const fs::path& path) {
    return XmlParser(read_text(path)).parse_document();
}

// Every value of an ASCII DataArray, read with strtod so that a round trip can
// be checked exactly.
std::vector<double> values(const XmlElement& array) {
    EXPECT_EQ(array.attribute("format"), "ascii");
    std::vector<double> out;
    const char* p = array.text.c_str();
    for (;;) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p) break;
        out.push_back(v);
        p = end;
    }
    while (*p != '\0') {
        EXPECT_TRUE(std::isspace(static_cast<unsigned char>(*p))) << "junk in " << array.name;
        ++p;
    }
    return out;
}

int components(const XmlElement& array) {
    const auto found = array.attributes.find("NumberOfComponents");
    return found == array.attributes.end() ? 1 : std::stoi(found->second);
}

// Checks one PolyData file against VTK's rules: every point array has
// NumberOfPoints tuples and every cell array one tuple per cell (verts, lines,
// strips, polys in total); offsets increase and end at the connectivity's
// length; connectivity indexes existing points; each array's value count is
// components x tuples. Returns the root for further checks.
XmlElement check_poly_data(const fs::path& path) {
    XmlElement root = read_xml(path);
    EXPECT_EQ(root.name, "VTKFile");
    EXPECT_EQ(root.attribute("type"), "PolyData");
    const XmlElement& piece = root.child("PolyData").child("Piece");
    const long long points = piece.integer_attribute("NumberOfPoints");
    long long cells = 0;
    for (const char* kind : {"Verts", "Lines", "Strips", "Polys"}) {
        const long long count = piece.integer_attribute(std::string("NumberOf") + kind);
        cells += count;
        const auto elements = piece.children_named(kind);
        if (count == 0 && elements.empty()) continue;
        EXPECT_EQ(elements.size(), 1u) << kind;
        if (elements.size() != 1) continue;
        const std::vector<double> offsets = values(elements[0]->array("offsets"));
        const std::vector<double> connectivity = values(elements[0]->array("connectivity"));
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
    EXPECT_EQ(components(point_array), 3);
    EXPECT_EQ(static_cast<long long>(values(point_array).size()), 3 * points);
    for (const auto& [section, tuples] : {std::pair{"PointData", points}, {"CellData", cells}}) {
        for (const XmlElement* data : piece.children_named(section)) {
            for (const XmlElement& array : data->children) {
                EXPECT_EQ(array.name, "DataArray");
                EXPECT_EQ(static_cast<long long>(values(array).size()), components(array) * tuples)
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
    return root;
}

class VtkWriterTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("cylpack_vtk_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        fs::remove_all(dir_, ignored);
    }
    fs::path dir_;
};

// A few particles in general poses, stored as the engine would: one array per
// field.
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

// A small hand-made packing whose every written value the test knows exactly:
// unit quaternions whose norm is 1.0 in floating point (so that normalising
// leaves them as they are) for a standing, a lying, a tilted and an upside-down
// cylinder, and speeds 5, 2, 3 and 0.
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

// Orientations and sizes read back to what the test wrote, bit for bit; the
// angles to the values the test derives from its own input, |theta_z| being the
// active scalar.
TEST_F(VtkWriterTest, OrientationSizeAndAnglesReadBackToTheValuesWritten) {
    const HandMadePacking p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.125);
    const XmlElement root = check_poly_data(file);
    const XmlElement& data = root.child("PolyData").child("Piece").child("PointData");
    EXPECT_EQ(data.attribute("Scalars"), "absolute_theta_z_deg");
    EXPECT_EQ(components(data.array("size")), 3);
    std::vector<double> orientation, size;
    for (std::size_t k = 0; k < 4; ++k) {
        const Quat q = p.orientation[k];
        orientation.insert(orientation.end(), {q.w, q.x, q.y, q.z});
        size.insert(size.end(), {2.0 * p.radius[k], 2.0 * p.radius[k], p.length[k]});
    }
    EXPECT_EQ(values(data.array("orientation")), orientation);
    EXPECT_EQ(values(data.array("size")), size);
    EXPECT_EQ(values(data.array("speed")), p.speed);
    const std::vector<double> theta = values(data.array("theta_z_deg"));
    const std::vector<double> absolute_theta = values(data.array("absolute_theta_z_deg"));
    ASSERT_EQ(theta.size(), 4u);
    ASSERT_EQ(absolute_theta.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        const double elevation =
            std::asin(HandMadePacking::axis_of(p.orientation[k]).z) * 180.0 / pi;
        EXPECT_NEAR(theta[k], elevation, 1e-12) << k;
        EXPECT_NEAR(absolute_theta[k], std::fabs(elevation), 1e-12) << k;
    }
    EXPECT_NEAR(absolute_theta[2], std::asin(0.28) * 180.0 / pi, 1e-12);
    EXPECT_NEAR(theta[3], -90.0, 1e-12);
    EXPECT_NEAR(absolute_theta[3], 90.0, 1e-12);
}

TEST_F(VtkWriterTest, ParticlesRoundTripWithConsistentCounts) {
    const ParticleArrays p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.125);
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

    const XmlElement root = check_poly_data(file);
    const XmlElement& poly = root.child("PolyData");
    EXPECT_EQ(values(poly.child("FieldData").array("TimeValue")), std::vector<double>{0.125});
    const XmlElement& piece = poly.child("Piece");
    EXPECT_EQ(piece.integer_attribute("NumberOfPoints"), 3);
    EXPECT_EQ(piece.integer_attribute("NumberOfVerts"), 3);
    const XmlElement& data = piece.child("PointData");
    EXPECT_EQ(data.array("id").attribute("type"), "Int64");
    EXPECT_EQ(values(data.array("id")), (std::vector<double>{7, 11, 42}));
    for (const char* name : {"velocity", "angular_velocity", "axis", "radius", "length", "speed",
                             "theta_z_deg", "absolute_theta_z_deg", "orientation", "size"}) {
        EXPECT_EQ(data.array(name).attribute("type"), "Float64") << name;
    }

    // Float64 text must read back to the same bits.
    const std::vector<double> points = values(piece.child("Points").child("DataArray"));
    const std::vector<double> velocity = values(data.array("velocity"));
    const std::vector<double> radius = values(data.array("radius"));
    const std::vector<double> speed = values(data.array("speed"));
    const std::vector<double> theta = values(data.array("theta_z_deg"));
    const std::vector<double> axis = values(data.array("axis"));
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(points[3 * k + 0], p.position[k].x);
        EXPECT_EQ(points[3 * k + 1], p.position[k].y);
        EXPECT_EQ(points[3 * k + 2], p.position[k].z);
        EXPECT_EQ(velocity[3 * k + 1], p.velocity[k].y);
        EXPECT_EQ(radius[k], p.radius[k]);
        EXPECT_EQ(speed[k], norm(p.velocity[k]));
        const Vec3 a = normalized(body_z(normalized(p.orientation[k])));
        EXPECT_EQ(axis[3 * k + 2], a.z);
        EXPECT_NEAR(norm(Vec3{axis[3 * k], axis[3 * k + 1], axis[3 * k + 2]}), 1.0, 1e-15);
        EXPECT_EQ(theta[k], axis_elevation_degrees(a));
    }
    EXPECT_NEAR(theta[0], 0.0, 1e-12);
    EXPECT_NEAR(theta[1], std::asin(0.866 / norm(Vec3{0.3, -0.4, 0.866})) * 180.0 / pi, 1e-9);
    EXPECT_NEAR(theta[2], -90.0, 1e-12);
}

TEST_F(VtkWriterTest, ParticlesWithoutIdsOrVelocitiesUseIndexAndZero) {
    const ParticleArrays p;
    ParticleFrameView view = p.view();
    view.id = {};
    view.velocity = {};
    view.angular_velocity = {};
    const fs::path file = dir_ / "bare.vtp";
    write_particles_vtp(file, view, 0.0);
    const XmlElement root = check_poly_data(file);
    const XmlElement& data = root.child("PolyData").child("Piece").child("PointData");
    EXPECT_EQ(values(data.array("id")), (std::vector<double>{0, 1, 2}));
    EXPECT_EQ(values(data.array("speed")), (std::vector<double>{0, 0, 0}));
}

TEST_F(VtkWriterTest, EmptyFrameIsStillAValidFile) {
    const ParticleFrameView empty{};
    write_particles_vtp(dir_ / "p.vtp", empty, 1.0);
    write_particle_surfaces_vtp(dir_ / "s.vtp", empty);
    write_contacts_vtp(dir_ / "c.vtp", ContactFrameView{}, 1.0);
    for (const char* name : {"p.vtp", "s.vtp", "c.vtp"}) {
        const XmlElement root = check_poly_data(dir_ / name);
        EXPECT_EQ(root.child("PolyData").child("Piece").integer_attribute("NumberOfPoints"), 0);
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
    // A regular file where a folder should be (fails as root too, unlike a
    // read-only folder).
    std::ofstream(dir_ / "plain_file") << "x";
    EXPECT_THROW(write_pvd(dir_ / "plain_file" / "series.pvd", {}), std::runtime_error);
}

TEST_F(VtkWriterTest, NonFiniteValueIsRefusedAndLeavesThePreviousFrame) {
    ParticleArrays p;
    const fs::path file = dir_ / "particles.vtp";
    write_particles_vtp(file, p.view(), 0.0);
    const std::string before = read_text(file);
    p.velocity[1].x = std::nan("");
    EXPECT_THROW(write_particles_vtp(file, p.view(), 1.0), std::domain_error);
    EXPECT_EQ(read_text(file), before);
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

// ---- Surfaces

struct Surface {
    std::vector<Vec3> points;
    std::vector<std::array<std::size_t, 3>> triangles;
    std::vector<double> cell_id, cell_theta, cell_absolute_theta;
};

Surface read_surface(const fs::path& path) {
    const XmlElement root = check_poly_data(path);
    const XmlElement& piece = root.child("PolyData").child("Piece");
    Surface s;
    const XmlElement& point_array = piece.child("Points").child("DataArray");
    EXPECT_EQ(point_array.attribute("type"), "Float32");
    const std::vector<double> p = values(point_array);
    for (std::size_t k = 0; k + 2 < p.size(); k += 3)
        s.points.push_back({p[k], p[k + 1], p[k + 2]});
    const std::vector<double> offsets = values(piece.child("Polys").array("offsets"));
    const std::vector<double> connectivity = values(piece.child("Polys").array("connectivity"));
    for (std::size_t k = 0; k < offsets.size(); ++k) {
        EXPECT_EQ(offsets[k], static_cast<double>(3 * (k + 1)));  // triangles only
    }
    for (std::size_t k = 0; k + 2 < connectivity.size(); k += 3) {
        s.triangles.push_back({static_cast<std::size_t>(connectivity[k]),
                               static_cast<std::size_t>(connectivity[k + 1]),
                               static_cast<std::size_t>(connectivity[k + 2])});
    }
    s.cell_id = values(piece.child("CellData").array("id"));
    EXPECT_EQ(piece.child("CellData").attribute("Scalars"), "absolute_theta_z_deg");
    s.cell_theta = values(piece.child("CellData").array("theta_z_deg"));
    s.cell_absolute_theta = values(piece.child("CellData").array("absolute_theta_z_deg"));
    return s;
}

// Divergence theorem: V = sum over triangles of (a . (b x c)) / 6, taken about
// `origin` to keep float32 rounding of far-away points out of the sum.
double enclosed_volume(const Surface& s, Vec3 origin) {
    double v = 0.0;
    for (const auto& t : s.triangles) {
        v += dot(s.points[t[0]] - origin, cross(s.points[t[1]] - origin, s.points[t[2]] - origin));
    }
    return v / 6.0;
}

TEST_F(VtkWriterTest, SurfaceVerticesLieOnTheCylinder) {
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
    write_particle_surfaces_vtp(file, view, segments, 2.5);
    const Surface s = read_surface(file);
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
    for (const double id_value : s.cell_id) EXPECT_EQ(id_value, 5.0);
    const double elevation = std::asin(axis.z) * 180.0 / pi;  // negative: the axis points down
    for (const double theta : s.cell_theta) EXPECT_NEAR(theta, elevation, 1e-5);
    ASSERT_EQ(s.cell_absolute_theta.size(), 4u * segments);
    for (const double theta : s.cell_absolute_theta) EXPECT_NEAR(theta, -elevation, 1e-5);
}

TEST_F(VtkWriterTest, SurfaceIsClosedAndOutward) {
    const ParticleArrays p;
    const fs::path file = dir_ / "surfaces.vtp";
    write_particle_surfaces_vtp(file, p.view(), 10);
    const Surface s = read_surface(file);
    ASSERT_EQ(s.points.size(), 3u * 22u);
    ASSERT_EQ(s.triangles.size(), 3u * 40u);

    // Closed and consistently wound: every directed edge occurs once and its
    // reverse once.
    std::map<std::pair<std::size_t, std::size_t>, int> edges;
    for (const auto& t : s.triangles) {
        for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    }
    for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    // Outward: each triangle's signed volume about its particle's centre is
    // positive (the cylinder is convex and the centre inside).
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

TEST_F(VtkWriterTest, SurfaceVolumeIsThePolygonPrismAndApproachesTheCylinder) {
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
        write_particle_surfaces_vtp(file, view, n);
        const double v = enclosed_volume(read_surface(file), position[0]);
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

TEST_F(VtkWriterTest, ContactsCarryForcesScenarioAndWallIds) {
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
    write_contacts_vtp(file, view, 0.5);
    const XmlElement root = check_poly_data(file);
    const XmlElement& poly = root.child("PolyData");
    const XmlElement& piece = poly.child("Piece");
    EXPECT_EQ(piece.integer_attribute("NumberOfLines"), 2);
    EXPECT_EQ(piece.integer_attribute("NumberOfPoints"), 4);
    EXPECT_EQ(values(piece.child("Lines").array("connectivity")),
              (std::vector<double>{0, 1, 2, 3}));
    EXPECT_EQ(values(piece.child("Points").child("DataArray")),
              (std::vector<double>{0, 0, 0, 0.01, 0, 0, 1, 1, 1, 1, 1, 0.995}));
    const XmlElement& data = piece.child("CellData");
    EXPECT_EQ(values(data.array("fn")), fn);
    EXPECT_EQ(values(data.array("tangential_force")), (std::vector<double>{0, 0.3, 0.4, 0, 0, 0}));
    const std::vector<double> total = values(data.array("force_magnitude"));
    EXPECT_DOUBLE_EQ(total[0], std::sqrt(2.5 * 2.5 + 0.25));
    EXPECT_DOUBLE_EQ(total[1], 0.125);
    EXPECT_EQ(values(data.array("overlap")), overlap);
    EXPECT_EQ(data.array("scenario").attribute("type"), "Int32");
    EXPECT_EQ(values(data.array("scenario")),
              (std::vector<double>{static_cast<double>(Scenario::band_band_skewed),
                                   static_cast<double>(Scenario::edge_plane)}));
    EXPECT_EQ(values(data.array("id_i")), (std::vector<double>{3, 4}));
    EXPECT_EQ(values(data.array("id_j")), (std::vector<double>{4, -1}));

    // The code -> name table: VTK's ASCII strings are byte values, each string
    // ended by 0.
    const XmlElement& names = poly.child("FieldData").array("scenario_names");
    EXPECT_EQ(names.attribute("type"), "String");
    EXPECT_EQ(names.integer_attribute("NumberOfTuples"), scenario_count);
    std::vector<std::string> decoded(1);
    for (const double byte : values(names)) {
        if (byte == 0.0) {
            decoded.emplace_back();
        } else {
            decoded.back() += static_cast<char>(byte);
        }
    }
    decoded.pop_back();
    ASSERT_EQ(decoded.size(), static_cast<std::size_t>(scenario_count));
    for (int code = 0; code < scenario_count; ++code) {
        EXPECT_EQ(decoded[code], scenario_name(static_cast<Scenario>(code)));
    }
    EXPECT_EQ(values(poly.child("FieldData").array("TimeValue")), std::vector<double>{0.5});
}

// ---- Time series

TEST_F(VtkWriterTest, PvdListsFramesInTimeOrder) {
    const std::vector<PvdEntry> entries{
        {0.2, "frames/p_0002.vtp"}, {0.0, "frames/p_0000.vtp"}, {0.1, "frames/p&<0001>.vtp"}};
    const fs::path file = dir_ / "particles.pvd";
    write_pvd(file, entries);
    const XmlElement root = read_xml(file);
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
        const XmlElement root = read_xml(series.path());
        const auto sets = root.child("Collection").children_named("DataSet");
        ASSERT_EQ(sets.size(), static_cast<std::size_t>(frame + 1));
        EXPECT_EQ(sets.back()->attribute("file"), name);
        EXPECT_TRUE(fs::exists(dir_ / sets.back()->attribute("file")));
    }
    for (const auto& entry : fs::directory_iterator(dir_)) {
        EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
    }
}

// ---- Independent readers, where the machine has them (none is needed for the
// tests above).

int run_python(const std::string& interpreter, const fs::path& script, const fs::path& dir) {
    const std::string command =
        interpreter + " " + script.string() + " " + dir.string() + " > /dev/null 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void write_sample_frames(const fs::path& dir) {
    const ParticleArrays p;
    write_particles_vtp(dir / "particles.vtp", p.view(), 0.25);
    write_particle_surfaces_vtp(dir / "surfaces.vtp", p.view(), 8, 0.25);
    const std::vector<std::int64_t> id_i{7}, id_j{wall_id};
    const std::vector<Vec3> start{p.position[0]}, end{p.position[0] + Vec3{0.0, 0.0, -0.005}};
    const std::vector<double> fn{1.5}, overlap{1e-6};
    const std::vector<Vec3> ft{{0.1, 0.0, 0.0}};
    const std::vector<Scenario> scenario{Scenario::band_plane};
    write_contacts_vtp(dir / "contacts.vtp", {id_i, id_j, start, end, fn, ft, overlap, scenario},
                       0.25);
    write_pvd(dir / "particles.pvd", std::vector<PvdEntry>{{0.25, "particles.vtp"}});
}

TEST_F(VtkWriterTest, PythonXmlParserAcceptsEveryFile) {
    if (run_python("python3", "-c 'import xml.etree.ElementTree'", "") != 0) {
        GTEST_SKIP() << "python3 with xml.etree is not available";
    }
    write_sample_frames(dir_);
    const fs::path script = dir_ / "check.py";
    std::ofstream(script) << "import sys, pathlib, xml.etree.ElementTree as ET\n"
                             "for f in pathlib.Path(sys.argv[1]).glob('*.vt[pd]'):\n"
                             "    assert ET.parse(f).getroot().tag == 'VTKFile', f\n"
                             "for f in pathlib.Path(sys.argv[1]).glob('*.pvd'):\n"
                             "    assert ET.parse(f).getroot().get('type') == 'Collection', f\n";
    EXPECT_EQ(run_python("python3", script, dir_), 0);
}

// VTK's own XML reader (the one ParaView uses), through its Python bindings
// when installed (Debian: python3-vtk9). Checks counts, the named arrays, and
// that the reader raised no error.
TEST_F(VtkWriterTest, VtkReaderAcceptsEveryFileWhereInstalled) {
    std::string interpreter;
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
        if (run_python(candidate, "-c 'import vtk'", "") == 0) {
            interpreter = candidate;
            break;
        }
    }
    if (interpreter.empty()) GTEST_SKIP() << "no Python with the vtk module";
    write_sample_frames(dir_);
    const fs::path script = dir_ / "check_vtk.py";
    std::ofstream(script) << "import sys, vtk\n"
                             "errors = []\n"
                             "def read(name):\n"
                             "    r = vtk.vtkXMLPolyDataReader()\n"
                             "    r.AddObserver('ErrorEvent', lambda o, e: errors.append(name))\n"
                             "    r.GetExecutive().AddObserver('ErrorEvent', lambda o, e: "
                             "errors.append(name))\n"
                             "    r.SetFileName(sys.argv[1] + '/' + name)\n"
                             "    r.Update()\n"
                             "    return r.GetOutput()\n"
                             "p = read('particles.vtp')\n"
                             "assert p.GetNumberOfPoints() == 3 and p.GetNumberOfVerts() == 3\n"
                             "pd = p.GetPointData()\n"
                             "for a in "
                             "('id','velocity','angular_velocity','axis','orientation','size','"
                             "radius',\n"
                             "          'length','speed','theta_z_deg','absolute_theta_z_deg'):\n"
                             "    assert pd.GetArray(a) is not None and "
                             "pd.GetArray(a).GetNumberOfTuples() == 3, a\n"
                             "assert pd.GetScalars().GetName() == 'absolute_theta_z_deg'\n"
                             "assert abs(pd.GetArray('theta_z_deg').GetValue(2) + 90) < 1e-9\n"
                             "assert abs(pd.GetArray('absolute_theta_z_deg').GetValue(2) - 90) < "
                             "1e-9\n"
                             "assert pd.GetArray('size').GetTuple3(1) == (0.008, 0.008, 0.002)\n"
                             "assert p.GetFieldData().GetArray('TimeValue').GetValue(0) == 0.25\n"
                             "s = read('surfaces.vtp')\n"
                             "assert s.GetNumberOfPoints() == 3 * 18 and s.GetNumberOfPolys() == 3 "
                             "* 32\n"
                             "assert s.GetCellData().GetArray('id').GetValue(32) == 11\n"
                             "m = vtk.vtkMassProperties()\n"
                             "m.SetInputData(s)\n"
                             "m.Update()\n"
                             "assert m.GetVolume() > 0\n"
                             "c = read('contacts.vtp')\n"
                             "assert c.GetNumberOfLines() == 1 and c.GetNumberOfPoints() == 2\n"
                             "cd = c.GetCellData()\n"
                             "assert cd.GetArray('id_j').GetValue(0) == -1\n"
                             "names = c.GetFieldData().GetAbstractArray('scenario_names')\n"
                             "assert names.GetNumberOfValues() == 11, names.GetNumberOfValues()\n"
                             "assert names.GetValue(int(cd.GetArray('scenario').GetValue(0))) == "
                             "'band-plane'\n"
                             "assert not errors, errors\n";
    EXPECT_EQ(run_python(interpreter, script, dir_), 0)
        << "rerun: " << interpreter << " " << script << " " << dir_;
}

}  // namespace
}  // namespace cylpack::io
