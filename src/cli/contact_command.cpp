// `cylpack contact`: the cylinder-cylinder narrow phase on pairs read from a CSV file.
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/commands.hpp"
#include "contact/cylinder_cylinder.hpp"
#include "contact/smoothed_contact.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace cylpack::cli {
namespace {

// Column names of the input, in the order the contract lists them (DESIGN.md, Contracts).
// clang-format off
constexpr std::array<std::string_view, 19> input_columns{
    "id", "xi", "yi", "zi", "qwi", "qxi", "qyi", "qzi", "Ri", "Li",
    "xj", "yj", "zj", "qwj", "qxj", "qyj", "qzj", "Rj", "Lj"};
enum Column : std::size_t {
    id, xi, yi, zi, qwi, qxi, qyi, qzi, Ri, Li, xj, yj, zj, qwj, qxj, qyj, qzj, Rj, Lj
};
// clang-format on
constexpr std::string_view output_header = "id,contact,overlap,nx,ny,nz,px,py,pz,scenario";

// How far a quaternion's length may be from 1 and still be normalised without complaint: more
// than the rounding of a quaternion printed to 7 significant digits, far less than a typo.
constexpr double quaternion_tolerance = 1e-6;
// Enough to show what is wrong with a file without burying the terminal.
constexpr std::size_t max_reported_errors = 20;

constexpr std::string_view help_footer = R"(
All quantities are in SI units (m); angles enter only through quaternions.

Input (--input, CSV with a header row; "-" reads standard input):
  one row per pair of cylinders i and j, columns in any order, extra columns ignored:
    id                  any text naming the pair, copied to the output (not empty)
    xi,yi,zi            centre of mass of i, world frame, m
    qwi,qxi,qyi,qzi     orientation of i: unit quaternion w + x i + y j + z k that rotates the
                        body z axis (the cylinder axis) onto the world axis of the cylinder
    Ri,Li               radius of the flat faces and face-to-face length of i, m, > 0
    xj,...,Lj           the same for j
  Fields may be quoted ("..." with "" for a quote); CRLF line ends and blank lines are accepted.
  A quaternion whose length differs from 1 by at most 1e-6 is normalised; by more, refused.
  Positions are used as given: no periodic images.

Output (--output, CSV; "-" writes standard output), header
    id,contact,overlap,nx,ny,nz,px,py,pz,scenario
  one row per input row, in input order:
    contact             1 if the cylinders overlap, else 0
    overlap             penetration depth, m: the shortest distance j must move along n to stop
                        touching i; 0 when not in contact
    nx,ny,nz            unit contact normal, world frame, pointing from i towards j (the force of
                        j on i is along -n); 0,0,0 when not in contact
    px,py,pz            contact point, world frame, m: midway between the deepest point of i
                        inside j and the deepest point of j inside i; 0,0,0 when not in contact
    scenario            face-face, face-band, face-edge, band-band-parallel, band-band-skewed,
                        band-edge, edge-edge, or none
  Numbers are written with the fewest digits that read back exactly (round trip).

Errors: any problem in the input (missing or duplicate header fields, a row with too few or too
many fields, a malformed or non-finite number, R or L not positive, a quaternion not of unit
length, an empty file) is reported on standard error with the file, line and column, and the
command exits with status 2 without creating or changing the output file. The output is written
to a temporary file beside it and renamed into place, so it is either complete or untouched. An
output that is the input file (by any path or link) is refused the same way. The file is read,
checked and answered row by row, in the memory of one row whatever its length; so with --output -
the rows before a bad one have been written when it is found.
)";

struct Pair {
    std::string id;
    Cylinder cylinder_i, cylinder_j;
    Pose pose_i, pose_j;
};

// Collects errors as "source:line: message" so that all the problems of a file are shown at once.
class Diagnostics {
  public:
    explicit Diagnostics(std::string source) : source_(std::move(source)) {}
    void add(std::size_t line, const std::string& message) {
        ++count_;
        if (messages_.size() < max_reported_errors) {
            messages_.push_back(source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                                message);
        }
    }
    bool any() const { return count_ > 0; }
    void print(std::ostream& err) const {
        for (const auto& m : messages_) err << "cylpack contact: " << m << '\n';
        if (count_ > messages_.size()) {
            err << "cylpack contact: ... and " << count_ - messages_.size() << " more errors in "
                << source_ << '\n';
        }
    }

  private:
    std::string source_;
    std::vector<std::string> messages_;
    std::size_t count_ = 0;
};

std::string format_short(double value) {
    std::ostringstream s;
    s.precision(6);
    s << value;
    return s.str();
}

// Maps each required column to its position in the header; reports missing and duplicate ones.
bool locate_columns(const io::CsvRecord& header, Diagnostics& diagnostics,
                    std::array<std::size_t, input_columns.size()>& position) {
    std::map<std::string_view, std::vector<std::size_t>> found;
    for (std::size_t k = 0; k < header.fields.size(); ++k) {
        found[io::trim_field(header.fields[k])].push_back(k);
    }
    std::string missing;
    bool ok = true;
    for (std::size_t c = 0; c < input_columns.size(); ++c) {
        const auto it = found.find(input_columns[c]);
        if (it == found.end()) {
            missing += (missing.empty() ? "" : ", ") + std::string(input_columns[c]);
            ok = false;
            continue;
        }
        if (it->second.size() > 1) {
            std::string where;
            for (const std::size_t k : it->second) {
                where += (where.empty() ? "" : ", ") + std::to_string(k + 1);
            }
            diagnostics.add(header.line, "duplicate header field '" +
                                             std::string(input_columns[c]) + "' (columns " + where +
                                             ")");
            ok = false;
            continue;
        }
        position[c] = it->second.front();
    }
    if (!missing.empty()) {
        diagnostics.add(header.line, "missing header fields: " + missing +
                                         " (the header must name all of: id,xi,yi,zi,qwi,qxi,"
                                         "qyi,qzi,Ri,Li,xj,yj,zj,qwj,qxj,qyj,qzj,Rj,Lj)");
    }
    return ok;
}

// Reads one row into a pair; every problem found goes to diagnostics.
bool read_pair(const io::CsvRecord& row, const std::array<std::size_t, input_columns.size()>& pos,
               Diagnostics& diagnostics, Pair& pair) {
    bool ok = true;
    pair.id = std::string(io::trim_field(row.fields[pos[id]]));
    if (pair.id.empty()) {
        diagnostics.add(row.line, "column 'id': empty id");
        ok = false;
    }
    std::array<double, input_columns.size()> value{};
    std::array<bool, input_columns.size()> parsed{};
    for (std::size_t c = 1; c < input_columns.size(); ++c) {
        std::string problem;
        parsed[c] = io::parse_number(row.fields[pos[c]], value[c], problem);
        if (!parsed[c]) {
            diagnostics.add(row.line, "column '" + std::string(input_columns[c]) + "': " + problem);
            ok = false;
        }
    }
    for (const std::size_t c : {Ri, Li, Rj, Lj}) {
        if (parsed[c] && !(value[c] > 0.0)) {
            const std::string what = (c == Ri || c == Rj) ? "radius" : "length";
            diagnostics.add(row.line, "column '" + std::string(input_columns[c]) + "': " + what +
                                          " must be positive, got " +
                                          io::quoted(io::trim_field(row.fields[pos[c]])));
            ok = false;
        }
    }
    const auto read_quaternion = [&](std::size_t w, std::string_view names, Quat& q) {
        if (!(parsed[w] && parsed[w + 1] && parsed[w + 2] && parsed[w + 3])) return false;
        q = {value[w], value[w + 1], value[w + 2], value[w + 3]};
        const double length = norm(q);
        const double error = std::fabs(length - 1.0);
        if (!(error <= quaternion_tolerance)) {
            diagnostics.add(row.line, "columns " + std::string(names) + ": quaternion length " +
                                          format_short(length) + " differs from 1 by " +
                                          format_short(error) +
                                          " (more than 1e-6); give a unit quaternion");
            return false;
        }
        q = normalized(q);
        return true;
    };
    ok = read_quaternion(qwi, "qwi,qxi,qyi,qzi", pair.pose_i.orientation) && ok;
    ok = read_quaternion(qwj, "qwj,qxj,qyj,qzj", pair.pose_j.orientation) && ok;
    pair.pose_i.position = {value[xi], value[yi], value[zi]};
    pair.pose_j.position = {value[xj], value[yj], value[zj]};
    pair.cylinder_i = {value[Ri], value[Li]};
    pair.cylinder_j = {value[Rj], value[Lj]};
    return ok;
}

// with_factor: the energy-consistent contact's row, which ends with its force factor.
std::string result_record(const Pair& pair, const ContactGeometry& contact, bool with_factor) {
    std::vector<std::string> fields{pair.id};
    if (contact.touching) {
        fields.insert(
            fields.end(),
            {"1", io::format_number(contact.overlap), io::format_number(contact.normal.x),
             io::format_number(contact.normal.y), io::format_number(contact.normal.z),
             io::format_number(contact.point.x), io::format_number(contact.point.y),
             io::format_number(contact.point.z), std::string(scenario_name(contact.scenario))});
    } else {
        fields.insert(fields.end(), {"0", "0", "0", "0", "0", "0", "0", "0", "none"});
    }
    if (with_factor)
        fields.push_back(contact.touching ? io::format_number(contact.force_factor) : "1");
    std::ostringstream out;
    io::write_csv_record(out, fields);
    return out.str();
}

int run_contact(const std::string& input, const std::string& output, double flat_smoothing) {
    const std::string source = input == "-" ? "<stdin>" : input;
    // The output renamed over the input would replace the pairs by their results. The same file
    // under another path, through a symlink or a hard link, is the same device and inode.
    if (input != "-" && output != "-") {
        std::error_code error;
        if (std::filesystem::equivalent(input, output, error) && !error) {
            std::cerr << "cylpack contact: the output file '" << output << "' is the input file '"
                      << input << "'; give another --output\n";
            return 2;
        }
    }
    std::ifstream file;
    if (input != "-") {
        std::error_code error;
        if (std::filesystem::is_directory(input, error)) {
            std::cerr << "cylpack contact: cannot read '" << input << "': it is a directory\n";
            return 2;
        }
        file.open(input, std::ios::binary);
        if (!file) {
            std::cerr << "cylpack contact: cannot open '" << input << "': " << std::strerror(errno)
                      << '\n';
            return 2;
        }
    }
    std::istream& in = input == "-" ? std::cin : file;

    // The pairs are read, checked and answered one row at a time, so that a file of any length
    // takes the memory of one row (and a buffer of results). The results go to an AtomicFile
    // beside the output (its temporary name carries the process id, so that two commands writing
    // one output do not share it), renamed into place once every row has been read without a
    // problem (else removed), so that the output is either complete or untouched; standard output
    // gets the rows as they are answered.
    std::optional<io::AtomicFile> out_file;
    std::string buffer;
    const auto flush = [&] {
        if (out_file)
            out_file->write(buffer);
        else
            std::cout << buffer;
        buffer.clear();
    };
    const auto emit = [&](std::string_view text) {
        buffer.append(text);
        if (buffer.size() >= (std::size_t{1} << 20)) flush();
    };
    const auto cannot_write = [&](const std::string& reason) {
        std::cerr << "cylpack contact: cannot write output file '" << output << "': " << reason
                  << '\n';
        return 2;
    };
    Diagnostics diagnostics(source);
    try {
        io::CsvReader reader(in);
        std::array<std::size_t, input_columns.size()> position{};
        if (!locate_columns(reader.header(), diagnostics, position)) {
            diagnostics.print(std::cerr);
            return 2;
        }
        if (output != "-") {
            try {
                out_file.emplace(output, ".tmp." + std::to_string(::getpid()));
            } catch (const std::runtime_error& e) {
                return cannot_write(e.what());
            }
        }
        const bool model = flat_smoothing > 0.0;
        emit(std::string(output_header) + (model ? ",force_factor\n" : "\n"));
        io::CsvRecord row;
        Pair pair;
        while (reader.next(row)) {
            // After a bad row the rest is only checked, so that every problem is reported.
            if (!read_pair(row, position, diagnostics, pair) || diagnostics.any()) continue;
            emit(result_record(
                pair,
                model ? smoothed_collide(pair.cylinder_i, pair.pose_i, pair.cylinder_j, pair.pose_j,
                                         flat_smoothing)
                      : collide(pair.cylinder_i, pair.pose_i, pair.cylinder_j, pair.pose_j),
                model));
        }
    } catch (const io::CsvError& e) {
        diagnostics.print(std::cerr);
        std::cerr << "cylpack contact: " << source
                  << (e.line() > 0 ? ":" + std::to_string(e.line()) : "") << ": " << e.what()
                  << '\n';
        return 2;
    } catch (const std::runtime_error& e) {
        // A write of the output that failed (its temporary file is gone with out_file).
        if (out_file) return cannot_write(e.what());
        std::cerr << "cylpack contact: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "cylpack contact: " << e.what() << '\n';
        return 2;
    }
    if (diagnostics.any()) {
        diagnostics.print(std::cerr);
        return 2;
    }
    if (input != "-" && file.bad()) {
        std::cerr << "cylpack contact: cannot read '" << input << "'\n";
        return 2;
    }
    try {
        flush();
        if (out_file) out_file->commit();
    } catch (const std::runtime_error& e) {
        return cannot_write(e.what());
    }
    if (!out_file) {
        std::cout << std::flush;
        if (!std::cout) {
            std::cerr << "cylpack contact: cannot write to standard output\n";
            return 2;
        }
    }
    return 0;
}

}  // namespace

void add_contact_command(CLI::App& app, int& exit_code) {
    auto* command = app.add_subcommand(
        "contact", "Narrow-phase contact of cylinder pairs from CSV (overlap, normal, point)");
    auto input = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>();
    command->add_option("-i,--input", *input, "CSV file of cylinder pairs (\"-\": standard input)")
        ->required();
    command->add_option("-o,--output", *output, "CSV file of results (\"-\": standard output)")
        ->required();
    auto flat_smoothing = std::make_shared<double>(0.0);
    command
        ->add_option("--flat-smoothing", *flat_smoothing,
                     "kappa of the energy-consistent contact (material.flat_smoothing, "
                     "docs/contact_point.md): overlap, normal and point of the smoothed bodies and "
                     "a last column force_factor; 0 (default) = the exact minimum translation and "
                     "the contact-section point (a pour's default is 1)")
        ->check(CLI::Range(0.0, 1.0));
    command->footer(std::string(help_footer));
    command->callback([&exit_code, input, output, flat_smoothing] {
        exit_code = run_contact(*input, *output, *flat_smoothing);
    });
}

}  // namespace cylpack::cli
