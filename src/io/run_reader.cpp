// Reading a run directory back: every problem is reported with its file, line and column.
#include "io/run_reader.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <system_error>

#include "io/csv.hpp"

namespace cylpack::io {
namespace {

// Enough to show what is wrong with a file without burying the terminal.
constexpr std::size_t max_reported_problems = 20;
// More than the rounding of a quaternion printed to 7 digits, far less than a typo (as in
// `cylpack contact`).
constexpr double quaternion_tolerance = 1e-6;

std::string join_lines(const std::vector<std::string>& lines) {
    std::string text;
    for (const auto& line : lines) text += (text.empty() ? "" : "\n") + line;
    return text;
}

// Collects "file:line:column: message" so that all the problems of a file show at once.
class Problems {
  public:
    explicit Problems(std::string source) : source_(std::move(source)) {}
    void add(std::size_t line, std::size_t column, const std::string& message) {
        ++count_;
        if (messages_.size() >= max_reported_problems) return;
        // Appended piecewise: ":" + std::to_string(...) trips GCC 12's false -Wrestrict (PR
        // 105329).
        std::string where = source_;
        if (line > 0) where.append(":").append(std::to_string(line));
        if (line > 0 && column > 0) where.append(":").append(std::to_string(column));
        messages_.push_back(where + ": " + message);
    }
    void throw_if_any() const {
        if (count_ == 0) return;
        std::vector<std::string> all = messages_;
        if (count_ > messages_.size()) {
            all.push_back("... and " + std::to_string(count_ - messages_.size()) +
                          " more problems in " + source_);
        }
        throw RunReadError(all);
    }

  private:
    std::string source_;
    std::vector<std::string> messages_;
    std::size_t count_ = 0;
};

// A whole field as a non-negative integer id.
bool parse_id(std::string_view field, long long& value, std::string& problem) {
    const std::string_view text = trim_field(field);
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end) {
        problem = "malformed particle id " + quoted(field) + " (a whole number is expected)";
        return false;
    }
    return true;
}

// Reads the file; a CsvError or an unreadable file becomes a RunReadError naming it.
CsvTable read_table(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        throw RunReadError({path.string() + ": file not found"});
    }
    try {
        return read_csv_file(path);
    } catch (const CsvError& e) {
        Problems problems(path.string());
        problems.add(e.line(), 0, e.what());
        problems.throw_if_any();
    } catch (const std::exception& e) {
        throw RunReadError({path.string() + ": " + e.what()});
    }
    return {};
}

// Positions of the required columns in the header; a missing or duplicated one is a problem.
template <std::size_t N>
std::array<std::size_t, N> locate_columns(const CsvRecord& header,
                                          const std::array<std::string_view, N>& columns,
                                          std::string_view contract, Problems& problems) {
    std::map<std::string_view, std::vector<std::size_t>> found;
    for (std::size_t k = 0; k < header.fields.size(); ++k)
        found[trim_field(header.fields[k])].push_back(k);
    std::array<std::size_t, N> position{};
    std::string missing;
    for (std::size_t c = 0; c < N; ++c) {
        const auto it = found.find(columns[c]);
        if (it == found.end()) {
            missing += (missing.empty() ? "" : ", ") + std::string(columns[c]);
        } else if (it->second.size() > 1) {
            problems.add(header.line, it->second[1] + 1,
                         "duplicate header field '" + std::string(columns[c]) + "'");
        } else {
            position[c] = it->second.front();
        }
    }
    if (!missing.empty()) {
        problems.add(header.line, 0,
                     "bad header: missing fields " + missing + " (the header must name all of " +
                         std::string(contract) + ")");
    }
    return position;
}

// Position of an optional column, or npos when the header does not name it; named twice is a
// problem.
std::size_t locate_optional_column(const CsvRecord& header, std::string_view column,
                                   Problems& problems) {
    std::size_t position = std::string::npos;
    for (std::size_t k = 0; k < header.fields.size(); ++k) {
        if (trim_field(header.fields[k]) != column) continue;
        if (position != std::string::npos) {
            problems.add(header.line, k + 1,
                         "duplicate header field '" + std::string(column) + "'");
        } else {
            position = k;
        }
    }
    return position;
}

// A wall's name in contacts.csv's `wall` column (DESIGN.md): floor, x0, x1, y0, y1, tube, or
// mesh:<triangle index>.
bool is_wall_name(std::string_view name) {
    for (const std::string_view plain : {"floor", "x0", "x1", "y0", "y1", "tube"})
        if (name == plain) return true;
    constexpr std::string_view mesh = "mesh:";
    if (!name.starts_with(mesh) || name.size() == mesh.size()) return false;
    const std::string_view index = name.substr(mesh.size());
    return index.find_first_not_of("0123456789") == std::string_view::npos;
}

// Parses the listed numeric columns of a row into value[]; every failure is a problem.
template <std::size_t N>
bool read_numbers(const CsvRecord& row, const std::array<std::string_view, N>& columns,
                  const std::array<std::size_t, N>& position, std::size_t first_numeric,
                  std::size_t last_numeric, Problems& problems, std::array<double, N>& value) {
    bool ok = true;
    for (std::size_t c = first_numeric; c <= last_numeric; ++c) {
        std::string problem;
        if (!parse_number(row.fields[position[c]], value[c], problem)) {
            problems.add(row.line, position[c] + 1,
                         "column '" + std::string(columns[c]) + "': " + problem);
            ok = false;
        }
    }
    return ok;
}

// clang-format off
constexpr std::array<std::string_view, 16> packing_columns{
    "id", "x", "y", "z", "qw", "qx", "qy", "qz", "R", "L", "vx", "vy", "vz", "wx", "wy", "wz"};
enum PackingColumn : std::size_t {
    p_id, p_x, p_y, p_z, p_qw, p_qx, p_qy, p_qz, p_R, p_L, p_vx, p_vy, p_vz, p_wx, p_wy, p_wz
};
constexpr std::array<std::string_view, 14> contact_columns{
    "i", "j", "scenario", "overlap", "nx", "ny", "nz", "px", "py", "pz", "fn", "ftx", "fty", "ftz"};
enum ContactColumn : std::size_t {
    c_i, c_j, c_scenario, c_overlap, c_nx, c_ny, c_nz, c_px, c_py, c_pz, c_fn, c_ftx, c_fty, c_ftz
};
// clang-format on

}  // namespace

RunReadError::RunReadError(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

RunPacking read_packing_csv(const std::filesystem::path& path) {
    const CsvTable table = read_table(path);
    Problems problems(path.string());
    const auto position = locate_columns(table.header, packing_columns,
                                         "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz", problems);
    problems.throw_if_any();
    if (table.rows.empty()) problems.add(table.header.line, 0, "no particles (only a header)");
    problems.throw_if_any();

    const std::size_t n = table.rows.size();
    RunPacking packing;
    packing.poses.resize(n);
    packing.shapes.resize(n);
    packing.velocities.resize(n);
    packing.angular_velocities.resize(n);
    std::vector<std::size_t> line_of_id(n, 0);
    for (const CsvRecord& row : table.rows) {
        std::array<double, packing_columns.size()> v{};
        const bool numbers_ok =
            read_numbers(row, packing_columns, position, p_x, p_wz, problems, v);
        long long id = 0;
        std::string problem;
        const std::size_t id_column = position[p_id] + 1;
        if (!parse_id(row.fields[position[p_id]], id, problem)) {
            problems.add(row.line, id_column, "column 'id': " + problem);
            continue;
        }
        if (id < 0 || static_cast<std::size_t>(id) >= n) {
            problems.add(row.line, id_column,
                         "column 'id': id " + std::to_string(id) + " out of range: the ids of " +
                             std::to_string(n) + " particles must be 0.." + std::to_string(n - 1));
            continue;
        }
        const auto k = static_cast<std::size_t>(id);
        if (line_of_id[k] != 0) {
            problems.add(row.line, id_column,
                         "column 'id': duplicate id " + std::to_string(id) + " (first on line " +
                             std::to_string(line_of_id[k]) + ")");
            continue;
        }
        line_of_id[k] = row.line;
        if (!numbers_ok) continue;
        for (const std::size_t c : {p_R, p_L}) {
            if (!(v[c] > 0.0)) {
                problems.add(row.line, position[c] + 1,
                             "column '" + std::string(packing_columns[c]) +
                                 "': must be positive, got " +
                                 quoted(trim_field(row.fields[position[c]])));
            }
        }
        const Quat q{v[p_qw], v[p_qx], v[p_qy], v[p_qz]};
        const double length = norm(q);
        if (!(std::fabs(length - 1.0) <= quaternion_tolerance)) {
            problems.add(row.line, position[p_qw] + 1,
                         "columns qw,qx,qy,qz: quaternion length " + std::to_string(length) +
                             " is not 1 (tolerance 1e-6)");
            continue;
        }
        packing.poses[k] = {{v[p_x], v[p_y], v[p_z]}, normalized(q)};
        packing.shapes[k] = {v[p_R], v[p_L]};
        packing.velocities[k] = {v[p_vx], v[p_vy], v[p_vz]};
        packing.angular_velocities[k] = {v[p_wx], v[p_wy], v[p_wz]};
    }
    problems.throw_if_any();
    return packing;
}

std::vector<ContactRecord> read_contacts_csv(const std::filesystem::path& path,
                                             std::size_t particle_count) {
    const CsvTable table = read_table(path);
    Problems problems(path.string());
    const auto position =
        locate_columns(table.header, contact_columns,
                       "i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz", problems);
    // The current form's columns; the older form has neither and writes j = `wall`.
    const std::size_t partner_column = locate_optional_column(table.header, "partner", problems);
    const std::size_t wall_column = locate_optional_column(table.header, "wall", problems);
    problems.throw_if_any();

    std::vector<ContactRecord> contacts;
    contacts.reserve(table.rows.size());
    const auto read_particle = [&](const CsvRecord& row, std::size_t column, std::string_view name,
                                   bool wall_allowed, int& out) {
        const std::string_view field = trim_field(row.fields[position[column]]);
        if (wall_allowed && field == "wall") {  // the older form
            out = static_cast<int>(wall_id);
            return true;
        }
        long long id = 0;
        std::string problem;
        if (!parse_id(field, id, problem)) {
            problems.add(row.line, position[column] + 1,
                         "column '" + std::string(name) + "': " + problem +
                             (wall_allowed ? ", -1 for a wall, or `wall`" : ""));
            return false;
        }
        if (wall_allowed && id == wall_id) {
            out = static_cast<int>(wall_id);
            return true;
        }
        if (id < 0 || static_cast<std::size_t>(id) >= particle_count) {
            problems.add(row.line, position[column] + 1,
                         "column '" + std::string(name) + "': particle id " + std::to_string(id) +
                             " out of range: packing.csv holds ids 0.." +
                             std::to_string(particle_count - 1) +
                             (wall_allowed ? " (and -1 is a wall)" : ""));
            return false;
        }
        out = static_cast<int>(id);
        return true;
    };
    // partner and wall, where the header has them, must say what j says.
    const auto check_partner_and_wall = [&](const CsvRecord& row, bool wall) {
        bool ok = true;
        if (partner_column != std::string::npos) {
            const std::string_view partner = trim_field(row.fields[partner_column]);
            if (partner != "particle" && partner != "wall") {
                problems.add(
                    row.line, partner_column + 1,
                    "column 'partner': " + quoted(partner) + " is neither `particle` nor `wall`");
                ok = false;
            } else if ((partner == "wall") != wall) {
                problems.add(row.line, partner_column + 1,
                             "column 'partner': " + quoted(partner) +
                                 " but j = " + quoted(trim_field(row.fields[position[c_j]])) +
                                 " is " + (wall ? "a wall" : "a particle"));
                ok = false;
            }
        }
        if (wall_column != std::string::npos) {
            const std::string_view name = trim_field(row.fields[wall_column]);
            if (wall && !is_wall_name(name)) {
                problems.add(row.line, wall_column + 1,
                             "column 'wall': " + quoted(name) +
                                 " names no wall (one of floor, x0, x1, y0, y1, tube, "
                                 "mesh:<triangle index>)");
                ok = false;
            } else if (!wall && !name.empty()) {
                problems.add(row.line, wall_column + 1,
                             "column 'wall': " + quoted(name) +
                                 " in a particle-particle row (it is empty there)");
                ok = false;
            }
        }
        return ok;
    };
    for (const CsvRecord& row : table.rows) {
        ContactRecord c;
        bool ok = read_particle(row, c_i, "i", false, c.i);
        const bool j_ok = read_particle(row, c_j, "j", true, c.j);
        ok = j_ok && ok;
        if (j_ok) ok = check_partner_and_wall(row, c.j == wall_id) && ok;
        if (ok && c.j == wall_id && wall_column != std::string::npos)
            c.wall = std::string(trim_field(row.fields[wall_column]));
        if (ok && c.i == c.j) {
            problems.add(
                row.line, position[c_j] + 1,
                "column 'j': a particle cannot touch itself (i = j = " + std::to_string(c.i) + ")");
            ok = false;
        }
        const std::string_view label = trim_field(row.fields[position[c_scenario]]);
        if (!parse_scenario(label, c.scenario)) {
            problems.add(row.line, position[c_scenario] + 1,
                         "column 'scenario': unknown scenario label " + quoted(label) +
                             " (one of none, face-face, face-band, face-edge, band-band-parallel, "
                             "band-band-skewed, band-edge, edge-edge, face-plane, band-plane, "
                             "edge-plane)");
            ok = false;
        }
        std::array<double, contact_columns.size()> v{};
        ok = read_numbers(row, contact_columns, position, c_overlap, c_ftz, problems, v) && ok;
        if (!ok) continue;
        c.overlap = v[c_overlap];
        c.normal = {v[c_nx], v[c_ny], v[c_nz]};
        c.point = {v[c_px], v[c_py], v[c_pz]};
        c.normal_force = v[c_fn];
        c.tangential_force = {v[c_ftx], v[c_fty], v[c_ftz]};
        contacts.push_back(c);
    }
    problems.throw_if_any();
    return contacts;
}

namespace {

// summary.json's count under key, when it is there as a non-negative integer.
std::optional<std::size_t> recorded_count(const nlohmann::json& summary, const char* key) {
    const auto found = summary.find(key);
    if (found == summary.end() || !found->is_number_integer() || found->get<long long>() < 0)
        return std::nullopt;
    return found->get<std::size_t>();
}

}  // namespace

void check_contact_counts(const std::filesystem::path& directory,
                          const std::vector<ContactRecord>& contacts) {
    const std::filesystem::path summary_path = directory / "summary.json";
    std::ifstream in(summary_path, std::ios::binary);
    if (!in) return;
    const nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (summary.is_discarded() || !summary.is_object()) return;
    const auto pairs = recorded_count(summary, "pair_contacts");
    const auto walls = recorded_count(summary, "wall_contacts");
    if (!pairs || !walls) return;
    std::size_t wall_rows = 0;
    for (const auto& c : contacts) wall_rows += c.j == wall_id ? 1 : 0;
    const std::size_t pair_rows = contacts.size() - wall_rows;
    if (pair_rows == *pairs && wall_rows == *walls) return;
    throw RunReadError({(directory / "contacts.csv").string() + ": expected " +
                        std::to_string(*pairs) + " particle-particle and " +
                        std::to_string(*walls) + " wall rows (pair_contacts and wall_contacts of " +
                        summary_path.string() + "), found " + std::to_string(pair_rows) + " and " +
                        std::to_string(wall_rows) +
                        ": the file is cut short, or is not this run's"});
}

RunData read_run(const std::filesystem::path& directory) {
    std::error_code ec;
    if (!std::filesystem::is_directory(directory, ec)) {
        throw RunReadError({directory.string() + ": not a run directory (no such directory)"});
    }
    RunData run;
    run.directory = directory;
    const std::filesystem::path config_path = directory / "config.toml";
    if (!std::filesystem::exists(config_path, ec)) {
        throw RunReadError({config_path.string() + ": file not found"});
    }
    try {
        run.config = load_config(config_path);
    } catch (const ConfigError& e) {
        std::vector<std::string> problems;
        // load_config's messages already name the file; keep them as they are.
        for (const auto& p : e.problems()) problems.push_back(p);
        if (problems.empty()) problems.push_back(config_path.string() + ": " + e.what());
        throw RunReadError(problems);
    }
    run.packing = read_packing_csv(directory / "packing.csv");
    run.contacts = read_contacts_csv(directory / "contacts.csv", run.packing.poses.size());
    check_contact_counts(directory, run.contacts);
    return run;
}

}  // namespace cylpack::io
